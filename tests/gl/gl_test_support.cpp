#include "gl/gl_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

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
  std::string error;
  auto r = render::OffscreenRenderer::create(width, height, options, &error);
  if (!r) {
    ADD_FAILURE() << "no offscreen renderer: " << error;
    return nullptr;
  }
  if (robot != nullptr) {
    const auto warnings = r->renderer().set_robot(robot->model, robot->tcp_link);
    EXPECT_TRUE(warnings.empty()) << warnings.front();
  }
  const auto warnings = r->renderer().set_scene(scene != nullptr ? *scene : Scene{});
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  return r;
}

std::optional<Eigen::Vector3d> visual_centre_L(const RobotModel& model, int link) {
  Eigen::AlignedBox3d box;
  box.setEmpty();
  for (const Geometry& g : model.links[static_cast<std::size_t>(link)].visuals) {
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

ImageDiff compare_images(const QImage& a_in, const QImage& b_in, int tolerance) {
  ImageDiff d;
  if (a_in.size() != b_in.size()) {
    d.size_mismatch = true;
    d.fraction = 1.0;
    return d;
  }
  const QImage a = a_in.convertToFormat(QImage::Format_RGB32);
  const QImage b = b_in.convertToFormat(QImage::Format_RGB32);
  for (int y = 0; y < a.height(); ++y) {
    const auto* ra = reinterpret_cast<const QRgb*>(a.constScanLine(y));
    const auto* rb = reinterpret_cast<const QRgb*>(b.constScanLine(y));
    for (int x = 0; x < a.width(); ++x) {
      const int m =
          std::max({std::abs(qRed(ra[x]) - qRed(rb[x])), std::abs(qGreen(ra[x]) - qGreen(rb[x])),
                    std::abs(qBlue(ra[x]) - qBlue(rb[x]))});
      d.max_channel_diff = std::max(d.max_channel_diff, m);
      d.differing += m > tolerance ? 1 : 0;
    }
  }
  d.fraction = static_cast<double>(d.differing) / (static_cast<double>(a.width()) * a.height());
  return d;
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
