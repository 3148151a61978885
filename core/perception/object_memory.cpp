#include "core/perception/object_memory.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scs::perception {

Expected<ObjectMemory> ObjectMemory::create(const MemorySettings& settings) {
  if (auto d = validate(settings)) return *d;
  return ObjectMemory(settings);
}

double ObjectMemory::weight(double t_since_seen_s) const {
  return std::exp(-std::max(0.0, t_since_seen_s) / settings_.forget_time_constant_s);
}

void ObjectMemory::update(const std::vector<DetectedObject>& detections, double t_now_s) {
  for (const DetectedObject& d : detections) {
    if (!d.graspable || !d.p_WO.allFinite()) continue;
    int id = d.id;
    if (id < 0) {
      // No segment id: the nearest remembered object close enough, else a new one.
      double best = settings_.merge_distance_m;
      for (const RememberedObject& r : objects_) {
        const double dist = (r.p_WO - d.p_WO).norm();
        if (dist <= best) {
          best = dist;
          id = r.id;
        }
      }
      if (id < 0) id = next_anonymous_id_++;
    }
    auto it = std::lower_bound(objects_.begin(), objects_.end(), id,
                               [](const RememberedObject& r, int key) { return r.id < key; });
    if (it == objects_.end() || it->id != id) {
      RememberedObject r;
      r.id = id;
      r.t_first_seen_s = t_now_s;
      it = objects_.insert(it, r);
    }
    it->p_WO = d.p_WO;
    it->extents_m = d.extents_m;
    it->t_last_seen_s = t_now_s;
    ++it->times_seen;
  }
  std::erase_if(objects_, [&](const RememberedObject& r) {
    return weight(t_now_s - r.t_last_seen_s) < settings_.drop_weight;
  });
}

std::vector<Target> ObjectMemory::targets(double t_now_s) const {
  std::vector<Target> out;
  out.reserve(objects_.size());
  for (const RememberedObject& r : objects_) {
    Target t;
    t.id = r.id;
    t.p_WO = r.p_WO;
    t.extents_m = r.extents_m;
    t.t_since_seen_s = std::max(0.0, t_now_s - r.t_last_seen_s);
    t.weight = weight(t.t_since_seen_s);
    if (t.weight < settings_.drop_weight) continue;
    out.push_back(t);
  }
  return out;
}

}  // namespace scs::perception
