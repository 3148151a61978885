// The renderer's mesh cache, visual aids, shadows and camera presets, and the
// `screenshot` and `bench render` subcommands.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <QOpenGLContext>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>

#include "support/cli_process.h"
#include "support/offscreen_frames.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using render::CameraPreset;
using render::ShadowMode;
using ::testing::HasSubstr;

constexpr int kW = 320, kH = 240;

TEST(MeshCacheInRenderer, EachFileIsReadOnceAcrossRobotsAndRenderers) {
  const Robot panda = test::load_test_robot("panda");
  // A second robot description using the same mesh files (through a symlink).
  const std::string dir = test::make_temp_dir("scs-gl-cache");
  std::filesystem::copy_file(test::assets_dir() + "/robots/panda/panda.urdf", dir + "/twin.urdf");
  std::filesystem::create_directory_symlink(test::assets_dir() + "/robots/panda/meshes",
                                            dir + "/meshes");
  const Robot twin = test::load_test_robot(dir + "/twin.urdf");

  auto host = test::make_offscreen(kW, kH, {}, nullptr, nullptr);  // its context is current
  ASSERT_TRUE(host);
  ASSERT_NE(QOpenGLContext::currentContext(), nullptr);
  auto cache = std::make_shared<MeshCache>();
  {
    render::Renderer a({}, cache), b({}, cache);
    const auto a_ready = a.initialize();
    ASSERT_TRUE(a_ready) << a_ready.error().message;
    const auto b_ready = b.initialize();
    ASSERT_TRUE(b_ready) << b_ready.error().message;
    EXPECT_TRUE(a.set_robot(panda.model).empty());
    EXPECT_TRUE(a.set_robot(panda.model).empty());  // set twice
    EXPECT_TRUE(b.set_robot(twin.model).empty());   // another robot, same files
    EXPECT_EQ(a.stats().meshes_loaded, 16u);
  }
  std::size_t files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(test::assets_dir() + "/robots/panda/meshes")) {
    EXPECT_EQ(cache->reads_of(entry.path().string()), 1u) << entry.path();
    ++files;
  }
  EXPECT_EQ(cache->files_read(), files);
}

TEST(MeshCacheInRenderer, AMissingMeshIsAWarningNamingTheFile) {
  const std::string dir = test::make_temp_dir("scs-gl-broken");
  test::write_file(dir + "/bad.dae", "<COLLADA><broken");
  test::write_file(dir + "/r.urdf",
                   "<robot name=\"r\"><link name=\"base\"><visual><geometry>"
                   "<mesh filename=\"bad.dae\"/></geometry></visual></link></robot>");
  const Robot robot = test::load_test_robot(dir + "/r.urdf");
  auto created = render::OffscreenRenderer::create(kW, kH, {});
  ASSERT_TRUE(created);
  const auto r = std::move(created.value());
  const auto warnings = r->renderer().set_robot(robot.model);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr(dir + "/bad.dae"));
  EXPECT_THAT(warnings[0], HasSubstr("cannot read mesh"));
  EXPECT_FALSE(r->render(render::still_frame(robot, nullptr), render::Camera{}).isNull());
}

// Each visual aid changes the picture, and only where the thing it shows projects.
class VisualAidsRender : public ::testing::Test {
 protected:
  void SetUp() override {
    robot_ = test::load_test_robot("panda");
    scene_ = test::load_test_scene("table");
    renderer_ = test::make_offscreen(kW, kH, {}, &robot_, &scene_);
    ASSERT_TRUE(renderer_);
    frame_ = render::still_frame(robot_, &scene_);
    camera_ = render::framing_camera(CameraPreset::kIso, frame_);
    none_.target_ghost = false;
    base_ = renderer_->render(frame_, camera_, none_);
  }
  // The picture with `flag` on, against base_ (the same frame without any aid).
  test::ImageDiff with(bool render::VisualAids::*flag, const render::FrameState& frame,
                       std::vector<QPoint>* pixels = nullptr) {
    render::VisualAids aids = none_;
    aids.*flag = true;
    const QImage image = renderer_->render(frame, camera_, aids);
    if (std::getenv("SCS_DUMP_VISUAL_AIDS") != nullptr) {
      (void)image.save(QStringLiteral("aid_%1.png").arg(dumped_++));
    }
    return test::compare_images(image, base_, 20, pixels);
  }
  QPointF at(const Eigen::Vector3d& p_W) {
    const std::optional<QPointF> p = test::project_px(camera_, base_, p_W);
    EXPECT_TRUE(p) << "in front of the camera: " << p_W.transpose();
    return p.value_or(QPointF());
  }

  Robot robot_;
  Scene scene_;
  std::unique_ptr<render::OffscreenRenderer> renderer_;
  render::FrameState frame_;
  render::Camera camera_;
  render::VisualAids none_;
  QImage base_;
  int dumped_ = 0;
};

TEST_F(VisualAidsRender, LinkFramesAreDrawnAtTheLinks) {
  const test::ImageDiff d = with(&render::VisualAids::link_frames, frame_);
  EXPECT_GT(d.differing, 50u);
  // Three axes of about 8 cm from every link's origin along its own axes.
  const Eigen::AlignedBox3d axes_L(Eigen::Vector3d::Constant(-0.01),
                                   Eigen::Vector3d::Constant(0.1));
  QRectF region;
  for (const Eigen::Isometry3d& X_WL : frame_.X_WL) {
    region = region.united(test::projected_box(camera_, base_, axes_L, X_WL));
  }
  EXPECT_TRUE(test::changed_only_within(d, region));
}

// The colour most changed from `before` among the 3x3 pixels around `p`.
QColor most_changed_around(const QImage& image, const QImage& before, QPoint p) {
  QColor drawn;
  int most = -1;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const QPoint q = p + QPoint(dx, dy);
      const int change = test::color_distance(image.pixelColor(q), before.pixelColor(q));
      if (change > most) {
        most = change;
        drawn = image.pixelColor(q);
      }
    }
  }
  return drawn;
}

TEST_F(VisualAidsRender, EachLinkFrameAxisShowsInItsColourAlongItsDirection) {
  // Most frames are inside the links' shells: leave those out (the same links, no
  // visuals) and every axis shows, x red, y green, z blue, from its link's origin. At
  // twice the size, so more axes are seen apart.
  Robot bare = robot_;
  for (Link& link : bare.model.links) link.visuals.clear();
  auto r = test::make_offscreen(2 * kW, 2 * kH, {}, &bare, &scene_);
  ASSERT_TRUE(r);
  const QImage before = r->render(frame_, camera_, none_);
  render::VisualAids frames = none_;
  frames.link_frames = true;
  const QImage image = r->render(frame_, camera_, frames);
  auto at = [&](const Eigen::Vector3d& p_W) {
    return test::project_px(camera_, image, p_W).value_or(QPointF(-100, -100));
  };
  struct Axis {
    std::size_t link;
    int axis;
    QPointF from, to;
  };
  std::vector<Axis> all;
  for (std::size_t l = 0; l < frame_.X_WL.size(); ++l) {
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Isometry3d& X_WL = frame_.X_WL[l];
      all.push_back(
          {l, axis, at(X_WL.translation()), at(X_WL * (0.08 * Eigen::Vector3d::Unit(axis)))});
    }
  }
  // Joint frames often share an origin: read an axis where no other one passes.
  int checked = 0;
  for (const Axis& a : all) {
    const QPointF mid = 0.6 * a.from + 0.4 * a.to;
    if (std::hypot(a.to.x() - a.from.x(), a.to.y() - a.from.y()) < 10.0) continue;  // end-on
    if (!QRectF(image.rect()).adjusted(2, 2, -2, -2).contains(mid)) continue;
    bool alone = true;
    for (const Axis& b : all) {
      if (&a != &b && test::distance_to_segment(mid, b.from, b.to) < 4.0) alone = false;
    }
    if (!alone) continue;
    const QColor drawn = most_changed_around(
        image, before, QPoint(static_cast<int>(mid.x()), static_cast<int>(mid.y())));
    const int c[3] = {drawn.red(), drawn.green(), drawn.blue()};
    EXPECT_GT(c[a.axis], std::max(c[(a.axis + 1) % 3], c[(a.axis + 2) % 3]) + 60)
        << robot_.model.links[a.link].name << " axis " << a.axis << ": "
        << drawn.name().toStdString();
    ++checked;
  }
  EXPECT_GE(checked, 12) << "axes seen clear of the others";
}

TEST_F(VisualAidsRender, CollisionGeometryCoversTheRobot) {
  const test::ImageDiff d = with(&render::VisualAids::collision_geometry, frame_);
  EXPECT_GT(d.differing, 500u);
  const QRectF region =
      test::projected_links(camera_, base_, robot_.model, frame_, &Link::collisions);
  EXPECT_TRUE(test::changed_only_within(d, region));
  EXPECT_TRUE(test::changed_across(d, region, 0.8)) << "every link's collision shapes";
}

TEST_F(VisualAidsRender, ContactPointsAreDotsAtTheContacts) {
  render::FrameState frame = frame_;
  // At the TCP (inside the hand) and on the blue cube's top (a red dot on the red cube
  // would hardly show).
  frame.contact_points_W = {frame.X_WT.translation(), Eigen::Vector3d(0.35, 0.05, 0.05)};
  std::vector<QPoint> pixels;
  const test::ImageDiff d = with(&render::VisualAids::contact_points, frame, &pixels);
  EXPECT_GT(d.differing, 10u);
  std::vector<QPointF> dots;
  for (const Eigen::Vector3d& p_W : frame.contact_points_W) dots.push_back(at(p_W));
  // Small dots (they are drawn on top, so even the one inside the hand shows): each
  // changed pixel is within a few pixels of a contact, and each contact has some.
  std::vector<int> near(dots.size(), 0);
  for (const QPoint& p : pixels) {
    const QPointF c(p.x() + 0.5, p.y() + 0.5);
    double nearest = INFINITY;
    for (std::size_t i = 0; i < dots.size(); ++i) {
      const double r = std::hypot(c.x() - dots[i].x(), c.y() - dots[i].y());
      nearest = std::min(nearest, r);
      near[i] += r < 3.0 ? 1 : 0;
    }
    EXPECT_LT(nearest, 5.0) << "changed pixel (" << p.x() << ", " << p.y() << ")";
  }
  for (std::size_t i = 0; i < dots.size(); ++i) {
    EXPECT_GE(near[i], 4) << "a dot at contact " << i;
  }
}

// The workspace sphere's centre link (the child of the first movable joint) and radius:
// the longest chain of joint offsets after it (the arm stretched out).
std::pair<int, double> shoulder_and_reach_m(const RobotModel& model) {
  auto joint_of = [&](std::size_t l) -> const Joint& {
    return model.joints[static_cast<std::size_t>(model.links[l].parent_joint)];
  };
  std::size_t shoulder = 1;
  while (shoulder + 1 < model.links.size() && !is_movable(joint_of(shoulder).type)) ++shoulder;
  std::vector<double> chain_m(model.links.size(), -1.0);  // -1: not past the shoulder
  chain_m[shoulder] = 0.0;
  double reach_m = 0.0;
  for (std::size_t l = shoulder + 1; l < chain_m.size(); ++l) {
    const double parent_m = chain_m[static_cast<std::size_t>(joint_of(l).parent_link)];
    if (parent_m < 0.0) continue;
    chain_m[l] = parent_m + joint_of(l).X_PJ.translation().norm();
    reach_m = std::max(reach_m, chain_m[l]);
  }
  return {static_cast<int>(shoulder), reach_m};
}

TEST_F(VisualAidsRender, WorkspaceBoundsAreASphereAboutTheShoulder) {
  // From far enough to see all of it (at the default framing it fills the view).
  camera_ = render::framing_camera(CameraPreset::kIso, frame_, 3.6);
  base_ = renderer_->render(frame_, camera_, none_);
  const test::ImageDiff d = with(&render::VisualAids::workspace_bounds, frame_);
  EXPECT_GT(d.differing, 2000u);
  const auto [shoulder, reach_m] = shoulder_and_reach_m(robot_.model);
  const Eigen::Vector3d p_WS = frame_.X_WL[static_cast<std::size_t>(shoulder)].translation();
  OverlayShape sphere;
  sphere.kind = OverlayShape::Kind::kSphere;
  sphere.X_WS.translation() = p_WS;
  sphere.size = Eigen::Vector3d::Constant(reach_m);
  const QRectF outline = test::projected_shapes(camera_, base_, {sphere});
  ASSERT_TRUE(QRectF(base_.rect()).contains(outline)) << "all of it in view";
  EXPECT_TRUE(test::changed_only_within(d, outline));
  // Its outline's top and sides show (its lower half is under the table and the floor).
  const QRectF changed(d.bounds.left(), d.bounds.top(), d.bounds.width(), d.bounds.height());
  EXPECT_NEAR(changed.left(), outline.left(), 3.0);
  EXPECT_NEAR(changed.right(), outline.right(), 3.0);
  EXPECT_NEAR(changed.top(), outline.top(), 3.0);
}

// The links the target ghost shows: the TCP's rigid body, up to the last movable joint
// above it, and everything below (the Panda's last link, hand and fingers).
std::vector<int> hand_links(const RobotModel& model, int tcp_link) {
  auto parent_joint = [&](int l) -> const Joint* {
    const int j = model.links[static_cast<std::size_t>(l)].parent_joint;
    return j < 0 ? nullptr : &model.joints[static_cast<std::size_t>(j)];
  };
  int root = tcp_link;
  while (parent_joint(root) != nullptr && !is_movable(parent_joint(root)->type)) {
    root = parent_joint(root)->parent_link;
  }
  std::vector<int> links;
  for (int l = 0; l < static_cast<int>(model.links.size()); ++l) {
    int a = l;
    while (a != root && parent_joint(a) != nullptr) a = parent_joint(a)->parent_link;
    if (a == root) links.push_back(l);
  }
  return links;
}

TEST_F(VisualAidsRender, TheTargetGhostIsDrawnAtTheTargetPose) {
  EXPECT_EQ(with(&render::VisualAids::target_ghost, frame_).differing, 0u) << "no target, no ghost";
  render::FrameState frame = frame_;
  const Eigen::Isometry3d X_delta(Eigen::Translation3d(0.0, 0.15, -0.1));
  frame.X_WT_target = X_delta * frame.X_WT;
  const test::ImageDiff d = with(&render::VisualAids::target_ghost, frame);
  EXPECT_GT(d.differing, 300u);
  // The hand posed at the target, and the target's axes (shorter than a link's).
  const std::vector<int> hand = hand_links(robot_.model, robot_.tcp_link);
  ASSERT_GE(hand.size(), 3u) << "the last link, the hand, the fingers";
  render::FrameState at_target = frame;
  for (int l : hand) {
    const auto i = static_cast<std::size_t>(l);
    at_target.X_WL[i] = X_delta * frame.X_WL[i];
  }
  const QRectF target_hand =
      test::projected_links(camera_, base_, robot_.model, at_target, &Link::visuals, hand);
  const QRectF region = target_hand.united(test::projected_box(
      camera_, base_,
      Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-0.01), Eigen::Vector3d::Constant(0.06)),
      *frame.X_WT_target));
  EXPECT_TRUE(test::changed_only_within(d, region));
  EXPECT_TRUE(test::changed_across(d, region, 0.7)) << "the whole hand";
  // Around the target, not the hand it came from.
  const QRectF actual =
      test::projected_links(camera_, base_, robot_.model, frame, &Link::visuals, hand);
  const QPointF c = d.centroid;
  const double to_target =
      std::hypot(c.x() - target_hand.center().x(), c.y() - target_hand.center().y());
  const double to_actual = std::hypot(c.x() - actual.center().x(), c.y() - actual.center().y());
  EXPECT_LT(to_target, to_actual) << "centroid " << to_target << " px from the target hand's, "
                                  << to_actual << " px from the actual hand's";
}

TEST(Shadows, EveryModeRendersAndShadowsDarkenTheTable) {
  const Robot robot = test::load_test_robot("panda");
  const Scene scene = test::load_test_scene("table");
  const render::FrameState frame = render::still_frame(robot, &scene);
  const render::Camera camera = render::framing_camera(CameraPreset::kTop, frame);
  auto image = [&](ShadowMode mode) {
    auto r = test::make_offscreen(kW, kH, test::fixed_options(mode, 1), &robot, &scene);
    if (!r) return QImage();
    QImage img = r->render(frame, camera);
    EXPECT_EQ(r->renderer().stats().shadows, mode);
    return img;
  };
  const QImage off = image(ShadowMode::kOff);
  for (ShadowMode mode : {ShadowMode::kPlanar, ShadowMode::kShadowMap}) {
    const QImage lit = image(mode);
    ASSERT_FALSE(lit.isNull());
    std::size_t darker = 0;
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        darker +=
            test::luminance(lit.pixelColor(x, y)) < test::luminance(off.pixelColor(x, y)) - 0.08
                ? 1
                : 0;
      }
    }
    // The robot's and the furniture's shadows cover a few percent of the view.
    EXPECT_GT(darker, static_cast<std::size_t>(kW * kH / 50)) << render::to_string(mode);
  }
}

TEST(CameraPresets, EveryPresetShowsTheRobot) {
  const Robot robot = test::load_test_robot("panda");
  const Scene scene = test::load_test_scene("table");
  auto r = test::make_offscreen(kW, kH, {}, &robot, &scene);
  ASSERT_TRUE(r);
  const render::FrameState frame = render::still_frame(robot, &scene);
  for (const std::string& name : render::camera_preset_names()) {
    const render::Camera camera =
        render::framing_camera(*render::camera_preset_from_name(name), frame);
    const QImage with_robot = r->render(frame, camera);
    (void)r->renderer().set_robot(RobotModel{});
    const QImage without = r->render(frame, camera);
    (void)r->renderer().set_robot(robot.model, robot.tcp_link);
    const auto p = test::pixel_of(
        camera, with_robot,
        frame.X_WL[static_cast<std::size_t>(robot.model.link_index("panda_link4"))].translation());
    ASSERT_TRUE(p.has_value()) << name;
    EXPECT_GE(test::differing_around(with_robot, without, *p), 5) << name;
  }
}

// --- the subcommands -------------------------------------------------------------

TEST(CliScreenshot, WritesAPngOfTheRequestedSize) {
  const std::string out = test::make_temp_dir("scs-gl-cli") + "/shot.png";
  const auto r = test::run_scstudio({"screenshot", "--robot", "jaco", "--camera", "side", "--size",
                                     "400x300", "--out", out, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 400);
  EXPECT_EQ(j["camera"], "side");
  EXPECT_GT(j["triangles_drawn"].get<int>(), 1000);
  const QImage image(QString::fromStdString(out));
  ASSERT_FALSE(image.isNull());
  EXPECT_EQ(image.size(), QSize(400, 300));

  // And it shows the Jaco where the side camera puts it. The background: the table scene
  // without a robot, from the same camera, with the screenshot's default options.
  const Robot jaco = test::load_test_robot("jaco");
  const Scene table = test::load_test_scene("table");
  const render::FrameState frame = render::still_frame(jaco, &table);
  const render::Camera camera = render::framing_camera(CameraPreset::kSide, frame);
  auto empty = test::make_offscreen(400, 300, test::fixed_options(ShadowMode::kShadowMap, 4),
                                    nullptr, &table);
  ASSERT_TRUE(empty);
  render::VisualAids aids;
  aids.target_ghost = false;
  const QImage background = empty->render(frame, camera, aids);
  // The scene, as the renderer draws it, except where the robot and its shadow are.
  std::vector<QPoint> changed;
  (void)test::compare_images(image, background, 30, &changed);
  const QRectF robot_px = test::projected_links(camera, image, jaco.model, frame, &Link::visuals)
                              .adjusted(-3, -3, 3, 3);
  std::size_t inside = 0;
  for (const QPoint& p : changed)
    inside += robot_px.contains(QPointF(p) + QPointF(0.5, 0.5)) ? 1 : 0;
  EXPECT_GT(inside, 2000u) << "the robot covers a good part of its box";
  EXPECT_LT(changed.size() - inside, 120000u * 3 / 100) << "elsewhere only its shadow differs";
  for (int link : {0, jaco.flange_link, jaco.model.link_index("j2s7s300_link_4")}) {
    const std::string name = jaco.model.links[static_cast<std::size_t>(link)].name;
    const auto p = test::pixel_of(camera, image, test::link_point_W(jaco, frame, link));
    ASSERT_TRUE(p) << name << " is in view";
    EXPECT_GE(test::differing_around(image, background, *p), 5) << "no robot at " << name;
  }
  // In its carbon colour, not the default grey.
  const auto p_link3 = test::pixel_of(
      camera, image, test::link_point_W(jaco, frame, jaco.model.link_index("j2s7s300_link_3")));
  ASSERT_TRUE(p_link3);
  EXPECT_LT(test::luminance(image.pixelColor(*p_link3)), 0.30)
      << image.pixelColor(*p_link3).name().toStdString();
}

TEST(CliScreenshot, BadInputIsExitCodeTwo) {
  const std::string dir = test::make_temp_dir("scs-gl-cli");
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--camera", "fisheye", "--out", dir + "/a.png"}, "unknown camera 'fisheye'"},
      {{"--size", "10x10", "--out", dir + "/a.png"}, "bad --size '10x10'"},
      {{"--size", "1280", "--out", dir + "/a.png"}, "bad --size '1280'"},
      {{"--out", "/nonexistent-dir/a.png"}, "cannot write '/nonexistent-dir/a.png'"},
      {{"--out", dir + "/a.txt"}, "cannot write images of type '.txt'"},
      {{"--robot", "r2d2", "--out", dir + "/a.png"}, "r2d2"},
      {{"--scene", "moon", "--out", dir + "/a.png"}, "moon"},
      {{}, "--out FILE.png is required"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"screenshot"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = test::run_scstudio(args);
    EXPECT_EQ(r.exit_code, 2) << c.message << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message));
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.png")) << "nothing written on bad input";
}

TEST(CliScreenshot, WithoutADisplayItSaysHowToGetOne) {
  const std::string display = std::getenv("DISPLAY") != nullptr ? std::getenv("DISPLAY") : "";
  ::unsetenv("DISPLAY");
  const auto r =
      test::run_scstudio({"screenshot", "--out", test::make_temp_dir("scs-gl-cli") + "/a.png"});
  if (!display.empty()) ::setenv("DISPLAY", display.c_str(), 1);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("needs a display: run under xvfb-run -a"));
}

TEST(CliBench, ReportsFramesPerSecondAsJson) {
  const auto r = test::run_scstudio(
      {"bench", "render", "--size", "320x240", "--frames", "10", "--warmup", "2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["fps"].get<double>(), 0.0);
  EXPECT_EQ(j["frames"], 10);
  EXPECT_GT(j["triangles_drawn"].get<int>(), 1000);
  EXPECT_LE(j["frame_ms"]["p10"].get<double>(), j["frame_ms"]["p90"].get<double>());
  EXPECT_GT(j["startup_to_first_frame_s"].get<double>(), 0.0);
  EXPECT_LT(j["startup_to_first_frame_s"].get<double>(), 30.0);
  EXPECT_EQ(j["simplification"]["meshes"], 16);

  const auto bad = test::run_scstudio({"bench", "render", "--frames", "0"});
  EXPECT_EQ(bad.exit_code, 2);
  const auto unknown = test::run_scstudio({"bench", "physics"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("unknown benchmark 'physics'"));
}

}  // namespace
}  // namespace scs
