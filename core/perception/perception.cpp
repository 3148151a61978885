#include "core/perception/perception.h"

#include <cmath>

namespace scs::perception {

Expected<std::unique_ptr<Perception>> Perception::create(const Simulation& sim,
                                                         const std::string& mount_link,
                                                         const PerceptionSettings& settings) {
  const int link = sim.model().link_index(mount_link);
  if (link < 0) {
    Diagnostic d;
    d.file = "perception settings";
    d.element = "camera mount link";
    d.message = "robot '" + sim.model().name + "' has no link '" + mount_link +
                "' to mount the wrist camera on";
    return d;
  }
  return create(sim, link, settings);
}

Expected<std::unique_ptr<Perception>> Perception::create(const Simulation& sim, int mount_link,
                                                         const PerceptionSettings& settings) {
  Expected<WristCamera> camera = WristCamera::create(sim, mount_link, settings.camera);
  if (!camera.ok()) return camera.error();
  Expected<ObjectDetector> detector = ObjectDetector::create(settings.detector);
  if (!detector.ok()) return detector.error();
  Expected<ObjectMemory> memory = ObjectMemory::create(settings.memory);
  if (!memory.ok()) return memory.error();
  return std::unique_ptr<Perception>(new Perception(sim, std::move(camera.value()),
                                                    std::move(detector.value()),
                                                    std::move(memory.value()), settings));
}

const PerceptionOutput& Perception::update() {
  camera_.render(&frame_);
  const Eigen::Vector3d p_WR = sim_->link_pose(0).translation();  // links[0] = the root
  output_.t_s = frame_.t_s;
  output_.close_pixels = camera_.close_pixels(frame_);
  output_.detections = detector_.detect(frame_, p_WR);
  memory_.update(output_.detections, frame_.t_s);
  output_.targets = memory_.targets(frame_.t_s);
  ++frames_;
  return output_;
}

bool Perception::update_if_due() {
  const double period = 1.0 / settings_.camera.rate_hz;
  const double t = sim_->time_s();
  // Frames on a fixed grid of simulation time from the first one (half a physics step of
  // slack for rounding), so a 1 kHz loop gets exactly rate_hz frames per second.
  if (frames_ > 0 && t < t_next_frame_s_ - 0.5 * sim_->dt_s()) return false;
  t_next_frame_s_ = frames_ > 0 ? t_next_frame_s_ + period : t + period;
  if (t_next_frame_s_ <= t) t_next_frame_s_ = t + period;  // fell behind: restart the grid
  update();
  return true;
}

std::vector<Target> Perception::targets_now() const { return memory_.targets(sim_->time_s()); }

}  // namespace scs::perception
