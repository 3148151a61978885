#pragma once
// Angles and numbers as templates write them: degrees in the file, radians inside. The
// reader and the writer share these so that a saved template loads back equal.
#include <Eigen/Dense>
#include <string>

namespace scs::sct::yaml_detail {

// The one conversion the loader uses. The writer looks for degrees that this maps back to
// the same radians bit for bit, so a saved template loads back equal.
constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerDeg = kPi / 180.0;

double rad_of_deg(double deg);
Eigen::Matrix3d rotation_of_rpy_deg(const Eigen::Vector3d& deg);
// The shortest decimal degrees that rad_of_deg maps back to `rad` exactly.
double degrees_of(double rad);
// The shortest text that reads back as `v`.
std::string num(double v);
Eigen::Vector3d rpy_of(const Eigen::Matrix3d& R);
Eigen::Vector3d rpy_degrees_of(const Eigen::Matrix3d& R);
Eigen::Vector3d unit_or_same(const Eigen::Vector3d& v);
// The input axes' names in files: x1, x2, x3.
const char* input_name(int input);

}  // namespace scs::sct::yaml_detail
