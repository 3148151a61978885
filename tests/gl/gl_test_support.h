#pragma once
// Helpers of the GL tests (run under xvfb-run): robots, offscreen renders, pixels,
// reference images.
#include <QColor>
#include <QImage>
#include <memory>
#include <optional>
#include <string>

#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"
#include "render/renderer.h"
#include "render/scene_view.h"

namespace scs::test {

// A shipped robot by id, or a URDF file (with example-robot-data's package path).
[[nodiscard]] Robot load_test_robot(const std::string& id_or_path);
[[nodiscard]] Scene load_test_scene(const std::string& name);

// Options that do not depend on the machine's renderer (reference images).
[[nodiscard]] render::RenderOptions fixed_options(render::ShadowMode shadows, int msaa);

// An offscreen renderer with `robot` and `scene` (nullptr: none) uploaded; fails the
// test (ADD_FAILURE) and returns nullptr if GL is unavailable.
[[nodiscard]] std::unique_ptr<render::OffscreenRenderer> make_offscreen(
    int width, int height, const render::RenderOptions& options, const Robot* robot,
    const Scene* scene);

// Centre of the bounding box of a link's visual meshes/primitives, in the link frame;
// nullopt if the link has no visuals.
[[nodiscard]] std::optional<Eigen::Vector3d> visual_centre_L(const RobotModel& model, int link);
// The link itself or its nearest ancestor with visuals.
[[nodiscard]] int visible_link(const RobotModel& model, int link);

// Pixel at a projected world point (nullopt if behind the camera or off the image).
[[nodiscard]] std::optional<QPoint> pixel_of(const render::Camera& camera, const QImage& image,
                                             const Eigen::Vector3d& p_W);
// Largest channel difference of two colours.
[[nodiscard]] int color_distance(QColor a, QColor b);
// Of the 3x3 pixels around `p`, how many differ from `other` at the same place by more
// than `threshold`.
[[nodiscard]] int differing_around(const QImage& image, const QImage& other, QPoint p,
                                   int threshold = 30);
[[nodiscard]] double luminance(QColor c);  // 0..1

struct ImageDiff {
  std::size_t differing = 0;  // pixels with a channel differing by more than the tolerance
  double fraction = 0.0;
  int max_channel_diff = 0;
  bool size_mismatch = false;
};
[[nodiscard]] ImageDiff compare_images(const QImage& a, const QImage& b, int tolerance);

// Compares with tests/gl/reference/<name>.png: at most `max_fraction` of the pixels may
// differ by more than `tolerance` in a channel. With SCS_UPDATE_REFERENCE=1 the
// reference is (re)written instead and the check passes. On failure `why` says what
// differed and where the actual image was saved.
[[nodiscard]] bool matches_reference(const QImage& image, const std::string& name, int tolerance,
                                     double max_fraction, std::string* why);

}  // namespace scs::test
