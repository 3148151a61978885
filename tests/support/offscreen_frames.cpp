#include "support/offscreen_frames.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "core/geometry/mesh_asset.h"
#include "support/test_paths.h"

namespace scs::test {

Robot load_test_robot(const std::string& id_or_path) {
  UrdfLoadOptions options;
  options.packages.add("example-robot-data", example_robot_data_dir());
  auto robot = resolve_robot(id_or_path, options);
  if (!robot) throw std::runtime_error(robot.error().str());
  return std::move(robot).value();
}

Scene load_test_scene(const std::string& name) {
  auto scene = load_scene_by_name(name);
  if (!scene) throw std::runtime_error(scene.error().str());
  return std::move(scene).value();
}

render::RenderOptions fixed_options(render::ShadowMode shadows, int msaa) {
  render::RenderOptions options;
  options.shadows = shadows;
  options.msaa_samples = msaa;
  return options;
}

std::unique_ptr<render::OffscreenRenderer> make_offscreen(int width, int height,
                                                          const render::RenderOptions& options,
                                                          const Robot* robot, const Scene* scene) {
  auto created = render::OffscreenRenderer::create(width, height, options);
  if (!created) {
    ADD_FAILURE() << "no offscreen renderer: " << created.error().message;
    return nullptr;
  }
  std::unique_ptr<render::OffscreenRenderer> r = std::move(created.value());
  if (robot != nullptr) {
    const auto warnings = r->renderer().set_robot(robot->model, robot->tcp_link);
    EXPECT_TRUE(warnings.empty()) << warnings.front();
  }
  const auto warnings = r->renderer().set_scene(scene != nullptr ? *scene : Scene{});
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  return r;
}

Eigen::AlignedBox3d geometry_box(const std::vector<Geometry>& geometries) {
  Eigen::AlignedBox3d box;
  box.setEmpty();
  for (const Geometry& g : geometries) {
    Eigen::AlignedBox3d local;
    switch (g.type) {
      case Geometry::Type::kBox:
        local = Eigen::AlignedBox3d(-0.5 * g.box_size_m, 0.5 * g.box_size_m);
        break;
      case Geometry::Type::kCylinder:
        local = Eigen::AlignedBox3d(Eigen::Vector3d(-g.radius_m, -g.radius_m, -0.5 * g.length_m),
                                    Eigen::Vector3d(g.radius_m, g.radius_m, 0.5 * g.length_m));
        break;
      case Geometry::Type::kSphere:
        local = Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-g.radius_m),
                                    Eigen::Vector3d::Constant(g.radius_m));
        break;
      case Geometry::Type::kMesh: {
        auto mesh = MeshCache::shared()->get(g.mesh_path);
        if (!mesh) continue;
        const Eigen::AlignedBox3f& b = mesh.value()->bounds;
        local = Eigen::AlignedBox3d(b.min().cast<double>().cwiseProduct(g.mesh_scale),
                                    b.max().cast<double>().cwiseProduct(g.mesh_scale));
        break;
      }
    }
    for (int c = 0; c < 8; ++c) {
      box.extend(g.X_LG * local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
    }
  }
  return box;
}

std::optional<Eigen::Vector3d> visual_centre_L(const RobotModel& model, int link) {
  const Eigen::AlignedBox3d box = geometry_box(model.links[static_cast<std::size_t>(link)].visuals);
  if (box.isEmpty()) return std::nullopt;
  return box.center();
}

int visible_link(const RobotModel& model, int link) {
  while (link > 0 && model.links[static_cast<std::size_t>(link)].visuals.empty()) {
    const int j = model.links[static_cast<std::size_t>(link)].parent_joint;
    link = model.joints[static_cast<std::size_t>(j)].parent_link;
  }
  return link;
}

Eigen::Vector3d link_point_W(const Robot& robot, const render::FrameState& frame, int link) {
  const int l = visible_link(robot.model, link);
  const auto c_L = visual_centre_L(robot.model, l);
  EXPECT_TRUE(c_L.has_value()) << robot.model.links[static_cast<std::size_t>(l)].name;
  return frame.X_WL[static_cast<std::size_t>(l)] * c_L.value_or(Eigen::Vector3d::Zero());
}

std::optional<QPoint> pixel_of(const render::Camera& camera, const QImage& image,
                               const Eigen::Vector3d& p_W) {
  const auto px = camera.project(p_W, image.width(), image.height());
  if (!px) return std::nullopt;
  const QPoint p(static_cast<int>(std::floor(px->x())), static_cast<int>(std::floor(px->y())));
  if (p.x() < 1 || p.y() < 1 || p.x() >= image.width() - 1 || p.y() >= image.height() - 1) {
    return std::nullopt;
  }
  return p;
}

std::optional<QPointF> project_px(const render::Camera& camera, const QImage& image,
                                  const Eigen::Vector3d& p_W) {
  const auto px = camera.project(p_W, image.width(), image.height());
  if (!px) return std::nullopt;
  return QPointF(px->x(), px->y());
}

QRectF projected_box(const render::Camera& camera, const QImage& image,
                     const Eigen::AlignedBox3d& box_B, const Eigen::Isometry3d& X_WB) {
  if (box_B.isEmpty()) return {};
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (int c = 0; c < 8; ++c) {
    const auto px = project_px(
        camera, image, X_WB * box_B.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
    if (!px) return {};
    x0 = std::min(x0, px->x());
    y0 = std::min(y0, px->y());
    x1 = std::max(x1, px->x());
    y1 = std::max(y1, px->y());
  }
  return QRectF(QPointF(x0, y0), QPointF(x1, y1));
}

QRectF projected_links(const render::Camera& camera, const QImage& image, const RobotModel& model,
                       const render::FrameState& frame, std::vector<Geometry> Link::*geometries,
                       const std::vector<int>& links) {
  std::vector<int> all = links;
  if (all.empty()) {
    for (std::size_t l = 0; l < model.links.size(); ++l) all.push_back(static_cast<int>(l));
  }
  QRectF region;
  for (int l : all) {
    const auto i = static_cast<std::size_t>(l);
    const Eigen::AlignedBox3d box_L = geometry_box(model.links[i].*geometries);
    if (!box_L.isEmpty())
      region = region.united(projected_box(camera, image, box_L, frame.X_WL[i]));
  }
  return region;
}

namespace {

// Points every 5 degrees on the circle of radius r about z at height z.
void add_circle(double r, double z, std::vector<Eigen::Vector3d>* points) {
  for (int k = 0; k < 72; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 72.0;
    points->emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
}

}  // namespace

std::vector<Eigen::Vector3d> overlay_outline_S(const OverlayShape& shape) {
  const Eigen::Vector3d& s = shape.size;
  std::vector<Eigen::Vector3d> points;
  switch (shape.kind) {
    case OverlayShape::Kind::kCone:
      points.emplace_back(0.0, 0.0, 0.0);
      add_circle(std::abs(s.x()), s.z(), &points);
      break;
    case OverlayShape::Kind::kPatch:
    case OverlayShape::Kind::kBox:
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d sign((c & 1) ? 0.5 : -0.5, (c & 2) ? 0.5 : -0.5,
                                   (c & 4) ? 0.5 : -0.5);
        points.push_back(sign.cwiseProduct(s));
      }
      break;
    case OverlayShape::Kind::kSphere:  // an ellipsoid: its surface every 2.5 degrees
      for (int i = 0; i <= 72; ++i) {
        const double polar = std::numbers::pi * i / 72.0;
        for (int k = 0; k < 144; ++k) {
          const double azimuth = 2.0 * std::numbers::pi * k / 144.0;
          points.push_back(s.cwiseProduct(Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                                          std::sin(polar) * std::sin(azimuth),
                                                          std::cos(polar))));
        }
      }
      break;
    case OverlayShape::Kind::kCylinder:
      add_circle(s.x(), -0.5 * s.z(), &points);
      add_circle(s.x(), 0.5 * s.z(), &points);
      break;
    case OverlayShape::Kind::kArrow: {
      const double head = std::min(s.z() / 3.0, 6.0 * s.x());
      add_circle(s.x(), 0.0, &points);
      add_circle(2.0 * s.x(), s.z() - head, &points);
      points.emplace_back(0.0, 0.0, s.z());
      break;
    }
  }
  return points;
}

QRectF projected_shapes(const render::Camera& camera, const QImage& image,
                        const std::vector<OverlayShape>& shapes) {
  QRectF region;
  for (const OverlayShape& s : shapes) {
    for (const Eigen::Vector3d& p_S : overlay_outline_S(s)) {
      const auto p = project_px(camera, image, s.X_WS * p_S);
      if (!p) return {};
      region = region.united(QRectF(*p, QSizeF(1e-9, 1e-9)));
    }
  }
  return region;
}

int color_distance(QColor a, QColor b) {
  return std::max({std::abs(a.red() - b.red()), std::abs(a.green() - b.green()),
                   std::abs(a.blue() - b.blue())});
}

int differing_around(const QImage& image, const QImage& other, QPoint p, int threshold) {
  int n = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const QPoint q(p.x() + dx, p.y() + dy);
      n += color_distance(image.pixelColor(q), other.pixelColor(q)) > threshold ? 1 : 0;
    }
  }
  return n;
}

double luminance(QColor c) { return 0.2126 * c.redF() + 0.7152 * c.greenF() + 0.0722 * c.blueF(); }

ImageDiff compare_images(const QImage& a_in, const QImage& b_in, int tolerance,
                         std::vector<QPoint>* pixels) {
  ImageDiff d;
  if (a_in.size() != b_in.size()) {
    d.size_mismatch = true;
    d.fraction = 1.0;
    return d;
  }
  const QImage a = a_in.convertToFormat(QImage::Format_RGB32);
  const QImage b = b_in.convertToFormat(QImage::Format_RGB32);
  double sum_x = 0.0, sum_y = 0.0;
  for (int y = 0; y < a.height(); ++y) {
    const auto* ra = reinterpret_cast<const QRgb*>(a.constScanLine(y));
    const auto* rb = reinterpret_cast<const QRgb*>(b.constScanLine(y));
    for (int x = 0; x < a.width(); ++x) {
      const int m =
          std::max({std::abs(qRed(ra[x]) - qRed(rb[x])), std::abs(qGreen(ra[x]) - qGreen(rb[x])),
                    std::abs(qBlue(ra[x]) - qBlue(rb[x]))});
      d.max_channel_diff = std::max(d.max_channel_diff, m);
      if (m <= tolerance) continue;
      ++d.differing;
      d.bounds = d.bounds.united(QRect(x, y, 1, 1));
      sum_x += x + 0.5;
      sum_y += y + 0.5;
      if (pixels != nullptr) pixels->emplace_back(x, y);
    }
  }
  d.fraction = static_cast<double>(d.differing) / (static_cast<double>(a.width()) * a.height());
  if (d.differing > 0) {
    d.centroid = QPointF(sum_x, sum_y) / static_cast<double>(d.differing);
  }
  return d;
}

namespace {

std::string str(const QRectF& r) {
  std::ostringstream s;
  s << "[" << r.left() << ", " << r.right() << "] x [" << r.top() << ", " << r.bottom() << "]";
  return s.str();
}

}  // namespace

::testing::AssertionResult changed_only_within(const ImageDiff& diff, const QRectF& region,
                                               double margin_px) {
  if (diff.differing == 0) return ::testing::AssertionFailure() << "no pixel changed";
  if (region.isEmpty()) return ::testing::AssertionFailure() << "the expected region is empty";
  const QRectF wide = region.adjusted(-margin_px, -margin_px, margin_px, margin_px);
  // QRect's right() is one short of the pixel's right edge: compare pixel extents.
  const QRectF changed(diff.bounds.left(), diff.bounds.top(), diff.bounds.width(),
                       diff.bounds.height());
  if (wide.contains(changed)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << diff.differing << " changed pixels span x, y in " << str(changed)
         << ", outside where the thing projects: " << str(region) << " (+" << margin_px << " px)";
}

::testing::AssertionResult changed_across(const ImageDiff& diff, const QRectF& region,
                                          double share) {
  if (diff.bounds.width() >= share * region.width() &&
      diff.bounds.height() >= share * region.height()) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "the changed pixels span " << diff.bounds.width() << " x " << diff.bounds.height()
         << " px, less than " << share << " of the " << region.width() << " x " << region.height()
         << " px where the thing projects";
}

::testing::AssertionResult centred_near(const ImageDiff& diff, const QPointF& expected,
                                        double max_px) {
  if (diff.differing == 0) return ::testing::AssertionFailure() << "no pixel changed";
  const double d = std::hypot(diff.centroid.x() - expected.x(), diff.centroid.y() - expected.y());
  if (d <= max_px) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "the changed pixels' centroid (" << diff.centroid.x() << ", " << diff.centroid.y()
         << ") is " << d << " px from (" << expected.x() << ", " << expected.y() << "), more than "
         << max_px;
}

double distance_to_segment(const QPointF& p, const QPointF& a, const QPointF& b) {
  const QPointF ab = b - a, ap = p - a;
  const double len2 = QPointF::dotProduct(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(QPointF::dotProduct(ap, ab) / len2, 0.0, 1.0) : 0.0;
  const QPointF q = a + t * ab - p;
  return std::hypot(q.x(), q.y());
}

bool matches_reference(const QImage& image, const std::string& name, int tolerance,
                       double max_fraction, std::string* why) {
  const std::string path = std::string(SCS_SOURCE_DIR) + "/tests/gl/reference/" + name + ".png";
  const char* update = std::getenv("SCS_UPDATE_REFERENCE");
  if (update != nullptr && std::string(update) == "1") {
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    if (!image.save(QString::fromStdString(path), "PNG")) {
      *why = "cannot write reference " + path;
      return false;
    }
    std::cout << "[ reference ] wrote " << path << "\n";
    return true;
  }
  const QImage reference(QString::fromStdString(path));
  if (reference.isNull()) {
    *why = "no reference image " + path + " (make it with SCS_UPDATE_REFERENCE=1)";
    return false;
  }
  const ImageDiff d = compare_images(image, reference, tolerance);
  if (!d.size_mismatch && d.fraction <= max_fraction) return true;
  const std::string actual = make_temp_dir("scs-gl-actual") + "/" + name + ".png";
  (void)image.save(QString::fromStdString(actual), "PNG");
  *why = d.size_mismatch
             ? "size differs from " + path
             : std::to_string(d.differing) + " pixels (" + std::to_string(100.0 * d.fraction) +
                   " %) differ by more than " + std::to_string(tolerance) + " from " + path +
                   " (largest difference " + std::to_string(d.max_channel_diff) + ")";
  *why += "; this render: " + actual +
          "; if the change is intended, rerun with "
          "SCS_UPDATE_REFERENCE=1";
  return false;
}

}  // namespace scs::test
