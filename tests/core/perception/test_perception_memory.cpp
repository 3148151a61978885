// Object memory (§4.2): remembered out of view, weight exp(-t / t_o) decays, forgotten
// below the floor; association by id or by proximity; the whole pipeline at camera rate.
#include <gtest/gtest.h>

#include <cmath>

#include "core/perception/object_memory.h"
#include "support/perception_rig.h"

namespace scs::perception {
namespace {

using test::box;
using test::panda_in;
using test::scene_with;

DetectedObject seen(int id, const Eigen::Vector3d& p_WO, bool graspable = true) {
  DetectedObject d;
  d.id = id;
  d.p_WO = p_WO;
  d.extents_m = Eigen::Vector3d(0.05, 0.05, 0.05);
  d.graspable = graspable;
  return d;
}

TEST(PerceptionMemory, RemembersAndForgetsOverTime) {
  MemorySettings s;
  s.forget_time_constant_s = 2.0;
  s.drop_weight = 0.1;
  Expected<ObjectMemory> m = ObjectMemory::create(s);
  ASSERT_TRUE(m.ok());
  m->update({seen(4, {0.4, 0.0, 0.02}), seen(2, {0.5, 0.1, 0.02}), seen(9, {0.3, 0, 0}, false)},
            1.0);
  auto t = m->targets(1.0);
  ASSERT_EQ(t.size(), 2u) << "only graspable objects are stored";
  EXPECT_EQ(t[0].id, 2);  // by id
  EXPECT_EQ(t[1].id, 4);
  EXPECT_DOUBLE_EQ(t[0].weight, 1.0);
  EXPECT_DOUBLE_EQ(t[0].t_since_seen_s, 0.0);

  // Only object 2 is seen from now on: 4 decays monotonically, exp(-t / t_o).
  double last = 1.0;
  for (double time = 1.5; time <= 5.5; time += 0.5) {
    m->update({seen(2, {0.5, 0.1, 0.02})}, time);
    t = m->targets(time);
    ASSERT_EQ(t.size(), 2u) << time;
    EXPECT_DOUBLE_EQ(t[0].weight, 1.0);
    EXPECT_LT(t[1].weight, last);
    EXPECT_NEAR(t[1].weight, std::exp(-(time - 1.0) / 2.0), 1e-12);
    EXPECT_DOUBLE_EQ(t[1].t_since_seen_s, time - 1.0);
    EXPECT_TRUE(t[1].p_WO.isApprox(Eigen::Vector3d(0.4, 0.0, 0.02)));  // where it was seen
    last = t[1].weight;
  }
  // exp(-t/2) < 0.1 after t = 2 ln 10 = 4.6 s: left out of targets, then dropped.
  EXPECT_EQ(m->targets(5.7).size(), 1u);
  EXPECT_EQ(m->objects().size(), 2u);
  m->update({}, 5.7);
  ASSERT_EQ(m->objects().size(), 1u);
  EXPECT_EQ(m->objects()[0].id, 2);
  EXPECT_EQ(m->objects()[0].times_seen, 10);
  // Seen again: back at full weight.
  m->update({seen(4, {0.41, 0.0, 0.02})}, 6.0);
  EXPECT_EQ(m->targets(6.0).size(), 2u);
  // A clock going backwards counts as just seen.
  EXPECT_DOUBLE_EQ(m->weight(-1.0), 1.0);
  m->clear();
  EXPECT_TRUE(m->targets(6.0).empty());
}

TEST(PerceptionMemory, DetectionsWithoutIdMergeByProximity) {
  ObjectMemory m;  // default settings: merge within 5 cm
  m.update({seen(-1, {0.4, 0.0, 0.02})}, 0.0);
  ASSERT_EQ(m.objects().size(), 1u);
  const int id = m.objects()[0].id;
  EXPECT_GE(id, 0);
  m.update({seen(-1, {0.42, 0.01, 0.02})}, 0.1);  // moved 2.2 cm: the same object
  ASSERT_EQ(m.objects().size(), 1u);
  EXPECT_EQ(m.objects()[0].id, id);
  EXPECT_NEAR(m.objects()[0].p_WO.x(), 0.42, 1e-12);
  m.update({seen(-1, {0.6, 0.0, 0.02})}, 0.2);  // 18 cm away: another one
  ASSERT_EQ(m.objects().size(), 2u);
  EXPECT_NE(m.objects()[1].id, id);
  m.update({seen(3, {std::nan(""), 0, 0})}, 0.3);  // not a position: ignored
  EXPECT_EQ(m.objects().size(), 2u);
}

TEST(PerceptionMemory, BadSettingsAreClearErrors) {
  auto error_of = [](const MemorySettings& s) {
    Expected<ObjectMemory> m = ObjectMemory::create(s);
    return m.ok() ? std::string("ok") : m.error().str();
  };
  MemorySettings s;
  EXPECT_EQ(error_of(s), "ok");
  s.forget_time_constant_s = 0.0;
  EXPECT_NE(error_of(s).find("t_o must be positive, got 0 s"), std::string::npos) << error_of(s);
  EXPECT_NE(error_of(s).find("memory.forget_time_constant_s"), std::string::npos);
  s = {};
  s.drop_weight = 1.0;
  EXPECT_NE(error_of(s).find("memory.drop_weight"), std::string::npos);
  s = {};
  s.merge_distance_m = -1.0;
  EXPECT_NE(error_of(s).find("memory.merge_distance_m"), std::string::npos);
}

// --- the whole pipeline ------------------------------------------------------------------

TEST(PerceptionPipeline, ObjectLeavingTheViewIsRememberedThenForgotten) {
  auto loop = panda_in(scene_with({box("cube", Eigen::Vector3d(0.05, 0.05, 0.05), 0.45, -0.05)}));
  PerceptionSettings settings;
  settings.memory.forget_time_constant_s = 0.25;  // forgotten after 0.25 ln 20 = 0.75 s
  auto p = test::perception_on(*loop, settings);
  const int cube = loop->sim().object_index("cube");

  test::point_camera(loop.get(), settings.camera.X_EC, Eigen::Vector3d(0.40, -0.05, 0.42),
                     Eigen::Vector3d(0.45, -0.05, 0.0));
  const PerceptionOutput& first = p->update();
  ASSERT_EQ(first.targets.size(), 1u);
  EXPECT_EQ(first.targets[0].id, cube);
  EXPECT_DOUBLE_EQ(first.targets[0].weight, 1.0);
  const Eigen::Vector3d p_WO_seen = first.targets[0].p_WO;
  EXPECT_LT((p_WO_seen - Eigen::Vector3d(0.45, -0.05, 0.025)).norm(), 0.01);

  // Turn away: nothing graspable in view.
  test::point_camera(loop.get(), settings.camera.X_EC, Eigen::Vector3d(0.30, 0.30, 0.42),
                     Eigen::Vector3d(0.30, 0.55, 0.0));
  double last = 1.0;
  int frames_with_cube = 0;
  for (int step = 0; step < 1000; ++step) {
    loop->sim().step();
    if (!p->update_if_due()) continue;
    ASSERT_EQ(test::find_detection(p->output().detections, cube), nullptr) << "out of view";
    if (p->output().targets.empty()) break;
    ++frames_with_cube;
    const Target& t = p->output().targets[0];
    EXPECT_EQ(t.id, cube);
    EXPECT_LT(t.weight, last);
    EXPECT_TRUE(t.p_WO.isApprox(p_WO_seen)) << "remembered where it was seen";
    last = t.weight;
  }
  EXPECT_TRUE(p->output().targets.empty()) << "forgotten";
  EXPECT_TRUE(p->memory().objects().empty());
  // Frames at 30 Hz: forgotten after 0.75 s, i.e. 22 or 23 frames.
  EXPECT_NEAR(frames_with_cube, 22, 1);
}

TEST(PerceptionPipeline, UpdatesAtTheCameraRate) {
  auto loop = panda_in(scene_with({}));
  auto p = test::perception_on(*loop);
  int frames = 0;
  for (int step = 0; step < 1000; ++step) {
    loop->sim().step();
    frames += p->update_if_due() ? 1 : 0;
  }
  EXPECT_EQ(frames, 30);  // 1 s at 30 Hz
  EXPECT_EQ(p->frame_count(), 30);
  EXPECT_EQ(p->output().close_pixels, 0);
  EXPECT_TRUE(p->targets_now().empty());
}

TEST(PerceptionPipeline, BadSettingsAndLinkAreClearErrors) {
  auto loop = panda_in(scene_with({}));
  PerceptionSettings s;
  s.camera.intrinsics.height_px = -3;
  auto p = Perception::create(loop->sim(), "panda_hand_tcp", s);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().str().find("image size must be positive, got 128 x -3 px"), std::string::npos)
      << p.error().str();
  s = {};
  s.detector.fingertip_depth_m = -0.01;
  p = Perception::create(loop->sim(), "panda_hand_tcp", s);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().str().find("detector.fingertip_depth_m"), std::string::npos);
  s = {};
  s.memory.drop_weight = 0.0;
  p = Perception::create(loop->sim(), "panda_hand_tcp", s);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().str().find("memory.drop_weight"), std::string::npos);
  p = Perception::create(loop->sim(), "wrist_cam_link");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().str().find("has no link 'wrist_cam_link'"), std::string::npos);
  EXPECT_FALSE(validate(PerceptionSettings{}).has_value());
}

}  // namespace
}  // namespace scs::perception
