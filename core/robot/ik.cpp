#include "core/robot/ik.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "core/common/precondition.h"

namespace scs {
namespace {

// Chains up to this many joints use stack storage: no allocation inside a solve.
constexpr int kMaxChainDof = 16;
using ChainJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxChainDof>;
using ChainVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxChainDof, 1>;
using ChainMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxChainDof, kMaxChainDof>;

// Error clamp (Buss & Kim): far targets are approached in bounded steps, which keeps
// the linearisation valid and the DLS step well-conditioned.
constexpr double kMaxLinearError_m = 0.2;
constexpr double kMaxAngularError_rad = 0.6;
// Damping: Sugihara's Levenberg-Marquardt rule lambda = E + bias, E = 1/2 |e|^2.
// It is large far from the goal and vanishes at it (quadratic convergence), and the
// bias keeps J^T J + lambda I invertible at singularities.
constexpr double kDampingBias = 1e-4;

}  // namespace

IkSolver::IkSolver(const Kinematics& kinematics, int tip_link, const Eigen::Isometry3d& X_LT)
    : kin_(&kinematics) {
  const RobotModel& model = kinematics.model();
  const std::vector<int> path = model.path_to_link(tip_link);
  X_Wroot_ = kinematics.link_pose(Eigen::VectorXd::Zero(model.dof), 0);
  Eigen::Isometry3d X_acc = Eigen::Isometry3d::Identity();
  for (int ji : path) {
    const Joint& j = model.joints[static_cast<std::size_t>(ji)];
    X_acc = X_acc * j.X_PJ;
    if (j.q_index < 0) continue;
    chain_.push_back({X_acc, j.axis_J, j.type, j.q_index});
    chain_q_.push_back(j.q_index);
    X_acc = Eigen::Isometry3d::Identity();
  }
  X_LT_ = X_acc * X_LT;
  SCS_PRECONDITION(static_cast<int>(chain_.size()) <= kMaxChainDof,
                   "IK chain has more than 16 joints");
  const Eigen::VectorXd lo = model.lower_limits();
  const Eigen::VectorXd hi = model.upper_limits();
  lower_.resize(static_cast<Eigen::Index>(chain_.size()));
  upper_.resize(static_cast<Eigen::Index>(chain_.size()));
  for (std::size_t k = 0; k < chain_.size(); ++k) {
    lower_[static_cast<Eigen::Index>(k)] = lo[chain_[k].q_index];
    upper_[static_cast<Eigen::Index>(k)] = hi[chain_[k].q_index];
  }
}

void IkSolver::chain_fk_jacobian(const Eigen::VectorXd& q, Eigen::Isometry3d* X_WT,
                                 Eigen::Matrix<double, 6, Eigen::Dynamic>* J) const {
  const auto n = static_cast<Eigen::Index>(chain_.size());
  Eigen::Vector3d z_W[kMaxChainDof];
  Eigen::Vector3d p_W[kMaxChainDof];
  Eigen::Isometry3d X = X_Wroot_;
  for (Eigen::Index k = 0; k < n; ++k) {
    const ChainJoint& cj = chain_[static_cast<std::size_t>(k)];
    X = X * cj.X_PJ;
    z_W[k] = X.linear() * cj.axis_J;
    p_W[k] = X.translation();
    const double qk = q[cj.q_index];
    if (cj.type == JointType::kPrismatic) {
      X.translation() += z_W[k] * qk;
    } else {
      X.linear() = X.linear() * Eigen::AngleAxisd(qk, cj.axis_J).toRotationMatrix();
    }
  }
  *X_WT = X * X_LT_;
  if (J == nullptr) return;
  const Eigen::Vector3d p_WT = X_WT->translation();
  for (Eigen::Index k = 0; k < n; ++k) {
    if (chain_[static_cast<std::size_t>(k)].type == JointType::kPrismatic) {
      J->col(k) << z_W[k], Eigen::Vector3d::Zero();
    } else {
      J->col(k) << z_W[k].cross(p_WT - p_W[k]), z_W[k];
    }
  }
}

Eigen::Isometry3d IkSolver::tip_pose(const Eigen::VectorXd& q) const {
  Eigen::Isometry3d X_WT;
  chain_fk_jacobian(q, &X_WT, nullptr);
  return X_WT;
}

void IkSolver::jacobian(const Eigen::VectorXd& q, Eigen::Matrix<double, 6, Eigen::Dynamic>* J,
                        Eigen::Isometry3d* X_WT) const {
  SCS_PRECONDITION(J->cols() == static_cast<Eigen::Index>(chain_.size()),
                   "IkSolver::jacobian: J must have one column per chain joint");
  Eigen::Isometry3d X;
  chain_fk_jacobian(q, &X, J);
  if (X_WT != nullptr) *X_WT = X;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> IkSolver::jacobian(const Eigen::VectorXd& q) const {
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, static_cast<Eigen::Index>(chain_.size()));
  jacobian(q, &J);
  return J;
}

Eigen::VectorXd IkSolver::step(const Eigen::Isometry3d& X_WT_goal, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& q_posture, const IkOptions& options) const {
  const auto n = static_cast<Eigen::Index>(chain_.size());
  Eigen::Isometry3d X_WT;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  chain_fk_jacobian(q, &X_WT, &J);
  Vector6d e = pose_error(X_WT, X_WT_goal);
  if (const double ep = e.head<3>().norm(); ep > kMaxLinearError_m)
    e.head<3>() *= kMaxLinearError_m / ep;
  if (const double er = e.tail<3>().norm(); er > kMaxAngularError_rad)
    e.tail<3>() *= kMaxAngularError_rad / er;

  const double lambda = 0.5 * e.squaredNorm() + kDampingBias;
  ChainMatrix H = J.transpose() * J;
  H.diagonal().array() += lambda;
  const Eigen::LDLT<ChainMatrix> ldlt(H);
  ChainVector dq = ldlt.solve(J.transpose() * e);

  // Null-space posture term: (I - J^# J) k (q_posture - q), with the damped inverse
  // J^# = H^-1 J^T, so it cannot fight the task where the task needs all joints.
  if (options.posture_gain > 0.0) {
    ChainVector dpost(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const int qi = chain_[static_cast<std::size_t>(k)].q_index;
      dpost[k] = std::clamp(options.posture_gain * (q_posture[qi] - q[qi]),
                            -options.max_posture_step_rad, options.max_posture_step_rad);
    }
    dq += dpost - ldlt.solve(J.transpose() * (J * dpost));
  }
  // Bounded step: scale the whole step (keeps its direction) if a joint moves too far.
  if (const double m = dq.cwiseAbs().maxCoeff(); m > options.max_step_rad)
    dq *= options.max_step_rad / m;

  Eigen::VectorXd out = Eigen::VectorXd::Zero(q.size());
  for (Eigen::Index k = 0; k < n; ++k) {
    const int qi = chain_[static_cast<std::size_t>(k)].q_index;
    const double next = std::clamp(q[qi] + dq[k], lower_[k], upper_[k]);
    out[qi] = next - q[qi];
  }
  return out;
}

IkResult IkSolver::solve(const Eigen::Isometry3d& X_WT_goal, const Eigen::VectorXd& q_seed,
                         const Eigen::VectorXd& q_posture, const IkOptions& options) const {
  const auto n = static_cast<Eigen::Index>(chain_.size());
  IkResult best;
  best.q = q_seed;
  double best_cost = std::numeric_limits<double>::infinity();
  std::mt19937_64 rng(options.seed);
  Eigen::VectorXd q = q_seed;
  std::vector<bool> held(static_cast<std::size_t>(n), false);
  for (Eigen::Index k = 0; k < n; ++k) {
    const int qi = chain_[static_cast<std::size_t>(k)].q_index;
    held[static_cast<std::size_t>(k)] =
        std::find(options.held_q.begin(), options.held_q.end(), qi) != options.held_q.end();
    if (!held[static_cast<std::size_t>(k)]) q[qi] = std::clamp(q[qi], lower_[k], upper_[k]);
  }
  // A held joint's column is zero: the damped step leaves it where the seed put it.
  const auto fk_jacobian = [&](const Eigen::VectorXd& qq, Eigen::Isometry3d* X,
                               Eigen::Matrix<double, 6, Eigen::Dynamic>* JJ) {
    chain_fk_jacobian(qq, X, JJ);
    for (Eigen::Index k = 0; k < n; ++k) {
      if (held[static_cast<std::size_t>(k)]) JJ->col(k).setZero();
    }
  };
  Eigen::VectorXd q_try = q;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n), J_try(6, n);
  Eigen::Isometry3d X_WT, X_try;
  int iterations = 0;

  auto record = [&](const Vector6d& e, const Eigen::VectorXd& qq) {
    const double cost = e.squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best.q = qq;
      best.position_error_m = e.head<3>().norm();
      best.orientation_error_rad = e.tail<3>().norm();
    }
    return best.position_error_m < options.position_tolerance_m &&
           best.orientation_error_rad < options.orientation_tolerance_rad;
  };

  for (int attempt = 0; attempt <= options.random_restarts; ++attempt) {
    if (attempt == 1) {
      q = q_posture;  // the preferred posture is the first fallback
      for (const int qi : options.held_q) q[qi] = q_seed[qi];
    } else if (attempt > 1) {
      // Restart from a seeded random configuration inside the limits.
      for (Eigen::Index k = 0; k < n; ++k) {
        const double lo = std::isfinite(lower_[k]) ? lower_[k] : -M_PI;
        const double hi = std::isfinite(upper_[k]) ? upper_[k] : M_PI;
        const double draw = std::uniform_real_distribution<double>(lo, hi)(rng);
        if (!held[static_cast<std::size_t>(k)])
          q[chain_[static_cast<std::size_t>(k)].q_index] = draw;
      }
    }
    fk_jacobian(q, &X_WT, &J);
    Vector6d e = pose_error(X_WT, X_WT_goal);
    if (record(e, q)) break;
    // Levenberg-Marquardt with step acceptance: lambda shrinks while steps succeed
    // (Gauss-Newton speed near the goal) and grows when they fail (gradient-like,
    // robust at singularities).
    double lambda = 1e-2;
    int slow = 0;
    for (int it = 0; it < options.max_iterations; ++it) {
      ++iterations;
      Vector6d e_step = e;
      if (const double ep = e_step.head<3>().norm(); ep > kMaxLinearError_m)
        e_step.head<3>() *= kMaxLinearError_m / ep;
      if (const double er = e_step.tail<3>().norm(); er > kMaxAngularError_rad)
        e_step.tail<3>() *= kMaxAngularError_rad / er;
      ChainMatrix H = J.transpose() * J;
      H.diagonal().array() += lambda + kDampingBias;
      ChainVector g = J.transpose() * e_step;
      // Joints resting on a limit and pushed against it are taken out of the
      // problem, so the others do the work instead of the step being clipped away.
      ChainVector dq = H.ldlt().solve(g);
      bool clamped = false;
      for (Eigen::Index k = 0; k < n; ++k) {
        const double qk = q[chain_[static_cast<std::size_t>(k)].q_index];
        if ((qk <= lower_[k] && dq[k] < 0.0) || (qk >= upper_[k] && dq[k] > 0.0)) {
          H.row(k).setZero();
          H.col(k).setZero();
          H(k, k) = 1.0;
          g[k] = 0.0;
          clamped = true;
        }
      }
      if (clamped) dq = H.ldlt().solve(g);
      if (const double m = dq.cwiseAbs().maxCoeff(); m > options.max_step_rad)
        dq *= options.max_step_rad / m;
      q_try = q;
      for (Eigen::Index k = 0; k < n; ++k) {
        const int qi = chain_[static_cast<std::size_t>(k)].q_index;
        if (!held[static_cast<std::size_t>(k)]) {
          q_try[qi] = std::clamp(q[qi] + dq[k], lower_[k], upper_[k]);
        }
      }
      fk_jacobian(q_try, &X_try, &J_try);
      const Vector6d e_try = pose_error(X_try, X_WT_goal);
      if (e_try.squaredNorm() < e.squaredNorm()) {
        slow = e_try.squaredNorm() > 0.98 * e.squaredNorm() ? slow + 1 : 0;
        q.swap(q_try);
        J.swap(J_try);
        e = e_try;
        lambda = std::max(lambda * 0.3, 1e-9);
        if (record(e, q)) break;
      } else {
        lambda *= 8.0;
        ++slow;
      }
      // Stuck in a local minimum or against limits: restart elsewhere.
      if (slow > 25 || lambda > 1e4) break;
    }
    if (best.position_error_m < options.position_tolerance_m &&
        best.orientation_error_rad < options.orientation_tolerance_rad) {
      break;
    }
  }
  best.converged = best.position_error_m < options.position_tolerance_m &&
                   best.orientation_error_rad < options.orientation_tolerance_rad;
  best.iterations = iterations;
  return best;
}

}  // namespace scs
