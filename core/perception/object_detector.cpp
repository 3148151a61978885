#include "core/perception/object_detector.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace scs::perception {

namespace {

struct Box {
  int u0 = std::numeric_limits<int>::max(), v0 = std::numeric_limits<int>::max();
  int u1 = -1, v1 = -1;
  int count = 0;
};

// The rotated box of cv::minAreaRect as centre + two unit axes and half sizes, read off
// its corners so the result does not depend on OpenCV's angle convention (it changed in 4.5).
struct Axes {
  Eigen::Vector2d c, a, b;
  double half_a = 0.0, half_b = 0.0;
};

Axes axes_of(const cv::RotatedRect& r) {
  cv::Point2f p[4];
  r.points(p);
  const Eigen::Vector2d p0(p[0].x, p[0].y), p1(p[1].x, p[1].y), p2(p[2].x, p[2].y);
  Axes x;
  x.c = Eigen::Vector2d(r.center.x, r.center.y);
  const Eigen::Vector2d ea = p1 - p0, eb = p2 - p1;
  x.half_a = 0.5 * ea.norm();
  x.half_b = 0.5 * eb.norm();
  x.a = x.half_a > 0.0 ? Eigen::Vector2d(ea.normalized()) : Eigen::Vector2d::UnitX();
  x.b = x.half_b > 0.0 ? Eigen::Vector2d(eb.normalized()) : Eigen::Vector2d(-x.a.y(), x.a.x());
  return x;
}

std::string fmt(double v, int digits = 3) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

double median(std::vector<double>* v) {
  const auto mid = v->begin() + static_cast<std::ptrdiff_t>(v->size() / 2);
  std::nth_element(v->begin(), mid, v->end());
  return *mid;
}

// Image bounding box and pixel count per segment id.
std::vector<Box> segment_boxes(const CameraFrame& frame) {
  std::vector<Box> boxes;
  for (int v = 0; v < frame.height(); ++v) {
    for (int u = 0; u < frame.width(); ++u) {
      const int id = frame.segment_at(u, v);
      if (id < 0) continue;
      if (static_cast<std::size_t>(id) >= boxes.size())
        boxes.resize(static_cast<std::size_t>(id) + 1);
      Box& b = boxes[static_cast<std::size_t>(id)];
      b.u0 = std::min(b.u0, u);
      b.u1 = std::max(b.u1, u);
      b.v0 = std::min(b.v0, v);
      b.v1 = std::max(b.v1, v);
      ++b.count;
    }
  }
  return boxes;
}

// A segment's largest connected part, in a region of interest around it with room for
// its chasm band.
struct Part {
  cv::Rect roi;  // in the image
  cv::Mat mask;  // 255 on the part, in the roi
  int area_px = 0;
  bool cut = false;  // touches the image border
};

// 1. The largest connected part: an occluder can split a segment; the rest is too little
// to measure (a segmenter would report it as another segment). False if none is large
// enough.
bool largest_part(const CameraFrame& frame, int id, const Box& box, int pad, int min_px,
                  Part* out) {
  const int W = frame.width(), H = frame.height();
  const int ru0 = std::max(0, box.u0 - pad), rv0 = std::max(0, box.v0 - pad);
  const int ru1 = std::min(W - 1, box.u1 + pad), rv1 = std::min(H - 1, box.v1 + pad);
  const cv::Rect roi(ru0, rv0, ru1 - ru0 + 1, rv1 - rv0 + 1);
  cv::Mat mask(roi.height, roi.width, CV_8U, cv::Scalar(0));
  for (int y = 0; y < roi.height; ++y) {
    for (int x = 0; x < roi.width; ++x) {
      if (frame.segment_at(ru0 + x, rv0 + y) == id) mask.at<uchar>(y, x) = 255;
    }
  }
  cv::Mat labels, stats, centroids;
  const int n_labels = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = 0, best_area = 0;
  for (int l = 1; l < n_labels; ++l) {
    const int area = stats.at<int>(l, cv::CC_STAT_AREA);
    if (area > best_area) {
      best = l;
      best_area = area;
    }
  }
  if (best == 0 || best_area < min_px) return false;
  out->roi = roi;
  out->mask = (labels == best);
  out->area_px = best_area;
  const int pu0 = ru0 + stats.at<int>(best, cv::CC_STAT_LEFT);
  const int pv0 = rv0 + stats.at<int>(best, cv::CC_STAT_TOP);
  const int pu1 = pu0 + stats.at<int>(best, cv::CC_STAT_WIDTH) - 1;
  const int pv1 = pv0 + stats.at<int>(best, cv::CC_STAT_HEIGHT) - 1;
  out->cut = pu0 == 0 || pv0 == 0 || pu1 == W - 1 || pv1 == H - 1;
  return true;
}

// 2. The part's points in W from depth and the camera matrix (buffers reused across parts).
struct PartPoints {
  std::vector<cv::Point> pixels;
  std::vector<cv::Point2f> footprint;  // xy in W, relative to anchor_W
  std::vector<double> depths;
  Eigen::Vector2d anchor_W = Eigen::Vector2d::Zero();  // keeps float coordinates small
  double z_min = 0.0, z_max = 0.0, front = 0.0;
};

void part_points(const CameraFrame& frame, const Part& part, PartPoints* pts) {
  pts->pixels.clear();
  pts->footprint.clear();
  pts->depths.clear();
  pts->anchor_W = Eigen::Vector2d::Zero();
  pts->z_min = std::numeric_limits<double>::infinity();
  pts->z_max = -pts->z_min;
  pts->front = std::numeric_limits<double>::infinity();
  for (int y = 0; y < part.roi.height; ++y) {
    for (int x = 0; x < part.roi.width; ++x) {
      if (part.mask.at<uchar>(y, x) == 0) continue;
      const int u = part.roi.x + x, v = part.roi.y + y;
      const double z = frame.depth(u, v);
      if (!std::isfinite(z)) continue;
      const Eigen::Vector3d p_W = frame.X_WC * frame.point_C(u, v, z);
      if (pts->footprint.empty()) pts->anchor_W = p_W.head<2>();
      pts->pixels.emplace_back(u, v);
      pts->footprint.emplace_back(static_cast<float>(p_W.x() - pts->anchor_W.x()),
                                  static_cast<float>(p_W.y() - pts->anchor_W.y()));
      pts->depths.push_back(z);
      pts->z_min = std::min(pts->z_min, p_W.z());
      pts->z_max = std::max(pts->z_max, p_W.z());
      pts->front = std::min(pts->front, z);
    }
  }
}

// 4. Chasm band: dilated part minus the part, each pixel assigned to the side of the
// part's rotated image box it lies beyond, and compared with the object's surface next
// to it (the nearest depth of the part within ring_px: a min filter, cv::erode, over the
// part's depth). The object's own nearest point would not do: seen at a slant, the band
// beside its far half is deeper than its near edge by the object's own length, slab or
// not. Sets the four sides' fractions and the support heights seen below the object.
void chasm_band(const CameraFrame& frame, const Part& part, const PartPoints& pts,
                const cv::Mat& kernel, const DetectorSettings& s, DetectedObject* o,
                std::vector<double>* support_z) {
  const cv::Rect& roi = part.roi;
  cv::Mat grown;
  cv::dilate(part.mask, grown, kernel);
  const cv::Mat band = grown & ~part.mask;
  cv::Mat part_depth(roi.height, roi.width, CV_32F,
                     cv::Scalar(std::numeric_limits<float>::infinity()));
  for (int y = 0; y < roi.height; ++y) {
    for (int x = 0; x < roi.width; ++x) {
      if (part.mask.at<uchar>(y, x) != 0) {
        part_depth.at<float>(y, x) = frame.depth(roi.x + x, roi.y + y);
      }
    }
  }
  cv::Mat near_depth;
  cv::erode(part_depth, near_depth, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
            cv::Scalar(std::numeric_limits<float>::infinity()));
  const Axes img = axes_of(cv::minAreaRect(pts.pixels));
  Eigen::Vector4d total = Eigen::Vector4d::Zero(), deep = Eigen::Vector4d::Zero();
  support_z->clear();
  for (int y = 0; y < roi.height; ++y) {
    for (int x = 0; x < roi.width; ++x) {
      if (band.at<uchar>(y, x) == 0) continue;
      const int u = roi.x + x, v = roi.y + y;
      if (frame.segment_at(u, v) == kSegmentRobot) continue;  // hidden by the fingers
      const Eigen::Vector2d d = Eigen::Vector2d(u, v) - img.c;
      const double sa = d.dot(img.a) / std::max(img.half_a, 0.5);
      const double sb = d.dot(img.b) / std::max(img.half_b, 0.5);
      const int side = std::abs(sa) >= std::abs(sb) ? (sa >= 0.0 ? 0 : 1) : (sb >= 0.0 ? 2 : 3);
      const double z = frame.depth(u, v);
      total[side] += 1.0;
      const double surface = near_depth.at<float>(y, x);
      if (!std::isfinite(z)) {
        deep[side] += 1.0;  // no return: nothing there
        continue;
      }
      const double zw = (frame.X_WC * frame.point_C(u, v, z)).z();
      if (zw < pts.z_min - 1e-3) support_z->push_back(zw);
      // Room for the fingertips along the view (deeper than the object's edge) or down
      // along gravity (below its top: a side face seen at a slant meets the table with
      // no depth step, yet the fingers go down along it).
      if (z >= surface + s.fingertip_depth_m || zw <= pts.z_max - s.fingertip_depth_m) {
        deep[side] += 1.0;
      }
    }
  }
  for (int i = 0; i < 4; ++i) o->chasm_fraction[i] = total[i] > 0.0 ? deep[i] / total[i] : 0.0;
}

// 3. Extents: rotated minimal box of the footprint on the support plane (W's xy). Points
// are pixel centres, so the box misses about half a pixel's footprint on each side: add
// one ground sample distance (median depth / focal length).
void measure_extents(const CameraIntrinsics& k, PartPoints* pts, std::vector<double>* support_z,
                     DetectedObject* o) {
  const Axes foot = axes_of(cv::minAreaRect(pts->footprint));
  const double gsd = median(&pts->depths) * 2.0 / (k.fx_px + k.fy_px);
  double side_a = 2.0 * foot.half_a + gsd, side_b = 2.0 * foot.half_b + gsd;
  Eigen::Vector2d dir_w = foot.a;
  if (side_b > side_a) {
    std::swap(side_a, side_b);
    dir_w = foot.b;
  }
  // The bottom is the support seen beside the object (below all of its points); seen
  // from the front, the support is hidden and the lowest point is the bottom.
  const double z_bottom = support_z->empty() ? pts->z_min : std::min(pts->z_min, median(support_z));
  o->extents_m = Eigen::Vector3d(side_a, side_b, pts->z_max - z_bottom);
  o->p_WO = Eigen::Vector3d(pts->anchor_W.x() + foot.c.x(), pts->anchor_W.y() + foot.c.y(),
                            0.5 * (pts->z_max + z_bottom));
  double yaw = std::atan2(dir_w.y(), dir_w.x());
  if (yaw <= -M_PI / 2) yaw += M_PI;
  if (yaw > M_PI / 2) yaw -= M_PI;
  o->yaw_W_rad = yaw;
}

// 5. Filters; every failed one is named.
void judge(const DetectorSettings& s, const Eigen::Vector3d& p_WR, bool cut, DetectedObject* o) {
  const double across_a = std::min(o->chasm_fraction[0], o->chasm_fraction[1]);
  const double across_b = std::min(o->chasm_fraction[2], o->chasm_fraction[3]);
  const bool chasm = std::max(across_a, across_b) >= s.min_chasm_fraction;
  std::vector<std::string> why;
  if (cut) why.push_back("cut off by the image border (extents unknown)");
  const double e_min = o->extents_m.minCoeff(), e_max = o->extents_m.maxCoeff();
  if (e_min < s.min_extent_m) {
    why.push_back("too small (" + fmt(e_min) + " m < " + fmt(s.min_extent_m) + " m)");
  }
  if (e_max > s.max_extent_m) {
    why.push_back("too large (" + fmt(e_max) + " m > " + fmt(s.max_extent_m) + " m)");
  }
  if (o->extents_m.y() > s.gripper_max_opening_m) {
    why.push_back("wider than the gripper opening (" + fmt(o->extents_m.y()) + " m > " +
                  fmt(s.gripper_max_opening_m) + " m)");
  }
  const double reach = (o->p_WO - p_WR).norm();
  if (reach > s.reach_m) {
    why.push_back("beyond reach (" + fmt(reach) + " m > " + fmt(s.reach_m) + " m)");
  }
  if (!chasm) {
    why.push_back("no chasm beside it for the fingertips (" +
                  fmt(100.0 * std::max(across_a, across_b), 0) + " % of two opposite sides " +
                  fmt(s.fingertip_depth_m) + " m deeper than its edge, need " +
                  fmt(100.0 * s.min_chasm_fraction, 0) + " %)");
  }
  o->graspable = why.empty();
  for (std::size_t i = 0; i < why.size(); ++i) o->reject_reason += (i ? "; " : "") + why[i];
}

}  // namespace

Expected<ObjectDetector> ObjectDetector::create(const DetectorSettings& settings) {
  if (auto d = validate(settings)) return *d;
  return ObjectDetector(settings);
}

std::vector<DetectedObject> ObjectDetector::detect(const CameraFrame& frame,
                                                   const Eigen::Vector3d& p_WR) const {
  std::vector<DetectedObject> out;
  const int W = frame.width(), H = frame.height();
  const auto n = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
  if (W <= 0 || H <= 0 || frame.depth_m.size() != n || frame.segment.size() != n) return out;
  const DetectorSettings& s = settings_;
  const std::vector<Box> boxes = segment_boxes(frame);
  const cv::Mat kernel =
      cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * s.ring_px + 1, 2 * s.ring_px + 1));
  PartPoints pts;
  std::vector<double> support_z;
  for (std::size_t id = 0; id < boxes.size(); ++id) {
    if (boxes[id].count < s.min_segment_px) continue;
    Part part;
    if (!largest_part(frame, static_cast<int>(id), boxes[id], s.ring_px + 1, s.min_segment_px,
                      &part)) {
      continue;
    }
    part_points(frame, part, &pts);
    if (pts.pixels.empty()) continue;
    DetectedObject o;
    o.id = static_cast<int>(id);
    o.pixel_count = part.area_px;
    o.front_depth_m = pts.front;
    chasm_band(frame, part, pts, kernel, s, &o, &support_z);
    measure_extents(frame.intrinsics, &pts, &support_z, &o);
    judge(s, p_WR, part.cut, &o);
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace scs::perception
