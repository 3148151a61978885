#include "core/sct/sct_yaml_units.h"

#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <vector>

#include "core/common/yaml_reader.h"

namespace scs::sct::yaml_detail {

double rad_of_deg(double deg) { return deg * kRadPerDeg; }

Eigen::Matrix3d rotation_of_rpy_deg(const Eigen::Vector3d& deg) {
  return rpy_to_rotation(
      Eigen::Vector3d(rad_of_deg(deg.x()), rad_of_deg(deg.y()), rad_of_deg(deg.z())));
}

namespace {

// `v` rounded as std::to_chars formats it (locale-independent, unlike printf).
double rounded(double v, std::chars_format format, int precision) {
  char buf[400];  // fixed format of a large double is long
  const auto written = std::to_chars(buf, buf + sizeof buf, v, format, precision);
  if (written.ec != std::errc()) return v;
  double out = v;
  std::from_chars(buf, written.ptr, out);
  return out;
}

// Decimal candidates for `deg0`, aligned so that entry k means the same for every angle:
// k < 7 rounds to k decimals ("45", "12.25"; near-zero noise becomes 0), then 1 to 17
// significant digits, then the neighbouring doubles.
constexpr int kFixedDecimals = 7;
constexpr std::size_t kDigitCandidates = kFixedDecimals + 17;
std::vector<double> degree_candidates(double deg0) {
  std::vector<double> out;
  for (int decimals = 0; decimals < kFixedDecimals; ++decimals) {
    out.push_back(rounded(deg0, std::chars_format::fixed, decimals));
  }
  for (int digits = 1; digits <= 17; ++digits) {
    out.push_back(rounded(deg0, std::chars_format::general, digits));
  }
  double lo = deg0, hi = deg0;
  for (int i = 0; i < 4; ++i) {
    lo = std::nextafter(lo, -std::numeric_limits<double>::infinity());
    hi = std::nextafter(hi, std::numeric_limits<double>::infinity());
    for (double d : {lo, hi}) {
      if (std::find(out.begin(), out.end(), d) == out.end()) out.push_back(d);
    }
  }
  return out;
}

}  // namespace

// Degrees that load back to exactly `rad` (the loader's rad_of_deg), as short as possible.
double degrees_of(double rad) {
  const double deg0 = rad / kRadPerDeg;
  for (double d : degree_candidates(deg0)) {
    if (rad_of_deg(d) == rad) return d;
  }
  return deg0;  // no double maps back exactly (a value the loader never produces)
}

// The shortest decimal that reads back as exactly `v`.
std::string num(double v) {
  if (v == 0.0) return "0";  // not "-0"
  char buf[40];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

// URDF roll-pitch-yaw of R (R = Rz(yaw) Ry(pitch) Rx(roll)), in radians, pitch in
// [-90, 90] degrees. Yaw is solved from R Rx(roll)^T, so it stays right at gimbal lock
// (where roll is taken as 0).
Eigen::Vector3d rpy_of(const Eigen::Matrix3d& R) {
  const double roll = std::hypot(R(2, 1), R(2, 2)) < 1e-12 ? 0.0 : std::atan2(R(2, 1), R(2, 2));
  const double sr = std::sin(roll), cr = std::cos(roll);
  const double pitch = std::atan2(-R(2, 0), R(2, 1) * sr + R(2, 2) * cr);
  const double yaw = std::atan2(R(0, 2) * sr - R(0, 1) * cr, R(1, 1) * cr - R(1, 2) * sr);
  return {roll, pitch, yaw};
}

// rpy_deg that load back to exactly R where such short decimals exist; else the nearest.
Eigen::Vector3d rpy_degrees_of(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d deg0 = rpy_of(R) / kRadPerDeg;
  // The same number of digits in all three angles: [0, 0, 90], [12.5, -3, 180].
  const auto same_digits = [&](const Eigen::Vector3d& base) -> std::optional<Eigen::Vector3d> {
    std::vector<double> c[3];
    for (int i = 0; i < 3; ++i) c[i] = degree_candidates(base[i]);
    for (std::size_t k = 0; k < kDigitCandidates; ++k) {
      const Eigen::Vector3d d(c[0][k], c[1][k], c[2][k]);
      if (rotation_of_rpy_deg(d) == R) return d;
    }
    return std::nullopt;
  };
  // The principal angles first, then those a file may have given for the same rotation:
  // any angle +-360, and (roll + 180, 180 - pitch, yaw + 180).
  for (int flip = 0; flip < 2; ++flip) {
    const Eigen::Vector3d base =
        flip ? Eigen::Vector3d(deg0.x() + 180.0, 180.0 - deg0.y(), deg0.z() + 180.0) : deg0;
    for (int a : {0, 1, -1}) {
      for (int b : {0, 1, -1}) {
        for (int c : {0, 1, -1}) {
          if (auto d = same_digits(base + 360.0 * Eigen::Vector3d(a, b, c))) return *d;
        }
      }
    }
  }
  // Gimbal lock (pitch +-90): R fixes only yaw - roll (or yaw + roll), and rpy_of() took
  // roll = 0. Whole-degree rolls with the yaw that goes with them.
  if (std::hypot(R(2, 1), R(2, 2)) < 1e-12) {
    const double sign = deg0.y() > 0.0 ? 1.0 : -1.0;
    for (int roll = -180; roll <= 180; ++roll) {
      const double yaw = deg0.z() + sign * roll;
      for (double y : {yaw, yaw - 360.0, yaw + 360.0}) {
        if (auto d = same_digits(Eigen::Vector3d(roll, deg0.y(), y))) return *d;
      }
    }
  }
  // Any mix of digits and neighbouring doubles of the principal angles.
  std::vector<double> c[3];
  for (int i = 0; i < 3; ++i) c[i] = degree_candidates(deg0[i]);
  for (double x : c[0]) {
    for (double y : c[1]) {
      for (double z : c[2]) {
        const Eigen::Vector3d d(x, y, z);
        if (rotation_of_rpy_deg(d) == R) return d;
      }
    }
  }
  return deg0;
}

// A unit vector; one that already has unit length (to rounding) keeps its bits, so
// normalising is idempotent and a written template loads back equal.
Eigen::Vector3d unit_or_same(const Eigen::Vector3d& v) {
  const double n2 = v.squaredNorm();
  if (std::abs(n2 - 1.0) <= 1e-14) return v;
  return v / std::sqrt(n2);
}

const char* input_name(int input) {
  static constexpr const char* kNames[] = {"x1", "x2", "x3"};
  return input >= 0 && input < 3 ? kNames[input] : "x?";
}

}  // namespace scs::sct::yaml_detail
