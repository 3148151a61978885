#pragma once
// Object memory of adaptive-dof-heuristic-behaviors §4.2: every graspable object is stored
// persistently, so it is remembered when it leaves the camera's view, and its weight
// decreases with the time t since it was last seen ("forgetting", eq. (29);
// docs/paper-readings.md):
//   weight = exp(-t / t_o),
// until it drops below drop_weight and the object is forgotten. Detections are associated
// by their segment id (the stand-in for tracking a SAM segment); a detection without id
// (id < 0) joins the nearest remembered object within merge_distance_m, else gets a new id.
#include <Eigen/Core>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/perception/object_detector.h"
#include "core/perception/perception_settings.h"

namespace scs::perception {

struct RememberedObject {
  int id = -1;
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();  // as last seen
  Eigen::Vector3d extents_m = Eigen::Vector3d::Zero();
  double t_first_seen_s = 0.0;
  double t_last_seen_s = 0.0;
  int times_seen = 0;
};

// What the Approach Object behavior (eq. 27-30) takes per remembered object.
struct Target {
  int id = -1;
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();
  Eigen::Vector3d extents_m = Eigen::Vector3d::Zero();
  double t_since_seen_s = 0.0;
  double weight = 1.0;  // exp(-t_since_seen / t_o), in (drop_weight, 1]
};

class ObjectMemory {
 public:
  ObjectMemory() = default;  // default settings
  [[nodiscard]] static Expected<ObjectMemory> create(const MemorySettings& settings);

  // Stores the graspable detections as seen at t_now_s (others are ignored), then
  // forgets objects whose weight fell below drop_weight.
  void update(const std::vector<DetectedObject>& detections, double t_now_s);
  // The remembered objects with their weights at t_now_s, by id; objects below
  // drop_weight are left out even before the next update() removes them.
  [[nodiscard]] std::vector<Target> targets(double t_now_s) const;
  // exp(-t / t_o); t < 0 (a clock going back) counts as 0.
  [[nodiscard]] double weight(double t_since_seen_s) const;

  [[nodiscard]] const std::vector<RememberedObject>& objects() const { return objects_; }
  [[nodiscard]] const MemorySettings& settings() const { return settings_; }
  void clear() { objects_.clear(); }

 private:
  explicit ObjectMemory(const MemorySettings& settings) : settings_(settings) {}
  MemorySettings settings_;
  std::vector<RememberedObject> objects_;  // sorted by id
  int next_anonymous_id_ = 1 << 20;        // ids for detections without one
};

}  // namespace scs::perception
