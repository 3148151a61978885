#include "core/control/whole_body_ik.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace scs {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// As core/robot/ik.cpp: far targets are approached in bounded steps (Buss & Kim) and the
// damping vanishes at the goal (Sugihara).
constexpr double kMaxLinearError_m = 0.2;
constexpr double kMaxAngularError_rad = 0.6;
constexpr double kDampingBias = 1e-4;

Diagnostic error(const std::string& file, const std::string& message) {
  Diagnostic d;
  d.file = file;
  d.message = message;
  return d;
}

int q_index_of(const RobotModel& m, const std::string& joint) {
  const int j = m.joint_index(joint);
  return j < 0 ? -1 : m.joints[static_cast<std::size_t>(j)].q_index;
}

}  // namespace

Expected<WholeBodyIk> WholeBodyIk::create(const IkSolver& ik, const Kinematics& kin,
                                          const RobotSpec& spec) {
  const RobotModel& m = kin.model();
  const std::string& file = spec.urdf_path.empty() ? m.source_file : spec.urdf_path;
  WholeBodyIk w;
  w.ik_ = &ik;
  w.dof_ = m.dof;
  w.chain_q_ = ik.chain_q_indices();
  if (w.chain_q_.size() > static_cast<std::size_t>(kMaxVars)) {
    return error(file, "whole-body IK: the chain has more than 20 joints");
  }
  w.couplings_ = resolve_couplings(spec.couplings, m);
  w.lower_ = m.lower_limits();
  w.upper_ = m.upper_limits();
  w.base_ = spec.mobile_base;
  std::array<int, 3> base_q{-1, -1, -1};
  if (spec.mobile_base) {
    for (int k = 0; k < 3; ++k) {
      base_q[static_cast<std::size_t>(k)] =
          q_index_of(m, spec.mobile_base->joints[static_cast<std::size_t>(k)]);
    }
  }
  w.role_.assign(w.chain_q_.size(), Role::kTorso);
  for (std::size_t c = 0; c < w.chain_q_.size(); ++c) {
    const int qi = w.chain_q_[c];
    Role& r = w.role_[c];
    if (qi == base_q[0]) {
      r = Role::kBaseX;
      w.col_x_ = static_cast<int>(c);
    } else if (qi == base_q[1]) {
      r = Role::kBaseY;
      w.col_y_ = static_cast<int>(c);
    } else if (qi == base_q[2]) {
      r = Role::kBaseYaw;
      w.col_yaw_ = static_cast<int>(c);
    } else if (std::any_of(w.couplings_.begin(), w.couplings_.end(),
                           [&](const ResolvedCoupling& rc) { return rc.q_index == qi; })) {
      r = Role::kCoupled;
    } else if (std::any_of(spec.arm_joints.begin(), spec.arm_joints.end(),
                           [&](const std::string& n) { return q_index_of(m, n) == qi; })) {
      r = Role::kArm;
    }
  }
  if (spec.mobile_base && (w.col_x_ < 0 || w.col_y_ < 0 || w.col_yaw_ < 0)) {
    return error(file, "whole-body IK: the mobile base joints are not on the arm's chain");
  }
  if (spec.mobile_base) {
    // The heading at yaw 0: the base link's x axis (the link the yaw joint moves).
    const int yaw_joint = m.joint_index(spec.mobile_base->joints[2]);
    const int base_link = m.joints[static_cast<std::size_t>(yaw_joint)].child_link;
    Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m.dof);
    w.f0_W_ = kin.link_pose(q0, base_link).linear().col(0);
  }
  // Which chain columns move each link: those above the nearest chain joint above it.
  w.moving_cols_.assign(m.links.size(), 0);
  for (std::size_t l = 0; l < m.links.size(); ++l) {
    for (int j = m.links[l].parent_joint; j >= 0;) {
      const Joint& joint = m.joints[static_cast<std::size_t>(j)];
      const auto it = std::find(w.chain_q_.begin(), w.chain_q_.end(), joint.q_index);
      if (joint.q_index >= 0 && it != w.chain_q_.end()) {
        w.moving_cols_[l] = static_cast<int>(it - w.chain_q_.begin()) + 1;
        break;
      }
      j = m.links[static_cast<std::size_t>(joint.parent_link)].parent_joint;
    }
  }
  w.build_mode(true, spec, &w.whole_);
  w.build_mode(false, spec, &w.arm_only_);
  if (w.arm_only_.vars.empty()) return error(file, "whole-body IK: no arm joint on the chain");
  return w;
}

void WholeBodyIk::build_mode(bool whole_body, const RobotSpec& spec, Mode* mode) const {
  const WholeBodySpec& wb = spec.whole_body;
  std::vector<int> var_of_col(chain_q_.size(), -1);
  const auto add = [&](int col, int qi, double weight, bool joint) {
    Variable v;
    v.chain_col = col;
    v.q_index = qi;
    v.inv_weight = 1.0 / std::max(weight, 1e-9);
    v.joint = joint;
    if (qi >= 0) {
      v.lower = lower_[qi];
      v.upper = upper_[qi];
    }
    if (col >= 0) var_of_col[static_cast<std::size_t>(col)] = static_cast<int>(mode->vars.size());
    mode->vars.push_back(v);
  };
  if (whole_body && base_) {
    mode->base_var = 0;
    if (base_->kind == MobileBaseSpec::Kind::differential) {
      add(-1, -1, wb.base_weight, false);  // s = v dt
      add(col_yaw_, chain_q_[static_cast<std::size_t>(col_yaw_)], wb.base_weight, false);
    } else {
      for (int col : {col_x_, col_y_, col_yaw_}) {
        add(col, chain_q_[static_cast<std::size_t>(col)], wb.base_weight, false);
      }
    }
  }
  for (std::size_t c = 0; c < chain_q_.size(); ++c) {
    const bool arm = role_[c] == Role::kArm;
    if (arm || (whole_body && role_[c] == Role::kTorso)) {
      add(static_cast<int>(c), chain_q_[c], arm ? wb.arm_weight : wb.torso_weight, true);
    }
  }
  // Coupled joints: their columns onto their terms' (a term that does not move, the torso
  // in arm-only mode, leaves the coupled joint still too).
  for (std::size_t c = 0; c < chain_q_.size(); ++c) {
    if (role_[c] != Role::kCoupled) continue;
    for (const ResolvedCoupling& rc : couplings_) {
      if (rc.q_index != chain_q_[c]) continue;
      for (const ResolvedCoupling::Term& t : rc.terms) {
        const auto it = std::find(chain_q_.begin(), chain_q_.end(), t.q_index);
        if (it == chain_q_.end()) continue;
        const int v = var_of_col[static_cast<std::size_t>(it - chain_q_.begin())];
        if (v >= 0) mode->folds.push_back({static_cast<int>(c), v, t.gain});
      }
    }
  }
  for (const ResolvedCoupling& rc : couplings_) {
    CoupledRange r{rc.q_index, lower_[rc.q_index], upper_[rc.q_index], {}};
    for (const Fold& f : mode->folds) {
      if (chain_q_[static_cast<std::size_t>(f.chain_col)] == rc.q_index) r.terms.push_back(f);
    }
    if (!r.terms.empty() && std::isfinite(r.lower) && std::isfinite(r.upper) && r.upper > r.lower)
      mode->ranges.push_back(std::move(r));
  }
}

double WholeBodyIk::coupled_value(const CoupledRange& r, const Eigen::VectorXd& q) const {
  for (const ResolvedCoupling& rc : couplings_) {
    if (rc.q_index != r.q_index) continue;
    double value = rc.offset;
    for (const ResolvedCoupling::Term& t : rc.terms) value += t.gain * q[t.q_index];
    return value;
  }
  return q[r.q_index];
}

std::vector<int> WholeBodyIk::moved_q_indices(bool whole_body) const {
  std::vector<int> out;
  const Mode& mode = whole_body ? whole_ : arm_only_;
  for (const Variable& v : mode.vars) {
    if (v.q_index >= 0) out.push_back(v.q_index);
  }
  if (whole_body && base_ && base_->kind == MobileBaseSpec::Kind::differential) {
    out.push_back(chain_q_[static_cast<std::size_t>(col_x_)]);
    out.push_back(chain_q_[static_cast<std::size_t>(col_y_)]);
  }
  for (const Fold& f : mode.folds) out.push_back(chain_q_[static_cast<std::size_t>(f.chain_col)]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void WholeBodyIk::keep_coupled_ranges(const Mode& mode, const Eigen::VectorXd& q,
                                      Eigen::VectorXd& dq) const {
  for (const CoupledRange& r : mode.ranges) {
    const double c0 = coupled_value(r, q);
    double dc = 0.0;
    for (const Fold& t : r.terms)
      dc += t.gain * dq[mode.vars[static_cast<std::size_t>(t.variable)].q_index];
    double s = 1.0;  // a step that leads out of the range ends at its bound (or stays put)
    if (dc > 0.0 && c0 + dc > r.upper) s = std::max(0.0, (r.upper - c0) / dc);
    if (dc < 0.0 && c0 + dc < r.lower) s = std::max(0.0, (r.lower - c0) / dc);
    if (s >= 1.0) continue;
    for (const Fold& t : r.terms) dq[mode.vars[static_cast<std::size_t>(t.variable)].q_index] *= s;
  }
}

void WholeBodyIk::variable_jacobian(const Mode& mode, const Matrix6Xd& J_chain,
                                    const Eigen::Vector3d& f_W, VarJacobian* J) const {
  for (std::size_t v = 0; v < mode.vars.size(); ++v) {
    const Variable& var = mode.vars[v];
    const auto col = static_cast<Eigen::Index>(v);
    if (var.chain_col >= 0) {
      J->col(col) = J_chain.col(var.chain_col);
    } else {  // the differential base's s: the prismatic axes combined along the heading
      J->col(col) = J_chain.col(col_x_).head<3>().dot(f_W) * J_chain.col(col_x_) +
                    J_chain.col(col_y_).head<3>().dot(f_W) * J_chain.col(col_y_);
    }
  }
  for (const Fold& f : mode.folds) J->col(f.variable) += f.gain * J_chain.col(f.chain_col);
}

void WholeBodyIk::avoid_scene(const Mode& mode, const Eigen::Vector3d& f_W,
                              const Eigen::Vector3d& p_WT, const VarVector& winv,
                              std::span<const BodyNear> near, const WholeBodyIkOptions& options,
                              VarVector& dz) const {
  const double d_i = options.avoid_influence_m;
  if (d_i <= 0.0 || near.empty()) return;
  const double d_s = std::min(options.avoid_safety_m, 0.9 * d_i);
  const Eigen::Index m = dz.size();
  const auto n = static_cast<Eigen::Index>(chain_q_.size());
  std::array<VarVector, kMaxAvoid> a;
  std::array<double, kMaxAvoid> b{}, aWa{};
  int rows = 0;
  VarJacobian J(6, m);
  for (const BodyNear& p : near) {
    if (!(p.distance_m < d_i) || rows == kMaxAvoid || p.link < 0 ||
        p.link >= static_cast<int>(moving_cols_.size())) {
      continue;
    }
    const int k = moving_cols_[static_cast<std::size_t>(p.link)];
    if (k == 0) continue;
    J_point_.setZero(6, n);
    const Eigen::Vector3d r_TQ = p.p_W - p_WT;
    for (Eigen::Index c = 0; c < k; ++c) {
      J_point_.col(c).head<3>() = J_chain_.col(c).head<3>() + J_chain_.col(c).tail<3>().cross(r_TQ);
      J_point_.col(c).tail<3>() = J_chain_.col(c).tail<3>();
    }
    variable_jacobian(mode, J_point_, f_W, &J);
    VarVector& ar = a[static_cast<std::size_t>(rows)];
    ar = J.topRows<3>().transpose() * p.n_W;
    const double w = ar.cwiseProduct(winv).dot(ar);
    if (w < 1e-12) continue;  // nothing this mode moves brings Q nearer or farther
    b[static_cast<std::size_t>(rows)] =
        -options.avoid_speed_m_s * options.dt_s * (p.distance_m - d_s) / (d_i - d_s);
    aWa[static_cast<std::size_t>(rows)] = w;
    ++rows;
  }
  for (int sweep = 0; sweep < 8; ++sweep) {
    bool moved = false;
    for (std::size_t r = 0; r < static_cast<std::size_t>(rows); ++r) {
      const double ad = a[r].dot(dz);
      if (ad >= b[r]) continue;
      dz += ((b[r] - ad) / aWa[r]) * winv.cwiseProduct(a[r]);
      moved = true;
    }
    if (!moved) break;
  }
}

void WholeBodyIk::step(const Eigen::Isometry3d& X_WT_goal, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& q_posture, const WholeBodyIkOptions& options,
                       WholeBodyStep* out, std::span<const BodyNear> near) const {
  const Mode& mode = options.whole_body ? whole_ : arm_only_;
  const auto n = static_cast<Eigen::Index>(chain_q_.size());
  const auto m = static_cast<Eigen::Index>(mode.vars.size());
  Matrix6Xd& J_chain = J_chain_;
  J_chain.resize(6, n);
  Eigen::Isometry3d X_WT;
  ik_->jacobian(q, &J_chain, &X_WT);
  Vector6d e = pose_error(X_WT, X_WT_goal);
  if (const double ep = e.head<3>().norm(); ep > kMaxLinearError_m)
    e.head<3>() *= kMaxLinearError_m / ep;
  if (const double er = e.tail<3>().norm(); er > kMaxAngularError_rad)
    e.tail<3>() *= kMaxAngularError_rad / er;

  // The base's heading now, and its forward motion's column [f; 0] (J_b G: the x and y
  // columns are the prismatic axes, so v moves the TCP along the heading f).
  Eigen::Vector3d f_W = f0_W_;
  if (base_) {
    const Eigen::Vector3d z_W = J_chain.col(col_yaw_).tail<3>();
    f_W = Eigen::AngleAxisd(q[chain_q_[static_cast<std::size_t>(col_yaw_)]], z_W) * f0_W_;
  }
  const Eigen::Vector3d a_x =
      base_ ? Eigen::Vector3d(J_chain.col(col_x_).head<3>()) : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d a_y =
      base_ ? Eigen::Vector3d(J_chain.col(col_y_).head<3>()) : Eigen::Vector3d::UnitY();
  VarJacobian J(6, m);
  variable_jacobian(mode, J_chain, f_W, &J);
  VarVector winv(m);
  for (Eigen::Index v = 0; v < m; ++v) winv[v] = mode.vars[static_cast<std::size_t>(v)].inv_weight;

  // Weighted damped pseudo-inverse over the 6 x 6 task-space matrix.
  const double lambda = 0.5 * e.squaredNorm() + kDampingBias;
  const VarJacobian JW = J * winv.asDiagonal();  // J W^-1
  Matrix6d A = JW * J.transpose();
  A.diagonal().array() += lambda;
  const Eigen::LDLT<Matrix6d> ldlt(A);
  VarVector dz = JW.transpose() * ldlt.solve(e);

  // Null-space tasks z0: posture and joint-limit avoidance for torso and arm joints.
  VarVector z0 = VarVector::Zero(m);
  for (Eigen::Index v = 0; v < m; ++v) {
    const Variable& var = mode.vars[static_cast<std::size_t>(v)];
    if (!var.joint) continue;
    const double qv = q[var.q_index];
    z0[v] = std::clamp(options.posture_gain * (q_posture[var.q_index] - qv),
                       -options.max_posture_step_rad, options.max_posture_step_rad);
    const double lo = var.lower, hi = var.upper;
    if (options.limit_gain_rad > 0.0 && std::isfinite(lo) && std::isfinite(hi) && hi > lo) {
      const double band = options.limit_band * (hi - lo);
      if (const double d = qv - lo; d < band) z0[v] += options.limit_gain_rad * (band - d) / band;
      if (const double d = hi - qv; d < band) z0[v] -= options.limit_gain_rad * (band - d) / band;
    }
  }
  // The same push for a coupled joint's range, shared among its terms along the gradient
  // of the coupled value (d q_c / d z_term = gain).
  if (options.limit_gain_rad > 0.0) {
    for (const CoupledRange& r : mode.ranges) {
      const double qc = coupled_value(r, q);
      const double band = options.limit_band * (r.upper - r.lower);
      double push = 0.0;
      if (const double d = qc - r.lower; d < band)
        push += options.limit_gain_rad * (band - d) / band;
      if (const double d = r.upper - qc; d < band)
        push -= options.limit_gain_rad * (band - d) / band;
      double g2 = 0.0;
      for (const Fold& t : r.terms) g2 += t.gain * t.gain;
      for (const Fold& t : r.terms) z0[t.variable] += t.gain * push / g2;
    }
  }
  if (!z0.isZero(0.0)) dz += z0 - JW.transpose() * ldlt.solve(J * z0);

  // Bounded step (direction kept): joints, and the base within its speed limits.
  double scale = 1.0;
  for (Eigen::Index v = 0; v < m; ++v) {
    const Variable& var = mode.vars[static_cast<std::size_t>(v)];
    if (var.joint) scale = std::max(scale, std::abs(dz[v]) / options.max_step_rad);
  }
  if (mode.base_var >= 0) {
    const Eigen::Index b = mode.base_var;
    const double lin = base_->kind == MobileBaseSpec::Kind::differential
                           ? std::abs(dz[b])
                           : std::hypot(dz[b], dz[b + 1]);
    const double ang =
        std::abs(dz[base_->kind == MobileBaseSpec::Kind::differential ? b + 1 : b + 2]);
    scale = std::max(scale, lin / (base_->max_linear_speed_mps * options.dt_s));
    scale = std::max(scale, ang / (base_->max_angular_speed_radps * options.dt_s));
  }
  if (scale > 1.0) dz /= scale;
  avoid_scene(mode, f_W, X_WT.translation(), winv, near, options, dz);

  // Back to q: joints inside their limits, coupled joints after their terms, the base's
  // motion (x, y along the heading for the differential drive) and its velocity command.
  out->dq.setZero(dof_);
  out->u_B = {};
  for (Eigen::Index v = 0; v < m; ++v) {
    const Variable& var = mode.vars[static_cast<std::size_t>(v)];
    if (var.joint) {
      out->dq[var.q_index] =
          std::clamp(q[var.q_index] + dz[v], var.lower, var.upper) - q[var.q_index];
    } else if (var.q_index >= 0) {
      out->dq[var.q_index] = dz[v];
    }
  }
  keep_coupled_ranges(mode, q, out->dq);
  if (mode.base_var >= 0) {
    const Eigen::Index b = mode.base_var;
    const int qx = chain_q_[static_cast<std::size_t>(col_x_)];
    const int qy = chain_q_[static_cast<std::size_t>(col_y_)];
    const Eigen::Vector3d z_W = J_chain.col(col_yaw_).tail<3>();
    const Eigen::Vector3d left_W = z_W.cross(f_W);
    if (base_->kind == MobileBaseSpec::Kind::differential) {
      out->dq[qx] = dz[b] * a_x.dot(f_W);
      out->dq[qy] = dz[b] * a_y.dot(f_W);
      out->u_B = {dz[b] / options.dt_s, 0.0, dz[b + 1] / options.dt_s};
    } else {
      const Eigen::Vector3d d_W = dz[b] * a_x + dz[b + 1] * a_y;
      out->u_B = {d_W.dot(f_W) / options.dt_s, d_W.dot(left_W) / options.dt_s,
                  dz[b + 2] / options.dt_s};
    }
  }
  for (const ResolvedCoupling& rc : couplings_) {
    double next = rc.offset;
    for (const ResolvedCoupling::Term& t : rc.terms)
      next += t.gain * (q[t.q_index] + out->dq[t.q_index]);
    out->dq[rc.q_index] = next - q[rc.q_index];
  }
}

}  // namespace scs
