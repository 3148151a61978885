#pragma once
// The perception stand-in in one piece (adaptive-dof-heuristic-behaviors §4.2): the wrist
// camera renders a frame of the simulation, the detector turns its segments into objects,
// the memory keeps the graspable ones with a forgetting weight; plus the close-pixel
// count between the fingers that drives the Grasp behavior (eq. 23).
//
//   auto p = Perception::create(loop.sim(), loop.spec().tcp_link).value();
//   ... each control tick:  if (p->update_if_due()) use(p->output());
#include <memory>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/perception/object_detector.h"
#include "core/perception/object_memory.h"
#include "core/perception/perception_settings.h"
#include "core/perception/wrist_camera.h"
#include "core/sim/simulation.h"

namespace scs::perception {

struct PerceptionOutput {
  double t_s = 0.0;                        // simulation time of the frame
  int close_pixels = 0;                    // eq. (23) px
  std::vector<DetectedObject> detections;  // this frame, graspable or not
  std::vector<Target> targets;             // the memory after this frame
};

class Perception {
 public:
  // The camera on `mount_link` (for the Panda its TCP link, "panda_hand_tcp"); reach is
  // measured from the robot's root link. `sim` must outlive this object.
  [[nodiscard]] static Expected<std::unique_ptr<Perception>> create(
      const Simulation& sim, const std::string& mount_link,
      const PerceptionSettings& settings = {});
  [[nodiscard]] static Expected<std::unique_ptr<Perception>> create(
      const Simulation& sim, int mount_link, const PerceptionSettings& settings = {});

  // One camera frame now: render, detect, update the memory.
  const PerceptionOutput& update();
  // update() when the next frame is due (every 1 / rate_hz of simulation time from the
  // first call); true if it ran. Deterministic: simulation time only.
  bool update_if_due();
  // The memory's targets at the simulation's current time (between frames the weights
  // keep decaying).
  [[nodiscard]] std::vector<Target> targets_now() const;

  [[nodiscard]] const PerceptionOutput& output() const { return output_; }
  [[nodiscard]] const CameraFrame& frame() const { return frame_; }
  [[nodiscard]] const WristCamera& camera() const { return camera_; }
  [[nodiscard]] const ObjectDetector& detector() const { return detector_; }
  [[nodiscard]] const ObjectMemory& memory() const { return memory_; }
  [[nodiscard]] ObjectMemory& memory() { return memory_; }
  [[nodiscard]] const PerceptionSettings& settings() const { return settings_; }
  [[nodiscard]] int frame_count() const { return frames_; }

 private:
  Perception(const Simulation& sim, WristCamera camera, ObjectDetector detector,
             ObjectMemory memory, const PerceptionSettings& settings)
      : sim_(&sim),
        camera_(std::move(camera)),
        detector_(std::move(detector)),
        memory_(std::move(memory)),
        settings_(settings) {}

  const Simulation* sim_;
  WristCamera camera_;
  ObjectDetector detector_;
  ObjectMemory memory_;
  PerceptionSettings settings_;
  CameraFrame frame_;
  PerceptionOutput output_;
  int frames_ = 0;
  double t_next_frame_s_ = 0.0;
};

}  // namespace scs::perception
