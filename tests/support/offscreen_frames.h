#pragma once
// Helpers of the GL tests (run under xvfb-run): robots, offscreen renders, pixels,
// reference images.
#include <gtest/gtest.h>

#include <QColor>
#include <QImage>
#include <QRectF>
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

// Bounding box of geometries (meshes, primitives) in the frame they are placed in (empty
// for none, or only unreadable meshes).
[[nodiscard]] Eigen::AlignedBox3d geometry_box(const std::vector<Geometry>& geometries);
// Centre of the bounding box of a link's visual meshes/primitives, in the link frame;
// nullopt if the link has no visuals.
[[nodiscard]] std::optional<Eigen::Vector3d> visual_centre_L(const RobotModel& model, int link);
// The link itself or its nearest ancestor with visuals.
[[nodiscard]] int visible_link(const RobotModel& model, int link);
// World position of the centre of a link's visuals (or its nearest ancestor's).
[[nodiscard]] Eigen::Vector3d link_point_W(const Robot& robot, const render::FrameState& frame,
                                           int link);

// Pixel at a projected world point (nullopt if behind the camera or off the image).
[[nodiscard]] std::optional<QPoint> pixel_of(const render::Camera& camera, const QImage& image,
                                             const Eigen::Vector3d& p_W);
// Sub-pixel position of a projected world point (x right, y down); nullopt if behind the
// camera. Unlike pixel_of, it may lie off the image.
[[nodiscard]] std::optional<QPointF> project_px(const render::Camera& camera, const QImage& image,
                                                const Eigen::Vector3d& p_W);
// The screen rectangle that the corners of `box_B`, posed at X_WB, project into (empty
// if the box is empty or a corner is behind the camera).
[[nodiscard]] QRectF projected_box(const render::Camera& camera, const QImage& image,
                                   const Eigen::AlignedBox3d& box_B,
                                   const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity());
// Of `geometries` of each link (Link::visuals or Link::collisions), the union of their
// projected boxes, the links posed as in `frame`; `links` empty: every link.
[[nodiscard]] QRectF projected_links(const render::Camera& camera, const QImage& image,
                                     const RobotModel& model, const render::FrameState& frame,
                                     std::vector<Geometry> Link::*geometries,
                                     const std::vector<int>& links = {});
// Points in the shape's own frame S whose convex hull is the shape (corners, rims every 5
// degrees, an ellipsoid's surface every 2.5), from the sizes of OverlayShape::Kind.
[[nodiscard]] std::vector<Eigen::Vector3d> overlay_outline_S(const OverlayShape& shape);
// The screen rectangle the shapes' outlines project into (empty if a point is behind the
// camera): the bounding box of what they cover on screen.
[[nodiscard]] QRectF projected_shapes(const render::Camera& camera, const QImage& image,
                                      const std::vector<OverlayShape>& shapes);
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
  // Where they are: their bounding box (empty if none) and centroid (pixel centres).
  QRect bounds;
  QPointF centroid;
};
// `pixels` (optional): the differing pixels themselves.
[[nodiscard]] ImageDiff compare_images(const QImage& a, const QImage& b, int tolerance,
                                       std::vector<QPoint>* pixels = nullptr);

// The differing pixels all lie in `region` widened by `margin_px` (antialiased edges,
// rounding): what was drawn is where the thing projects, and nothing changed elsewhere.
[[nodiscard]] ::testing::AssertionResult changed_only_within(const ImageDiff& diff,
                                                             const QRectF& region,
                                                             double margin_px = 2.0);
// Their bounding box spans at least `share` of the region's width and of its height: what
// is drawn covers the thing, not a corner of it.
[[nodiscard]] ::testing::AssertionResult changed_across(const ImageDiff& diff, const QRectF& region,
                                                        double share);
// Their centroid lies within `max_px` of `expected`.
[[nodiscard]] ::testing::AssertionResult centred_near(const ImageDiff& diff,
                                                      const QPointF& expected, double max_px);
// Distance from `p` to the segment a-b.
[[nodiscard]] double distance_to_segment(const QPointF& p, const QPointF& a, const QPointF& b);

// Compares with tests/gl/reference/<name>.png: at most `max_fraction` of the pixels may
// differ by more than `tolerance` in a channel. With SCS_UPDATE_REFERENCE=1 the
// reference is (re)written instead and the check passes. On failure `why` says what
// differed and where the actual image was saved.
[[nodiscard]] bool matches_reference(const QImage& image, const std::string& name, int tolerance,
                                     double max_fraction, std::string* why);

}  // namespace scs::test
