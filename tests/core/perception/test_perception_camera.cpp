// The simulated wrist camera: Simulation::ray_cast, depth + segment rendering, the
// close-pixel count between the fingers (eq. 23), bad settings.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/perception/wrist_camera.h"
#include "support/perception_rig.h"

namespace scs::perception {
namespace {

using test::box;
using test::panda_in;
using test::scene_with;

// --- Simulation::ray_cast --------------------------------------------------------------

TEST(PerceptionRayCast, HitsObjectsRobotAndNothing) {
  const Scene scene = scene_with({box("cube", Eigen::Vector3d(0.05, 0.05, 0.05), 0.45, -0.2)});
  auto loop = panda_in(scene);
  const Simulation& sim = loop->sim();
  const int cube = sim.object_index("cube");
  const int table = sim.object_index("table");
  const int hand = sim.model().link_index("panda_hand");
  const Eigen::Vector3d p_W_hand = sim.link_pose(hand).translation();

  std::vector<Ray> rays(4);
  rays[0] = {Eigen::Vector3d(0.45, -0.2, 0.5), Eigen::Vector3d(0.45, -0.2, -0.5)};  // cube top
  rays[1] = {Eigen::Vector3d(0.7, 0.3, 0.5), Eigen::Vector3d(0.7, 0.3, -0.5)};      // table
  rays[2] = {Eigen::Vector3d(0.7, 0.3, 0.5), Eigen::Vector3d(0.7, 0.3, 0.2)};       // short: air
  rays[3] = {p_W_hand + Eigen::Vector3d(0, 0, 0.5), p_W_hand};                      // onto the arm
  std::vector<RayHit> hits;
  sim.ray_cast(rays, &hits);
  ASSERT_EQ(hits.size(), 4u);

  EXPECT_TRUE(hits[0].hit);
  EXPECT_EQ(hits[0].object, cube);
  EXPECT_EQ(hits[0].link, -1);
  EXPECT_NEAR(hits[0].distance_m, 0.45, 1e-3);  // top face at z = 0.05
  EXPECT_NEAR(hits[0].p_W.z(), 0.05, 1e-3);
  EXPECT_NEAR(hits[0].n_W.z(), 1.0, 1e-6);
  EXPECT_NEAR(hits[0].fraction, 0.45, 1e-3);

  EXPECT_TRUE(hits[1].hit);
  EXPECT_EQ(hits[1].object, table);
  EXPECT_NEAR(hits[1].p_W.z(), 0.0, 1e-3);

  EXPECT_FALSE(hits[2].hit);
  EXPECT_EQ(hits[2].object, -1);
  EXPECT_EQ(hits[2].link, -1);
  EXPECT_DOUBLE_EQ(hits[2].fraction, 1.0);
  EXPECT_NEAR(hits[2].distance_m, 0.3, 1e-12);

  EXPECT_TRUE(hits[3].hit);
  EXPECT_EQ(hits[3].object, -1);
  EXPECT_GE(hits[3].link, 0);

  // Seeing through the robot: all of it, or the body of one link.
  RayCastOptions no_robot;
  no_robot.hit_robot = false;
  sim.ray_cast(rays, &hits, no_robot);
  EXPECT_FALSE(hits[3].hit && hits[3].link >= 0);
  EXPECT_EQ(hits[0].object, cube);  // objects still hit
  // Links out of range are ignored, not an error.
  RayCastOptions odd;
  odd.ignored_links = {999, -5};
  std::vector<RayHit> hits_odd;
  sim.ray_cast(rays, &hits_odd, odd);
  EXPECT_EQ(hits_odd[0].object, cube);
  EXPECT_GE(hits_odd[3].link, 0);
}

TEST(PerceptionRayCast, IgnoredLinkStandsForItsBody) {
  auto loop = panda_in(scene_with({}));
  const Simulation& sim = loop->sim();
  const RobotModel& m = sim.model();
  const int hand = m.link_index("panda_hand");
  const int tcp = m.link_index("panda_hand_tcp");  // virtual, fixed to the hand
  // Along the hand's y axis into the hand body's centre: only the hand is on the way.
  const Eigen::Isometry3d X_WH = sim.link_pose(hand);
  std::vector<Ray> rays = {
      {X_WH * Eigen::Vector3d(0.0, 0.3, 0.0392), X_WH * Eigen::Vector3d(0.0, 0.0, 0.0392)}};
  std::vector<RayHit> hits;
  sim.ray_cast(rays, &hits);
  ASSERT_TRUE(hits[0].hit);
  // Link 8, the hand and the TCP are fixed to link 7: one body, named by link 7.
  EXPECT_EQ(hits[0].link, m.link_index("panda_link7"));
  EXPECT_NEAR(hits[0].distance_m, 0.3 - 0.1025, 2e-3);  // the box is 0.205 long along y
  RayCastOptions o;
  o.ignored_links = {tcp};
  sim.ray_cast(rays, &hits, o);
  EXPECT_FALSE(hits[0].hit) << "ignoring the TCP link ignores the hand's body";
  // An empty batch is fine.
  std::vector<Ray> none;
  sim.ray_cast(none, &hits);
  EXPECT_TRUE(hits.empty());
}

// --- WristCamera -----------------------------------------------------------------------

TEST(PerceptionWristCamera, RendersDepthAndSegmentsOfTheScene) {
  const Scene scene = scene_with({box("cube", Eigen::Vector3d(0.05, 0.05, 0.05), 0.42, 0.0)});
  auto loop = panda_in(scene);
  const CameraSettings settings;
  test::point_camera(loop.get(), settings.X_EC, Eigen::Vector3d(0.42, 0.0, 0.45),
                     Eigen::Vector3d(0.42, 0.0, 0.0));
  Expected<WristCamera> cam = WristCamera::create(loop->sim(), "panda_hand_tcp", settings);
  ASSERT_TRUE(cam.ok()) << cam.error().str();
  CameraFrame frame;
  cam->render(&frame);
  ASSERT_EQ(frame.depth_m.size(), 128u * 96u);
  ASSERT_EQ(frame.segment.size(), 128u * 96u);
  EXPECT_TRUE(frame.X_WC.isApprox(cam->X_WC()));
  EXPECT_NEAR(frame.X_WC.translation().x(), 0.42, 1e-4);
  EXPECT_NEAR(frame.X_WC.translation().z(), 0.45, 1e-4);
  // The pixels round the centre look straight down at the cube's top, 0.40 m below.
  EXPECT_EQ(frame.segment_at(64, 48), loop->sim().object_index("cube"));
  EXPECT_NEAR(frame.depth(64, 48), 0.40, 2e-3);
  // Every pixel seen: the cube, the table, the fingers; depth finite where hit.
  int table = 0, cube = 0;
  for (std::size_t i = 0; i < frame.segment.size(); ++i) {
    if (frame.segment[i] == loop->sim().object_index("table")) ++table;
    if (frame.segment[i] == loop->sim().object_index("cube")) ++cube;
    EXPECT_EQ(frame.segment[i] == kSegmentNone, std::isinf(frame.depth_m[i])) << i;
  }
  EXPECT_GT(table, 6000);
  // Cube area: (0.05 m * 72 px / 0.40 m)^2 = 81 px.
  EXPECT_NEAR(cube, 81, 20);
}

TEST(PerceptionWristCamera, SeesTheFingersAsRobot) {
  auto loop = panda_in(scene_with({}));
  Expected<WristCamera> cam = WristCamera::create(loop->sim(), "panda_hand_tcp");
  ASSERT_TRUE(cam.ok()) << cam.error().str();
  CameraFrame frame;
  cam->render(&frame);
  int robot = 0;
  for (int s : frame.segment) robot += s == kSegmentRobot ? 1 : 0;
  EXPECT_GT(robot, 20) << "the open fingers are in the wrist camera's view";
  EXPECT_FALSE(cam->grasp_zone_px().empty());
}

TEST(PerceptionWristCamera, ClosePixelsRiseWithAnObjectBetweenTheFingers) {
  // A small cube held by nothing (static) exactly between the open fingers.
  auto empty_loop = panda_in(scene_with({}));
  const Eigen::Isometry3d X_WT = empty_loop->tcp_pose();
  SceneObject cube = box("cube", Eigen::Vector3d(0.03, 0.03, 0.03), 0, 0, 0, 0.0);
  cube.X_WO = X_WT;  // centred on the TCP, aligned with the hand
  auto loop = panda_in(scene_with({cube}));

  Expected<WristCamera> cam_empty = WristCamera::create(empty_loop->sim(), "panda_hand_tcp");
  Expected<WristCamera> cam = WristCamera::create(loop->sim(), "panda_hand_tcp");
  ASSERT_TRUE(cam.ok()) << cam.error().str();
  ASSERT_TRUE(cam_empty.ok()) << cam_empty.error().str();
  CameraFrame f_empty, f;
  cam_empty->render(&f_empty);
  cam->render(&f);
  EXPECT_EQ(cam_empty->close_pixels(f_empty), 0) << "the table far below is not close";
  const int px = cam->close_pixels(f);
  EXPECT_GT(px, 50) << "a cube between the fingers";

  // Closed fingers on nothing: the fingers enter the zone but are the robot, not an object.
  Eigen::VectorXd q = empty_loop->sim().q();
  for (const std::string& j : empty_loop->spec().gripper.joints) {
    const int qi = empty_loop->model()
                       .joints[static_cast<std::size_t>(empty_loop->model().joint_index(j))]
                       .q_index;
    q[qi] = empty_loop->spec().gripper.closed_position;
  }
  empty_loop->sim().set_joint_positions(q);
  cam_empty->render(&f_empty);
  EXPECT_EQ(cam_empty->close_pixels(f_empty), 0);
  // A frame of another size is no frame of this camera.
  CameraFrame wrong;
  EXPECT_EQ(cam->close_pixels(wrong), 0);
}

TEST(PerceptionWristCamera, BadSettingsAreClearErrors) {
  auto loop = panda_in(scene_with({}));
  const Simulation& sim = loop->sim();
  auto error_of = [&](const CameraSettings& s) {
    Expected<WristCamera> c = WristCamera::create(sim, "panda_hand_tcp", s);
    return c.ok() ? std::string("ok") : c.error().str();
  };
  CameraSettings s;
  s.intrinsics.width_px = 0;
  EXPECT_NE(error_of(s).find("image size must be positive, got 0 x 96 px"), std::string::npos)
      << error_of(s);
  EXPECT_NE(error_of(s).find("camera.intrinsics.width_px"), std::string::npos);
  s = {};
  s.intrinsics.fx_px = 0.0;
  EXPECT_NE(error_of(s).find("focal lengths must be positive"), std::string::npos) << error_of(s);
  s = {};
  s.intrinsics.cy_px = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of(s).find("principal point must be finite"), std::string::npos);
  s = {};
  s.max_range_m = -1.0;
  EXPECT_NE(error_of(s).find("range must be positive"), std::string::npos);
  s = {};
  s.rate_hz = 0.0;
  EXPECT_NE(error_of(s).find("frame rate must be positive"), std::string::npos);
  s = {};
  s.X_EC.linear() *= 2.0;
  EXPECT_NE(error_of(s).find("rigid transform"), std::string::npos);
  s = {};
  s.grasp_zone_half_extents_m.x() = 0.0;
  EXPECT_NE(error_of(s).find("grasp zone must be a finite box"), std::string::npos);
  s = {};
  // Looking backwards: the fingers are behind the camera.
  s.X_EC.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).matrix();
  EXPECT_NE(error_of(s).find("behind the camera"), std::string::npos) << error_of(s);
  s = {};
  // Looking sideways: the fingers are outside the image.
  s.X_EC.linear() = Eigen::AngleAxisd(-1.3, Eigen::Vector3d::UnitY()).matrix();
  s.X_EC.translation() = Eigen::Vector3d(0.0, 0.0, -0.3);
  EXPECT_NE(error_of(s).find("outside the image"), std::string::npos) << error_of(s);

  Expected<WristCamera> unknown = WristCamera::create(sim, "no_such_link");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().str().find("has no link 'no_such_link'"), std::string::npos);
  Expected<WristCamera> out_of_range = WristCamera::create(sim, 1000);
  ASSERT_FALSE(out_of_range.ok());
  EXPECT_NE(out_of_range.error().str().find("link index 1000 out of range"), std::string::npos);
}

}  // namespace
}  // namespace scs::perception
