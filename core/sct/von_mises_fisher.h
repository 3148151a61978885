#pragma once
// The von Mises-Fisher distribution on the unit sphere S^2 (p = 3), as the SCIA automaton
// uses it (sct-integrated-autonomy §IV-A.3/4, eq. (5), Algorithm 1 lines 3, 10-12):
//   x ~ vMF(mu, kappa),  f(x) = kappa / (4 pi sinh kappa) * exp(kappa mu^T x).
//
// Sampling (Alg. 1 line 3, footnote 4). Wood (1994)'s construction: draw w = mu^T x from
// its marginal f(w) ∝ exp(kappa w) on [-1, 1], then a uniform direction v in the tangent
// plane of mu, x = w mu + sqrt(1 - w^2) v. Wood draws w by rejection because in general p
// its marginal has no invertible CDF; for p = 3 it has one, so w comes from the exact
// inverse CDF instead (no rejection loop, one uniform per w):
//   w = 1 + log(u + (1 - u) e^{-2 kappa}) / kappa,  u ~ U(0, 1].
// That form loses precision in both limits (kappa -> 0: 0/0; kappa large: 1 - w and
// sqrt(1 - w^2) from w ≈ 1 cancel), so the code uses Jakob (2012)'s rearrangement
// "Numerically stable sampling of the von Mises Fisher distribution on S^2":
//   t = 1 - w = -log1p(s * expm1(-2 kappa)) / kappa,  s = 1 - u ~ U[0, 1),
//   sqrt(1 - w^2) = sqrt(t (2 - t)),
// accurate to rounding for every kappa in (0, inf]; kappa < 1e-8 uses its first-order
// expansion t = 2 s (1 - kappa (1 - s)) (kappa = 0: t = 2 s, uniform on the sphere), whose
// error O(kappa^2) is below double precision. The tangent frame of mu comes from Duff et
// al. (2017)'s branchless orthonormal basis, stable for every mu including mu = -z.
//
// Random numbers: each sample takes exactly two draws of the std::mt19937_64 it is given,
// first for w, then for the azimuth of v. Uniforms are made from the top 53 bits of a draw,
// not by std::uniform_real_distribution, whose mapping differs between standard libraries:
// the engine's sequence is fixed by the standard, so the same seed gives the same samples
// on every platform (seeded RNGs, bit-identical runs: docs/architecture.md). No global state.
//
// Estimation (Alg. 1 lines 10-11, footnote 6; docs/paper-readings.md). kappa from a mean
// resultant length R̄ by Banerjee et al. (2005)'s approximation (the one Dhillon & Sra cite)
//   kappa ≈ R̄ (p - R̄^2) / (1 - R̄^2),  p = 3,
// optionally refined by Newton steps on the exact p = 3 likelihood equation A_3(kappa) = R̄
// (Sra 2012). The default is no Newton step: it is what the paper prescribes as we read it
// (docs/paper-readings.md); for p = 3 it overestimates by at most +5 % (at kappa ≈ 5; < 1 % below
// kappa = 1 and above 100; tests measure it), far below the sampling error of kappa from the 20
// elite samples of a tick, and the automaton's kappa is an exploration width clipped to [0.1, 100].
// For analysis tools, 3 Newton steps give the maximum-likelihood kappa to 1e-10 relative (2 steps:
// 6e-6, 4: rounding).
//
// Clipping kappa (Alg. 1 line 12) is the caller's: the estimators return the unclipped
// value (possibly 0 or +inf); clamp_kappa() is the clip with the paper's bounds.
#include <Eigen/Core>
#include <random>
#include <span>

namespace scs::sct {

// Alg. 1 line 12: "Clip kappa in the range [0.1, 100]".
inline constexpr double kKappaMin = 0.1;
inline constexpr double kKappaMax = 100.0;

// A mean resultant length below this (|sum x_i| / n) has no numerically meaningful
// direction: estimate_mean() returns its fallback then.
inline constexpr double kDegenerateResultantLength = 1e-9;

// One sample of vMF(mu, kappa) (eq. 5). mu need not be normalised (it is, here); kappa in
// [0, +inf] (0 = uniform on the sphere, +inf = mu itself). Throws std::invalid_argument,
// naming the value, if mu is zero or not finite or kappa is negative or NaN.
[[nodiscard]] Eigen::Vector3d sample_vmf(const Eigen::Vector3d& mu, double kappa,
                                         std::mt19937_64& rng);

// Fills `out` with out.size() samples (Alg. 1 line 3: the n candidates of one tick),
// without allocating; identical to as many calls of the one-sample version in a row.
void sample_vmf(const Eigen::Vector3d& mu, double kappa, std::mt19937_64& rng,
                std::span<Eigen::Vector3d> out);

// A_3(kappa) = E[mu^T x] = coth kappa - 1/kappa, the mean resultant length of vMF(mu, kappa)
// on S^2 (a series near 0, where the difference cancels). Odd in kappa; A_3(+inf) = 1.
[[nodiscard]] double mean_resultant_length(double kappa);

// dA_3/dkappa = 1/kappa^2 - 1/sinh^2 kappa = Var[mu^T x] under vMF(mu, kappa) (a series
// near 0). Newton's step uses it; tests use it for standard errors.
[[nodiscard]] double mean_resultant_length_derivative(double kappa);

// kappa with mean resultant length `rbar`: Banerjee's approximation, then `newton_steps`
// Newton steps on A_3(kappa) = rbar. rbar <= 0 gives 0 (with kappa >= 0 the likelihood is
// largest at 0 then), rbar >= 1 gives +inf, NaN gives NaN.
[[nodiscard]] double kappa_from_mean_resultant_length(double rbar, int newton_steps = 0);

// kappa of unit-vector samples about their own mean: rbar = |sum x_i| / n. Slightly
// overestimates for small kappa and few samples (|sum| is biased up: E rbar^2 ≈ A_3^2 +
// (1 - A_3^2) / n). Empty: 0; one sample: +inf.
[[nodiscard]] double estimate_kappa(std::span<const Eigen::Vector3d> samples, int newton_steps = 0);

// Alg. 1 line 10, footnote 6 (docs/paper-readings.md): kappa from the spread of the samples about
// the mean `mu` that generated them, rbar = mean of mu^T x_i (mu is normalised here). Samples that
// cluster away from mu give a small kappa (0 once the mean cosine is <= 0). Empty: 0. Throws
// std::invalid_argument if mu is zero or not finite.
[[nodiscard]] double estimate_kappa_given_mean(std::span<const Eigen::Vector3d> samples,
                                               const Eigen::Vector3d& mu, int newton_steps = 0);

// Alg. 1 line 11: the normalised resultant sum x_i / |sum x_i|. Returns `fallback`
// unchanged when there are no samples or the resultant length is below
// kDegenerateResultantLength (or not finite): the automaton passes its previous mean.
[[nodiscard]] Eigen::Vector3d estimate_mean(std::span<const Eigen::Vector3d> samples,
                                            const Eigen::Vector3d& fallback);

// Alg. 1 line 12 with the paper's bounds by default. NaN gives `lo` (widest exploration),
// so a degenerate estimate never freezes the automaton; +inf gives `hi`.
[[nodiscard]] double clamp_kappa(double kappa, double lo = kKappaMin, double hi = kKappaMax);

}  // namespace scs::sct
