// The post-processing of §4.2 on rendered frames: extents and centres from depth and the
// camera matrix (within 1 cm), the chasm check, reach and size filters, bad settings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/perception/object_detector.h"
#include "support/perception_rig.h"

namespace scs::perception {
namespace {

using test::box;
using test::cylinder;
using test::find_detection;
using test::panda_in;
using test::scene_with;

// Detections of one frame with the camera at p_W_eye looking at p_W_target.
std::vector<DetectedObject> detect_from(ControlLoop* loop, const Eigen::Vector3d& p_W_eye,
                                        const Eigen::Vector3d& p_W_target,
                                        const DetectorSettings& detector = {}) {
  const CameraSettings camera;
  test::point_camera(loop, camera.X_EC, p_W_eye, p_W_target);
  Expected<WristCamera> cam = WristCamera::create(loop->sim(), loop->spec().tcp_link, camera);
  if (!cam.ok()) throw std::runtime_error(cam.error().str());
  CameraFrame frame;
  cam->render(&frame);
  Expected<ObjectDetector> det = ObjectDetector::create(detector);
  if (!det.ok()) throw std::runtime_error(det.error().str());
  return det->detect(frame, Eigen::Vector3d::Zero());
}

struct Truth {
  std::string name;
  Eigen::Vector3d extents_m;  // (w >= d, h)
  Eigen::Vector3d p_WO;       // centre
};

void expect_found(const Simulation& sim, const std::vector<DetectedObject>& detections,
                  const Truth& truth) {
  SCOPED_TRACE(truth.name);
  const DetectedObject* d = find_detection(detections, sim.object_index(truth.name));
  ASSERT_NE(d, nullptr) << "not detected";
  EXPECT_TRUE(d->graspable) << d->reject_reason << " " << d->chasm_fraction.transpose();
  EXPECT_TRUE(d->reject_reason.empty());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(d->extents_m[i], truth.extents_m[i], 0.01) << "extent " << i;
  }
  EXPECT_LT((d->p_WO - truth.p_WO).norm(), 0.01)
      << "centre " << d->p_WO.transpose() << " vs " << truth.p_WO.transpose();
  EXPECT_GE(d->pixel_count, 15);
  EXPECT_GT(d->front_depth_m, 0.1);
}

Scene three_objects() {
  return scene_with({box("cube", Eigen::Vector3d(0.05, 0.05, 0.05), 0.40, -0.10, 0.3),
                     box("tall_box", Eigen::Vector3d(0.04, 0.06, 0.10), 0.45, 0.08, -0.4),
                     cylinder("can", 0.03, 0.08, 0.55, -0.02)});
}

const std::vector<Truth> kThreeObjects = {
    {"cube", {0.05, 0.05, 0.05}, {0.40, -0.10, 0.025}},
    {"tall_box", {0.06, 0.04, 0.10}, {0.45, 0.08, 0.05}},
    {"can", {0.06, 0.06, 0.08}, {0.55, -0.02, 0.04}},
};

TEST(PerceptionDetector, ExtentsAndCentresWithinOneCentimetreSeenObliquely) {
  auto loop = panda_in(three_objects());
  const auto detections =
      detect_from(loop.get(), Eigen::Vector3d(0.22, 0.0, 0.42), Eigen::Vector3d(0.47, 0.0, 0.0));
  for (const Truth& t : kThreeObjects) expect_found(loop->sim(), detections, t);
  // The cube's w side lies along its yaw (0.3 rad) or across it: a square has both.
  const DetectedObject* cube = find_detection(detections, loop->sim().object_index("cube"));
  ASSERT_NE(cube, nullptr);
  const double yaw_mod = std::fmod(cube->yaw_W_rad - 0.3 + 2.0 * M_PI, M_PI / 2);
  EXPECT_LT(std::min(yaw_mod, M_PI / 2 - yaw_mod), 0.1) << cube->yaw_W_rad;
  // The tall box's long side (6 cm) is its y axis, at yaw -0.4 + pi/2.
  const DetectedObject* tall = find_detection(detections, loop->sim().object_index("tall_box"));
  ASSERT_NE(tall, nullptr);
  const double d_yaw = std::remainder(tall->yaw_W_rad - (-0.4 + M_PI / 2), M_PI);
  EXPECT_LT(std::abs(d_yaw), 0.15) << tall->yaw_W_rad;
}

TEST(PerceptionDetector, ExtentsAndCentresWithinOneCentimetreSeenFromAbove) {
  auto loop = panda_in(three_objects());
  const auto detections =
      detect_from(loop.get(), Eigen::Vector3d(0.47, 0.0, 0.45), Eigen::Vector3d(0.47, 0.0, 0.0));
  for (const Truth& t : kThreeObjects) expect_found(loop->sim(), detections, t);
}

TEST(PerceptionDetector, TableIsNoObject) {
  auto loop = panda_in(three_objects());
  const auto detections =
      detect_from(loop.get(), Eigen::Vector3d(0.47, 0.0, 0.45), Eigen::Vector3d(0.47, 0.0, 0.0));
  const DetectedObject* table = find_detection(detections, loop->sim().object_index("table"));
  ASSERT_NE(table, nullptr);
  EXPECT_FALSE(table->graspable);
  EXPECT_NE(table->reject_reason.find("cut off by the image border"), std::string::npos)
      << table->reject_reason;
  // In increasing id order.
  for (std::size_t i = 1; i < detections.size(); ++i) {
    EXPECT_LT(detections[i - 1].id, detections[i].id);
  }
}

TEST(PerceptionDetector, FlatSlabHasNoChasmAndIsRejected) {
  auto loop = panda_in(scene_with({box("slab", Eigen::Vector3d(0.20, 0.20, 0.01), 0.48, 0.06),
                                   box("tile", Eigen::Vector3d(0.06, 0.06, 0.015), 0.42, -0.16),
                                   box("cube", Eigen::Vector3d(0.05, 0.05, 0.05), 0.52, -0.16)}));
  for (const Eigen::Vector3d& eye :
       {Eigen::Vector3d(0.46, -0.04, 0.45), Eigen::Vector3d(0.25, -0.04, 0.40)}) {
    SCOPED_TRACE(eye.transpose());
    const auto detections = detect_from(loop.get(), eye, Eigen::Vector3d(0.47, -0.04, 0.0));
    const DetectedObject* slab = find_detection(detections, loop->sim().object_index("slab"));
    ASSERT_NE(slab, nullptr);
    EXPECT_FALSE(slab->graspable);
    EXPECT_NE(slab->reject_reason.find("no chasm beside it for the fingertips"), std::string::npos)
        << slab->reject_reason;
    EXPECT_NE(slab->reject_reason.find("wider than the gripper opening (0."), std::string::npos)
        << slab->reject_reason;
    EXPECT_NEAR(slab->extents_m.x(), 0.20, 0.01);
    EXPECT_NEAR(slab->extents_m.y(), 0.20, 0.01);
    EXPECT_NEAR(slab->extents_m.z(), 0.01, 0.01);
    // A tile small enough for the gripper: the chasm is the only reason.
    const DetectedObject* tile = find_detection(detections, loop->sim().object_index("tile"));
    ASSERT_NE(tile, nullptr);
    EXPECT_FALSE(tile->graspable);
    EXPECT_EQ(tile->reject_reason.rfind("no chasm beside it for the fingertips (", 0), 0u)
        << tile->reject_reason;
    EXPECT_EQ(tile->reject_reason.find(';'), std::string::npos) << tile->reject_reason;
    // Seen at a slant the far side may show a step (the table behind the edge), but no
    // two opposite sides do.
    const Eigen::Vector4d& f = tile->chasm_fraction;
    EXPECT_LT(std::max(std::min(f[0], f[1]), std::min(f[2], f[3])), 0.6) << f.transpose();
    // The 5 cm cube next to it has chasms all round.
    const DetectedObject* cube = find_detection(detections, loop->sim().object_index("cube"));
    ASSERT_NE(cube, nullptr);
    EXPECT_TRUE(cube->graspable) << cube->reject_reason;
    EXPECT_GT(cube->chasm_fraction.minCoeff(), 0.6) << cube->chasm_fraction.transpose();
  }
}

TEST(PerceptionDetector, BeyondReachAndTooWideAreRejected) {
  auto loop =
      panda_in(scene_with({box("far_cube", Eigen::Vector3d(0.05, 0.05, 0.05), 0.95, 0.0),
                           box("big_cube", Eigen::Vector3d(0.10, 0.10, 0.10), 0.85, -0.2)}));
  const auto detections =
      detect_from(loop.get(), Eigen::Vector3d(0.55, -0.05, 0.40), Eigen::Vector3d(0.90, -0.1, 0.0));
  const DetectedObject* far = find_detection(detections, loop->sim().object_index("far_cube"));
  ASSERT_NE(far, nullptr);
  EXPECT_FALSE(far->graspable);
  EXPECT_EQ(far->reject_reason.rfind("beyond reach (0.9", 0), 0u) << far->reject_reason;
  EXPECT_NE(far->reject_reason.find(" m > 0.855 m)"), std::string::npos) << far->reject_reason;
  EXPECT_NEAR(far->extents_m.x(), 0.05, 0.01);
  const DetectedObject* big = find_detection(detections, loop->sim().object_index("big_cube"));
  ASSERT_NE(big, nullptr);
  EXPECT_FALSE(big->graspable);
  EXPECT_NE(big->reject_reason.find("wider than the gripper opening (0.1"), std::string::npos)
      << big->reject_reason;
  EXPECT_NE(big->reject_reason.find("m > 0.080 m)"), std::string::npos) << big->reject_reason;

  // With a longer reach the far cube is a target.
  DetectorSettings longer;
  longer.reach_m = 1.2;
  const auto again = detect_from(loop.get(), Eigen::Vector3d(0.55, -0.05, 0.40),
                                 Eigen::Vector3d(0.90, -0.1, 0.0), longer);
  const DetectedObject* far2 = find_detection(again, loop->sim().object_index("far_cube"));
  ASSERT_NE(far2, nullptr);
  EXPECT_TRUE(far2->graspable) << far2->reject_reason;
}

TEST(PerceptionDetector, SyntheticFramesAndBadInput) {
  // A hand-made frame: a 6 x 6 px square at depth 0.5 on a background at 0.6, looking
  // straight down from 0.6 m above W's origin.
  CameraFrame f;
  f.intrinsics.width_px = 40;
  f.intrinsics.height_px = 30;
  f.intrinsics.fx_px = f.intrinsics.fy_px = 50.0;
  f.intrinsics.cx_px = 19.5;
  f.intrinsics.cy_px = 14.5;
  f.X_WC.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).matrix();  // z down
  f.X_WC.translation() = Eigen::Vector3d(0.0, 0.0, 0.6);
  f.depth_m.assign(40 * 30, 0.6f);
  f.segment.assign(40 * 30, 0);
  for (int v = 12; v < 18; ++v) {
    for (int u = 17; u < 23; ++u) {
      f.depth_m[static_cast<std::size_t>(v * 40 + u)] = 0.5f;
      f.segment[static_cast<std::size_t>(v * 40 + u)] = 3;
    }
  }
  f.segment[0] = 7;  // one stray pixel: below min_segment_px, not reported
  const ObjectDetector det;
  auto out = det.detect(f, Eigen::Vector3d::Zero());
  ASSERT_EQ(out.size(), 2u);  // the background (id 0) and the square (id 3)
  EXPECT_EQ(out[0].id, 0);
  EXPECT_FALSE(out[0].graspable);
  const DetectedObject& sq = out[1];
  EXPECT_EQ(sq.id, 3);
  EXPECT_EQ(sq.pixel_count, 36);
  EXPECT_TRUE(sq.graspable) << sq.reject_reason;
  // 6 px at 0.5 m / 50 px = 0.06 m wide: 5 pixel spacings + one ground sample distance.
  EXPECT_NEAR(sq.extents_m.x(), 0.06, 1e-3);
  EXPECT_NEAR(sq.extents_m.y(), 0.06, 1e-3);
  EXPECT_NEAR(sq.p_WO.x(), 0.0, 1e-6);
  EXPECT_NEAR(sq.p_WO.y(), 0.0, 1e-6);
  EXPECT_NEAR(sq.extents_m.z(), 0.10, 1e-3);  // top at 0.1, background (support) at 0
  EXPECT_NEAR(sq.p_WO.z(), 0.05, 1e-3);
  EXPECT_NEAR(sq.front_depth_m, 0.5, 1e-6);
  EXPECT_DOUBLE_EQ(sq.chasm_fraction.minCoeff(), 1.0);

  // Square shallower than the fingertips: no chasm.
  for (float& d : f.depth_m) d = d < 0.55f ? 0.59f : d;
  out = det.detect(f, Eigen::Vector3d::Zero());
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FALSE(out[1].graspable);
  EXPECT_NE(out[1].reject_reason.find("no chasm"), std::string::npos);
  // A broken frame gives nothing.
  f.depth_m.pop_back();
  EXPECT_TRUE(det.detect(f, Eigen::Vector3d::Zero()).empty());

  auto error_of = [](const DetectorSettings& s) {
    Expected<ObjectDetector> d = ObjectDetector::create(s);
    return d.ok() ? std::string("ok") : d.error().str();
  };
  EXPECT_EQ(error_of({}), "ok");
  DetectorSettings s;
  s.fingertip_depth_m = 0.0;
  EXPECT_NE(error_of(s).find("detector.fingertip_depth_m"), std::string::npos) << error_of(s);
  s = {};
  s.min_chasm_fraction = 1.5;
  EXPECT_NE(error_of(s).find("must be in (0, 1], got 1.5"), std::string::npos) << error_of(s);
  s = {};
  s.ring_px = 0;
  EXPECT_NE(error_of(s).find("detector.ring_px"), std::string::npos);
  s = {};
  s.max_extent_m = 0.001;
  EXPECT_NE(error_of(s).find("need 0 <= min < max"), std::string::npos);
  s = {};
  s.reach_m = std::nan("");
  EXPECT_NE(error_of(s).find("detector.reach_m"), std::string::npos);
  s = {};
  s.gripper_max_opening_m = -0.1;
  EXPECT_NE(error_of(s).find("detector.gripper_max_opening_m"), std::string::npos);
  s = {};
  s.min_segment_px = 0;
  EXPECT_NE(error_of(s).find("detector.min_segment_px"), std::string::npos);
}

}  // namespace
}  // namespace scs::perception
