// The vMF statistics of the SCIA automaton (sct-integrated-autonomy eq. 5, Alg. 1 lines 3,
// 10-12): the sampler draws the right distribution, the estimators recover mu and kappa.
//
// Statistical tests use fixed seeds, so each is deterministic; the tolerances still come
// from the sampling distribution (k standard errors, k stated beside each), so the tests
// would also pass for almost every other seed and say something about the method rather
// than about one lucky stream.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/sct/von_mises_fisher.h"

namespace scs::sct {
namespace {

constexpr int kN = 10000;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<Eigen::Vector3d> draw(const Eigen::Vector3d& mu, double kappa, std::uint64_t seed,
                                  int n = kN) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector3d> xs(static_cast<std::size_t>(n));
  sample_vmf(mu, kappa, rng, xs);
  return xs;
}

double mean_cosine(const std::vector<Eigen::Vector3d>& xs, const Eigen::Vector3d& mu) {
  double sum = 0.0;
  for (const auto& x : xs) sum += mu.dot(x);
  return sum / static_cast<double>(xs.size());
}

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

std::string what_of(auto&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

const Eigen::Vector3d kArbitrary = Eigen::Vector3d(0.3, -0.5, 0.81).normalized();

// --- A_3 -------------------------------------------------------------------------------------

TEST(VonMisesFisher, MeanResultantLengthIsCothMinusInverse) {
  EXPECT_EQ(mean_resultant_length(0.0), 0.0);
  EXPECT_NEAR(mean_resultant_length(1.0), 0.31303528549933130, 1e-15);  // coth 1 - 1
  EXPECT_NEAR(mean_resultant_length(3.0), 1.0 / std::tanh(3.0) - 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(mean_resultant_length(100.0), 0.99, 1e-15);
  EXPECT_EQ(mean_resultant_length(kInf), 1.0);
  EXPECT_EQ(mean_resultant_length(-3.0), -mean_resultant_length(3.0));
  EXPECT_TRUE(std::isnan(mean_resultant_length(std::nan(""))));
  // Near 0 the series takes over: A_3 ~ k/3 to full relative precision (the closed form
  // would have lost every digit at 1e-9), and it joins the closed form at its threshold.
  EXPECT_NEAR(mean_resultant_length(1e-9) / (1e-9 / 3.0), 1.0, 1e-15);
  const double below = mean_resultant_length(std::nextafter(0.05, 0.0));
  const double above = 1.0 / std::tanh(0.05) - 1.0 / 0.05;
  EXPECT_NEAR(below / above, 1.0, 1e-12);
}

TEST(VonMisesFisher, DerivativeOfMeanResultantLengthMatchesFiniteDifference) {
  for (const double k : {0.01, 0.049, 0.05, 0.1, 1.0, 3.0, 10.0, 100.0}) {
    const double h = 1e-6 * std::max(k, 1.0);
    const double fd = (mean_resultant_length(k + h) - mean_resultant_length(k - h)) / (2 * h);
    EXPECT_NEAR(mean_resultant_length_derivative(k) / fd, 1.0, 1e-6) << "kappa " << k;
  }
  EXPECT_NEAR(mean_resultant_length_derivative(0.0), 1.0 / 3.0, 1e-16);
  EXPECT_EQ(mean_resultant_length_derivative(1000.0), 1e-6);  // sinh overflows: 1/k^2 only
}

// --- sampling ----------------------------------------------------------------------------------

TEST(VonMisesFisher, SamplesAreUnitVectors) {
  const Eigen::Vector3d mus[] = {Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(),
                                 Eigen::Vector3d(1e-12, -1e-12, -1.0), Eigen::Vector3d::UnitX(),
                                 Eigen::Vector3d(2.0, -3.0, 0.5) /* not normalised */};
  for (const auto& mu : mus) {
    for (const double k : {0.0, 1e-12, 1e-8, 0.1, 3.0, 100.0, 1e6, 1e12, kInf}) {
      for (const auto& x : draw(mu, k, 7, 500)) {
        ASSERT_NEAR(x.norm(), 1.0, 1e-14) << "kappa " << k << " mu " << mu.transpose();
        ASSERT_TRUE(x.allFinite());
      }
    }
  }
  // kappa = +inf is the point mass at mu; a huge finite kappa still spreads, by ~1/sqrt(k).
  for (const auto& x : draw(kArbitrary, kInf, 1, 10)) EXPECT_LT((x - kArbitrary).norm(), 1e-15);
  for (const auto& x : draw(kArbitrary, 1e12, 1, 100)) EXPECT_LT(angle(x, kArbitrary), 1e-5);
}

// Below kappa = 1e-8 the sampler switches to the first-order expansion of t = 1 - w; on the
// same stream the two forms must agree across the switch (they differ by O(kappa^2)) and
// tend to the uniform sampler (kappa = 0). Statistics cannot see a slip of O(1e-8).
TEST(VonMisesFisher, SmallKappaExpansionJoinsTheExactForm) {
  const auto below = draw(kArbitrary, 0.999e-8, 9, 1000);
  const auto above = draw(kArbitrary, 1.001e-8, 9, 1000);
  const auto uniform = draw(kArbitrary, 0.0, 9, 1000);
  const auto tiny = draw(kArbitrary, 1e-13, 9, 1000);
  for (std::size_t i = 0; i < below.size(); ++i) {
    EXPECT_LT((below[i] - above[i]).norm(), 1e-10) << i;
    EXPECT_LT((tiny[i] - uniform[i]).norm(), 1e-12) << i;
    EXPECT_GT((below[i] - uniform[i]).norm(), 0.0) << i;  // kappa is not ignored
  }
}

// The acceptance criterion: mean resultant length of 10 000 samples vs A_3(kappa).
// mean(mu^T x) is unbiased with standard error se = sqrt(Var[mu^T x] / n) = sqrt(A_3'(k) / n);
// the resultant |mean x| is biased up by ≈ (1 - A^2) / (2 n A) (its tangent part is noise),
// which matters only at kappa = 0.1 (0.0015 = 0.26 se). Tolerance: 4 se (+ that bias).
TEST(VonMisesFisher, SampleMeanResultantLengthMatchesA3) {
  std::uint64_t seed = 100;
  for (const double k : {0.1, 1.0, 3.0, 10.0, 100.0}) {
    const auto xs = draw(kArbitrary, k, seed++);
    const double a = mean_resultant_length(k);
    const double se = std::sqrt(mean_resultant_length_derivative(k) / kN);
    const double bias = (1.0 - a * a) / (2.0 * kN * a);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& x : xs) sum += x;
    EXPECT_NEAR(mean_cosine(xs, kArbitrary), a, 4.0 * se) << "kappa " << k;
    EXPECT_NEAR(sum.norm() / kN, a, 4.0 * se + bias) << "kappa " << k;
  }
}

// The whole marginal of w = mu^T x against its CDF F(w) = (e^{k(w-1)} - e^{-2k}) /
// (1 - e^{-2k}), written here in the naive form (fine for these kappas), independent of the
// sampler's rearranged one. Kolmogorov-Smirnov at alpha = 0.001: D_n < 1.95 / sqrt(n).
TEST(VonMisesFisher, CosineToMeanFollowsItsExactDistribution) {
  std::uint64_t seed = 200;
  for (const double k : {0.0, 0.1, 1.0, 3.0, 10.0, 100.0}) {
    const auto xs = draw(-Eigen::Vector3d::UnitZ(), k, seed++);
    std::vector<double> w;
    for (const auto& x : xs) w.push_back(-x.z());
    std::sort(w.begin(), w.end());
    auto cdf = [k](double v) {
      if (k == 0.0) return (v + 1.0) / 2.0;
      return (std::exp(k * (v - 1.0)) - std::exp(-2.0 * k)) / (1.0 - std::exp(-2.0 * k));
    };
    double d = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      const double f = cdf(w[i]);
      d = std::max({d, f - static_cast<double>(i) / kN, static_cast<double>(i + 1) / kN - f});
    }
    EXPECT_LT(d, 1.95 / std::sqrt(double{kN})) << "kappa " << k;
  }
}

// The tangent part is isotropic about mu: along two orthonormal tangent axes chosen here
// (not the sampler's basis) the projections have mean 0, equal variance (1 - E[w^2]) / 2
// and no correlation. Tolerance: 5 standard errors, from the sample moments.
TEST(VonMisesFisher, TangentDirectionIsUniformAboutMu) {
  for (const auto& mu : {kArbitrary, Eigen::Vector3d(-Eigen::Vector3d::UnitZ())}) {
    const Eigen::Vector3d e1 = (Eigen::Vector3d::UnitX() - mu.x() * mu).normalized();
    const Eigen::Vector3d e2 = mu.cross(e1);
    const double k = 3.0;
    const auto xs = draw(mu, k, 300);
    const double a = mean_resultant_length(k);
    const double tangent_var = (1.0 - (mean_resultant_length_derivative(k) + a * a)) / 2.0;
    double m1 = 0, m2 = 0, s11 = 0, s22 = 0, s12 = 0, q11 = 0, q22 = 0, q12 = 0;
    for (const auto& x : xs) {
      const double p1 = e1.dot(x), p2 = e2.dot(x);
      m1 += p1, m2 += p2;
      s11 += p1 * p1, s22 += p2 * p2, s12 += p1 * p2;
      q11 += p1 * p1 * p1 * p1, q22 += p2 * p2 * p2 * p2, q12 += p1 * p1 * p2 * p2;
    }
    const double n = kN;
    const double se_m = std::sqrt(tangent_var / n);
    EXPECT_NEAR(m1 / n, 0.0, 5 * se_m);
    EXPECT_NEAR(m2 / n, 0.0, 5 * se_m);
    EXPECT_NEAR(s11 / n, tangent_var, 5 * std::sqrt((q11 / n - tangent_var * tangent_var) / n));
    EXPECT_NEAR(s22 / n, tangent_var, 5 * std::sqrt((q22 / n - tangent_var * tangent_var) / n));
    EXPECT_NEAR(s12 / n, 0.0, 5 * std::sqrt(q12 / n / n));
  }
}

// The sample mean direction is mu, for mu at the poles (-z is where a naive rotation from +z
// divides by zero), just off -z, on the equator and arbitrary. The angle between the mean
// of n samples and mu is ≈ Rayleigh with sigma = sqrt((1 - E[w^2]) / (2 n)) / A_3; its
// 1e-5 quantile is 4.8 sigma. Tolerance: 5 sigma.
TEST(VonMisesFisher, SampleMeanDirectionIsMu) {
  const Eigen::Vector3d mus[] = {Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(),
                                 Eigen::Vector3d(1e-9, 2e-9, -1.0).normalized(),
                                 Eigen::Vector3d::UnitX(), kArbitrary};
  std::uint64_t seed = 400;
  for (const auto& mu : mus) {
    for (const double k : {3.0, 100.0}) {
      const auto xs = draw(mu, k, seed++);
      const double a = mean_resultant_length(k);
      const double ew2 = mean_resultant_length_derivative(k) + a * a;
      const double sigma = std::sqrt((1.0 - ew2) / (2.0 * kN)) / a;
      const Eigen::Vector3d m = estimate_mean(xs, Eigen::Vector3d::UnitX());
      EXPECT_LT(angle(m, mu), 5 * sigma) << "kappa " << k << " mu " << mu.transpose();
    }
  }
}

// --- determinism -------------------------------------------------------------------------------

TEST(VonMisesFisher, SameSeedSameSamplesDifferentSeedDifferent) {
  const auto a = draw(kArbitrary, 3.0, 42, 100);
  const auto b = draw(kArbitrary, 3.0, 42, 100);
  const auto c = draw(kArbitrary, 3.0, 43, 100);
  ASSERT_EQ(a.size(), b.size());
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]) << i;  // bit for bit
    differ += a[i] != c[i];
  }
  EXPECT_EQ(differ, 100);

  // The batch is the one-sample version in a row, two draws per sample, and the stream
  // goes on: a second batch from the same engine differs from the first.
  std::mt19937_64 rng(42);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(sample_vmf(kArbitrary, 3.0, rng), a[i]);
  std::mt19937_64 counted(42);
  counted.discard(2 * 100);
  EXPECT_EQ(rng(), counted());
  std::vector<Eigen::Vector3d> next(100);
  sample_vmf(kArbitrary, 3.0, rng, next);
  EXPECT_NE(next.front(), a.front());
}

// The stream contract (draw order, 53-bit uniforms, the basis): recorded runs replay only if
// these do not change. Tolerance for libm's last bits (log1p, cos, sin).
TEST(VonMisesFisher, SequenceForSeedOneIsPinned) {
  std::mt19937_64 rng(1);
  const Eigen::Vector3d x0 = sample_vmf(Eigen::Vector3d::UnitZ(), 3.0, rng);
  const Eigen::Vector3d x1 = sample_vmf(-Eigen::Vector3d::UnitZ(), 3.0, rng);
  EXPECT_NEAR(
      (x0 - Eigen::Vector3d(0.19994331494577056, 0.23087406504041733, 0.95221837668688669)).norm(),
      0.0, 1e-12)
      << x0.transpose();
  EXPECT_NEAR(
      (x1 - Eigen::Vector3d(0.59389585885780516, -0.078912670427843654, -0.8006625377008072))
          .norm(),
      0.0, 1e-12)
      << x1.transpose();
}

// --- estimation --------------------------------------------------------------------------------

// The acceptance criterion: kappa within 10 % from 10 000 samples. Banerjee's approximation
// alone (what the automaton uses, bias up to +5 % for p = 3) and with three Newton steps
// (the MLE), from the resultant and from the spread about the generating mean.
TEST(VonMisesFisher, EstimatorRecoversKappaWithinTenPercent) {
  std::uint64_t seed = 500;
  for (const double k : {1.0, 3.0, 10.0, 100.0}) {
    const auto xs = draw(kArbitrary, k, seed++);
    EXPECT_NEAR(estimate_kappa(xs) / k, 1.0, 0.10) << "kappa " << k;
    EXPECT_NEAR(estimate_kappa(xs, 3) / k, 1.0, 0.10) << "kappa " << k;
    EXPECT_NEAR(estimate_kappa_given_mean(xs, kArbitrary) / k, 1.0, 0.10) << "kappa " << k;
    EXPECT_NEAR(estimate_kappa_given_mean(xs, kArbitrary, 3) / k, 1.0, 0.10) << "kappa " << k;
  }
}

// Near uniform, 10 000 samples cannot pin kappa to 10 %: the standard error of kappa-hat is
// se = 1 / sqrt(n A_3'(k)) = 0.0173 at k = 0.1, i.e. 17 %. What holds: each estimate is
// within 4 se, and over 20 seeds the spread of the estimates is that se (so "within 10 %"
// at 0.1 would be luck: it needs n ≈ 120 000 for 2 se). The resultant-based estimator reads
// high here (|mean x| also counts the tangent noise): E ≈ 3 sqrt(A^2 + 1/n) ≈ 0.104.
TEST(VonMisesFisher, NearUniformKappaIsOnlyResolvedToItsStandardError) {
  const double k = 0.1;
  const double se = 1.0 / std::sqrt(kN * mean_resultant_length_derivative(k));
  EXPECT_NEAR(se, 0.0173, 1e-4);
  double sum = 0.0, sum2 = 0.0;
  int within_10_percent = 0;
  constexpr int kSeeds = 20;
  for (int s = 0; s < kSeeds; ++s) {
    const auto xs = draw(kArbitrary, k, 600 + static_cast<std::uint64_t>(s));
    const double given = estimate_kappa_given_mean(xs, kArbitrary);
    EXPECT_NEAR(given, k, 4 * se) << "seed " << s;
    EXPECT_NEAR(estimate_kappa(xs), k, 4 * se + 0.005) << "seed " << s;
    sum += given, sum2 += given * given;
    within_10_percent += std::abs(given - k) < 0.1 * k;
  }
  const double mean = sum / kSeeds;
  const double sd = std::sqrt((sum2 - kSeeds * mean * mean) / (kSeeds - 1));
  EXPECT_NEAR(mean, k, 4 * se / std::sqrt(double{kSeeds}));  // unbiased
  EXPECT_GT(sd, 0.5 * se);  // 20 seeds: the sample sd is within ±50 % of se (99.9 %)
  EXPECT_LT(sd, 1.5 * se);
  EXPECT_LT(within_10_percent, kSeeds);  // not a guarantee (expected ~9 of 20)
}

// With R̄ = A_3(k) exactly, Banerjee's formula is off by its own bias only: for p = 3 it
// never underestimates and overestimates by at most +4.94 % (at k ≈ 4.95, measured on a
// 1 % grid over [1e-3, 2000]). Newton steps on A_3(k) = R̄: two reach the root to 6e-6,
// three to 1e-10, four to rounding.
TEST(VonMisesFisher, BanerjeeBiasAndNewtonRefinement) {
  for (const double k : {1e-3, 0.1, 0.5, 1.0, 3.0, 5.0, 10.0, 30.0, 100.0, 1000.0}) {
    const double r = mean_resultant_length(k);
    const double banerjee = kappa_from_mean_resultant_length(r);
    EXPECT_GE(banerjee / k, 1.0 - 1e-12) << "kappa " << k;
    EXPECT_LE(banerjee / k, 1.05) << "kappa " << k;
    EXPECT_NEAR(kappa_from_mean_resultant_length(r, 2) / k, 1.0, 1e-5) << "kappa " << k;
    EXPECT_NEAR(kappa_from_mean_resultant_length(r, 3) / k, 1.0, 1e-10) << "kappa " << k;
    EXPECT_NEAR(kappa_from_mean_resultant_length(r, 4) / k, 1.0, 1e-12) << "kappa " << k;
  }
  EXPECT_EQ(kappa_from_mean_resultant_length(0.0), 0.0);
  EXPECT_EQ(kappa_from_mean_resultant_length(-0.3, 2), 0.0);
  EXPECT_EQ(kappa_from_mean_resultant_length(1.0), kInf);
  EXPECT_TRUE(std::isnan(kappa_from_mean_resultant_length(std::nan(""))));
}

// Alg. 1 line 10: the elite clustered away from the mean that generated them means that
// mean is poor, and kappa must drop so the automaton explores. Samples with kappa = 50
// about +x, judged about other means: the resultant estimator still sees ~50, the given-mean
// one sees the spread about mu.
TEST(VonMisesFisher, GivenMeanEstimatorSeesSpreadAboutAnotherDirection) {
  const auto xs = draw(Eigen::Vector3d::UnitX(), 50.0, 700);
  EXPECT_NEAR(estimate_kappa(xs) / 50.0, 1.0, 0.10);
  EXPECT_NEAR(estimate_kappa_given_mean(xs, Eigen::Vector3d::UnitX()) / 50.0, 1.0, 0.10);
  // Orthogonal mean: mean cosine = 0 ± se 0.001, so kappa ≈ 3 R̄ < 0.02 (6.7 se), which
  // the automaton clips to 0.1.
  const double orthogonal = estimate_kappa_given_mean(xs, Eigen::Vector3d::UnitZ());
  EXPECT_LT(orthogonal, 0.02);
  EXPECT_EQ(clamp_kappa(orthogonal), kKappaMin);
  // 60 degrees off: R̄ ≈ cos 60° A_3(50) = 0.49, kappa ≈ 1.78, below the initial 3.
  const Eigen::Vector3d off60(0.5, std::sqrt(3.0) / 2.0, 0.0);
  const double k60 = estimate_kappa_given_mean(xs, off60);
  EXPECT_NEAR(k60, kappa_from_mean_resultant_length(0.5 * mean_resultant_length(50.0)), 0.02);
  EXPECT_LT(k60, 2.0);
  // Opposite mean: mean cosine < 0, the constrained (kappa >= 0) MLE is 0.
  EXPECT_EQ(estimate_kappa_given_mean(xs, -Eigen::Vector3d::UnitX()), 0.0);
  // mu need not be normalised.
  EXPECT_EQ(estimate_kappa_given_mean(xs, 2.0 * off60), k60);
}

TEST(VonMisesFisher, DegenerateInputs) {
  const Eigen::Vector3d fallback(0.0, 1.0, 0.0);
  const std::vector<Eigen::Vector3d> none;
  const std::vector<Eigen::Vector3d> one = {kArbitrary};
  const std::vector<Eigen::Vector3d> antipodal = {Eigen::Vector3d::UnitX(),
                                                  -Eigen::Vector3d::UnitX()};
  EXPECT_EQ(estimate_kappa(none), 0.0);
  EXPECT_EQ(estimate_kappa_given_mean(none, kArbitrary), 0.0);
  EXPECT_EQ(estimate_mean(none, fallback), fallback);
  EXPECT_EQ(estimate_kappa(one), kInf);  // one direction: no spread at all
  EXPECT_NEAR((estimate_mean(one, fallback) - kArbitrary).norm(), 0.0, 1e-15);
  EXPECT_EQ(estimate_mean(antipodal, fallback), fallback);  // zero resultant: no direction
  EXPECT_EQ(estimate_kappa(antipodal), 0.0);
  const std::vector<Eigen::Vector3d> nan = {Eigen::Vector3d(std::nan(""), 0, 0)};
  EXPECT_EQ(estimate_mean(nan, fallback), fallback);
  EXPECT_EQ(estimate_mean(std::vector<Eigen::Vector3d>{{3.0, 0.0, 4.0}}, fallback),
            Eigen::Vector3d(0.6, 0.0, 0.8));

  EXPECT_EQ(clamp_kappa(kInf), kKappaMax);
  EXPECT_EQ(clamp_kappa(0.0), kKappaMin);
  EXPECT_EQ(clamp_kappa(3.0), 3.0);
  EXPECT_EQ(clamp_kappa(std::nan("")), kKappaMin);
  EXPECT_EQ(clamp_kappa(7.0, 1.0, 5.0), 5.0);
}

TEST(VonMisesFisher, BadArgumentsAreRefusedNamingTheValue) {
  std::mt19937_64 rng(1);
  EXPECT_EQ(what_of([&] { (void)sample_vmf(Eigen::Vector3d::Zero(), 3.0, rng); }),
            "sample_vmf: the mean direction must be a finite non-zero vector, got (0, 0, 0)");
  EXPECT_EQ(what_of([&] { (void)sample_vmf(Eigen::Vector3d(kInf, 0, 0), 3.0, rng); }),
            "sample_vmf: the mean direction must be a finite non-zero vector, got (inf, 0, 0)");
  EXPECT_EQ(what_of([&] { (void)sample_vmf(Eigen::Vector3d::UnitZ(), -0.5, rng); }),
            "sample_vmf: kappa must be >= 0 (or +inf), got -0.5");
  EXPECT_EQ(what_of([&] { (void)sample_vmf(Eigen::Vector3d::UnitZ(), std::nan(""), rng); }),
            "sample_vmf: kappa must be >= 0 (or +inf), got nan");
  std::vector<Eigen::Vector3d> out(3, Eigen::Vector3d::Zero());
  EXPECT_EQ(what_of([&] { sample_vmf(Eigen::Vector3d::Zero(), 3.0, rng, out); }),
            "sample_vmf: the mean direction must be a finite non-zero vector, got (0, 0, 0)");
  EXPECT_EQ(what_of([&] { (void)estimate_kappa_given_mean(out, Eigen::Vector3d::Zero()); }),
            "estimate_kappa_given_mean: the mean direction must be a finite non-zero vector, "
            "got (0, 0, 0)");
  // A refused call draws nothing from the engine.
  std::mt19937_64 fresh(1);
  EXPECT_EQ(rng(), fresh());
}

}  // namespace
}  // namespace scs::sct
