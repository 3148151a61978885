#include "core/sct/von_mises_fisher.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/common/precondition.h"

namespace scs::sct {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
// Below this kappa the sampler uses t = 2 s (1 - kappa (1 - s)): the O(kappa^2) remainder
// is < 1e-16, and the exact form would divide denormal-sized numbers for tiny kappa.
constexpr double kSmallKappaSampling = 1e-8;
// Below this kappa A_3 and its derivative come from their series: coth k - 1/k cancels to
// a relative error ~eps/k^2 (1e-13 here), the truncated series is good to ~1e-15 here.
constexpr double kSmallKappaSeries = 0.05;

std::string num(double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

std::string vec(const Eigen::Vector3d& v) {
  return "(" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + ")";
}

// U[0, 1) on the 2^-53 grid from one engine draw (see the header: portable, unlike
// std::uniform_real_distribution).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

Eigen::Vector3d unit_mean(const Eigen::Vector3d& mu, const char* who) {
  const double n = mu.norm();
  SCS_PRECONDITION(
      n > 0.0 && std::isfinite(n),
      std::string(who) + ": the mean direction must be a finite non-zero vector, got " + vec(mu));
  return mu / n;
}

// Everything a sample needs that depends on (mu, kappa) only, computed once per batch.
struct VmfDraw {
  Eigen::Vector3d mu;
  Eigen::Vector3d b1;  // (b1, b2, mu) is a right-handed orthonormal frame
  Eigen::Vector3d b2;
  double kappa = 0.0;
  double expm1_m2k = 0.0;  // expm1(-2 kappa)

  VmfDraw(const Eigen::Vector3d& mu_in, double kappa_in) : kappa(kappa_in) {
    SCS_PRECONDITION(kappa >= 0.0, "sample_vmf: kappa must be >= 0 (or +inf), got " + num(kappa));
    mu = unit_mean(mu_in, "sample_vmf");
    // Duff et al. (2017), "Building an orthonormal basis, revisited": no division by a
    // small number for any mu (the sign picks the hemisphere), so mu ≈ -z is as exact as +z.
    const double sign = std::copysign(1.0, mu.z());
    const double a = -1.0 / (sign + mu.z());
    const double b = mu.x() * mu.y() * a;
    b1 = Eigen::Vector3d(1.0 + sign * mu.x() * mu.x() * a, sign * b, -sign * mu.x());
    b2 = Eigen::Vector3d(b, sign + mu.y() * mu.y() * a, -mu.y());
    expm1_m2k = std::expm1(-2.0 * kappa);
  }

  Eigen::Vector3d operator()(std::mt19937_64& rng) const {
    // eq. (5), Wood's w by the exact inverse CDF in Jakob's stable form (header):
    // t = 1 - w in [0, 2], the sample's 1 - cos(angle to mu).
    const double s = uniform01(rng);
    double t = kappa < kSmallKappaSampling ? 2.0 * s * (1.0 - kappa * (1.0 - s))
                                           : -std::log1p(s * expm1_m2k) / kappa;
    t = std::clamp(t, 0.0, 2.0);  // rounding only
    const double sin_theta = std::sqrt(t * (2.0 - t));
    const double phi = kTwoPi * uniform01(rng);  // uniform tangent direction
    return (1.0 - t) * mu + sin_theta * (std::cos(phi) * b1 + std::sin(phi) * b2);
  }
};

}  // namespace

Eigen::Vector3d sample_vmf(const Eigen::Vector3d& mu, double kappa, std::mt19937_64& rng) {
  return VmfDraw(mu, kappa)(rng);
}

void sample_vmf(const Eigen::Vector3d& mu, double kappa, std::mt19937_64& rng,
                std::span<Eigen::Vector3d> out) {
  const VmfDraw draw(mu, kappa);
  for (Eigen::Vector3d& x : out) x = draw(rng);
}

double mean_resultant_length(double kappa) {
  if (std::isnan(kappa)) return kappa;
  if (kappa < 0.0) return -mean_resultant_length(-kappa);
  if (kappa < kSmallKappaSeries) {
    // coth k - 1/k = k/3 - k^3/45 + 2k^5/945 - k^7/4725 + O(k^9)
    const double k2 = kappa * kappa;
    return kappa * (1.0 / 3.0 + k2 * (-1.0 / 45.0 + k2 * (2.0 / 945.0 - k2 / 4725.0)));
  }
  return 1.0 / std::tanh(kappa) - 1.0 / kappa;  // tanh(inf) = 1: A_3(inf) = 1
}

double mean_resultant_length_derivative(double kappa) {
  if (std::isnan(kappa)) return kappa;
  kappa = std::abs(kappa);  // even
  if (kappa < kSmallKappaSeries) {
    // d/dk of the series above: 1/3 - k^2/15 + 2k^4/189 - k^6/675 + O(k^8)
    const double k2 = kappa * kappa;
    return 1.0 / 3.0 + k2 * (-1.0 / 15.0 + k2 * (2.0 / 189.0 - k2 / 675.0));
  }
  const double sh = std::sinh(kappa);  // inf for kappa > ~710: the term vanishes
  return 1.0 / (kappa * kappa) - 1.0 / (sh * sh);
}

double kappa_from_mean_resultant_length(double rbar, int newton_steps) {
  if (std::isnan(rbar)) return rbar;
  if (rbar <= 0.0) return 0.0;
  if (rbar >= 1.0) return std::numeric_limits<double>::infinity();
  // Banerjee et al. (2005), p = 3 (footnote 6); 1 - R̄^2 factored against cancellation.
  double kappa = rbar * (3.0 - rbar * rbar) / ((1.0 - rbar) * (1.0 + rbar));
  // Sra (2012): Newton on A_3(kappa) - R̄ = 0. A_3 is increasing and concave on (0, inf),
  // so from Banerjee's start the iterates land at or below the root and then climb to it;
  // the guard keeps kappa positive should a step overshoot past 0.
  for (int i = 0; i < newton_steps; ++i) {
    const double slope = mean_resultant_length_derivative(kappa);
    if (!(slope > 0.0)) break;
    const double next = kappa - (mean_resultant_length(kappa) - rbar) / slope;
    kappa = next > 0.0 ? next : 0.5 * kappa;
  }
  return kappa;
}

double estimate_kappa(std::span<const Eigen::Vector3d> samples, int newton_steps) {
  if (samples.empty()) return 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : samples) sum += x;
  return kappa_from_mean_resultant_length(sum.norm() / static_cast<double>(samples.size()),
                                          newton_steps);
}

double estimate_kappa_given_mean(std::span<const Eigen::Vector3d> samples,
                                 const Eigen::Vector3d& mu, int newton_steps) {
  const Eigen::Vector3d m = unit_mean(mu, "estimate_kappa_given_mean");
  if (samples.empty()) return 0.0;
  // Alg. 1 line 10: the spread about the mean that generated the elite, R̄ = mean mu^T x_i.
  double sum = 0.0;
  for (const Eigen::Vector3d& x : samples) sum += m.dot(x);
  return kappa_from_mean_resultant_length(sum / static_cast<double>(samples.size()), newton_steps);
}

Eigen::Vector3d estimate_mean(std::span<const Eigen::Vector3d> samples,
                              const Eigen::Vector3d& fallback) {
  if (samples.empty()) return fallback;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : samples) sum += x;
  const double length = sum.norm();
  // Alg. 1 line 11; a (near-)zero resultant has no direction: keep the previous mean.
  if (!(length > kDegenerateResultantLength * static_cast<double>(samples.size())) ||
      !std::isfinite(length))
    return fallback;
  return sum / length;
}

double clamp_kappa(double kappa, double lo, double hi) {
  if (std::isnan(kappa)) return lo;
  return std::clamp(kappa, lo, hi);  // Alg. 1 line 12
}

}  // namespace scs::sct
