#include "core/sct/sct_engine.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <utility>

namespace scs::sct {
namespace {

// Roots of the frame tree; scene objects follow.
constexpr int kRootWorld = 0;
constexpr int kRootBase = 1;
constexpr int kRootTcp = 2;
constexpr int kFirstObject = 3;

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // atan2 of |a x b| and a.b: accurate near 0 and pi, unlike acos.
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Eigen::Matrix3d rotation_about(const Eigen::Vector3d& unit_axis, double angle) {
  return Eigen::AngleAxisd(angle, unit_axis).toRotationMatrix();
}

// The nearest rotation: poses from the world (and products of many small rotations) are
// orthonormal only up to rounding, and Isometry's transpose-inverse would amplify that
// tick after tick through the grasp offset.
Eigen::Isometry3d orthonormal(const Eigen::Isometry3d& X) {
  Eigen::Isometry3d out = X;
  out.linear() = Eigen::Quaterniond(X.linear()).normalized().toRotationMatrix();
  return out;
}

// A unit vector perpendicular to `u` (deterministic).
Eigen::Vector3d perpendicular(const Eigen::Vector3d& u) {
  const Eigen::Vector3d e =
      std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return (e - e.dot(u) * u).normalized();
}

// A mistake in the template at `line` of `file` (no column: the compiled template keeps
// only each entry's line).
Diagnostic template_error(const std::string& file, int line, std::string message) {
  return Diagnostic{file, line, 0, std::move(message), ""};
}

}  // namespace

struct CompiledFrame {
  int root = kRootWorld;
  Eigen::Isometry3d X_RF = Eigen::Isometry3d::Identity();
};

struct CompiledAxis {
  int input = 0;
  MotionKind kind = MotionKind::kTranslate;
  Eigen::Vector3d axis_F = Eigen::Vector3d::UnitX();
  int frame = 0;
  int pivot = -1;  // -1: the controlled frame
  double gain = 0.0;
};

struct CompiledOrient {
  int target = 0;
  Eigen::Vector3d axis_C = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();
  // Local basis: q1 = axis_C, q3 = the local roll reference that is turned towards `up`.
  Eigen::Matrix3d Q = Eigen::Matrix3d::Identity();
};

struct CompiledPath {
  int input = 0;
  int frame = 0;
  std::vector<Eigen::Vector3d> points_F;
  double gain = 0.0;
};

struct CompiledConstraint {
  const ActiveConstraint* source = nullptr;
  int frame = 0;  // reference frame where the shape has one
};

struct CompiledState {
  int controlled = 0;
  std::vector<CompiledAxis> axes;
  std::optional<CompiledOrient> orient;
  std::optional<CompiledPath> path;
  std::vector<CompiledConstraint> constraints;
  std::vector<Eigen::Matrix3d> locked_R_FC;        // per constraint (orientation locks only)
  std::vector<std::pair<int, int>> metric_frames;  // per transition: a, b
  std::vector<int> metric_axis_frame;              // per transition
  int auto_target = -1;
};

struct SctEngine::Impl {
  std::vector<std::string> frame_names;  // index -> name (roots and objects first)
  std::vector<CompiledFrame> frames;
  std::vector<CompiledState> states;
  int object_count = 0;

  // The tick's world.
  std::vector<Eigen::Isometry3d> X_W_root;  // per root; the tcp slot is unused
  int grasped_root = -1;
  Eigen::Isometry3d X_TG = Eigen::Isometry3d::Identity();  // grasped object in the TCP
  Vector6 wrench_W = Vector6::Zero();
  std::string grasped_object;

  // Compiling a template (SctEngine::create): the frames, with the robot's override, and
  // each state's mapping, constraints and metric frames. `file` names the template in the
  // diagnostics.
  std::optional<Diagnostic> compile_frames(const Template& t,
                                           const std::vector<std::string>& object_names,
                                           const RobotOverride* over, const std::string& file);
  [[nodiscard]] Expected<CompiledState> compile_state(const Template& t, const State& s,
                                                      double gain_scale,
                                                      const std::string& file) const;
  [[nodiscard]] std::optional<Diagnostic> compile_mapping(const State& s, double gain_scale,
                                                          const std::string& file,
                                                          CompiledState& cs) const;

  [[nodiscard]] int find(const std::string& name) const {
    const auto it = std::find(frame_names.begin(), frame_names.end(), name);
    return it == frame_names.end() ? -1 : static_cast<int>(it - frame_names.begin());
  }

  // For one batch of candidates (SctEngine::phi_and_loss): the poses in W of the frames
  // that do not ride with the hand (and their inverses) are the same for every candidate,
  // so they are computed once, by the same expressions as pose() (bit for bit). Sized at
  // creation: no allocation per tick.
  mutable std::vector<Eigen::Isometry3d> X_WF_fixed, X_FW_fixed;
  mutable bool use_fixed = false;
  mutable std::vector<Eigen::Isometry3d> candidates;  // phi_and_loss's H_i

  [[nodiscard]] bool rides_with_hand(const CompiledFrame& cf) const {
    return cf.root == kRootTcp || cf.root == grasped_root;
  }

  // Pose of frame f in W when the TCP is at H.
  [[nodiscard]] Eigen::Isometry3d pose(int f, const Eigen::Isometry3d& H) const {
    const CompiledFrame& cf = frames[static_cast<std::size_t>(f)];
    if (cf.root == kRootTcp) return H * cf.X_RF;
    if (cf.root == grasped_root) return H * X_TG * cf.X_RF;
    if (use_fixed) return X_WF_fixed[static_cast<std::size_t>(f)];
    return X_W_root[static_cast<std::size_t>(cf.root)] * cf.X_RF;
  }
  // pose(f, H).inverse().
  [[nodiscard]] Eigen::Isometry3d pose_inverse(int f, const Eigen::Isometry3d& H) const {
    if (use_fixed && !rides_with_hand(frames[static_cast<std::size_t>(f)])) {
      return X_FW_fixed[static_cast<std::size_t>(f)];
    }
    return pose(f, H).inverse();
  }
  void fill_fixed() const {
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const CompiledFrame& cf = frames[f];
      if (rides_with_hand(cf)) continue;
      X_WF_fixed[f] = X_W_root[static_cast<std::size_t>(cf.root)] * cf.X_RF;
      X_FW_fixed[f] = X_WF_fixed[f].inverse();
    }
  }

  // The controlled frame in the TCP frame: it must move with the hand.
  [[nodiscard]] Eigen::Isometry3d X_TC(int f) const {
    const CompiledFrame& cf = frames[static_cast<std::size_t>(f)];
    if (cf.root == kRootTcp) return cf.X_RF;
    if (cf.root == grasped_root) return X_TG * cf.X_RF;
    // Not attached to the hand (the object is not grasped): the TCP is controlled.
    return Eigen::Isometry3d::Identity();
  }
};

std::optional<Diagnostic> SctEngine::Impl::compile_frames(
    const Template& t, const std::vector<std::string>& object_names, const RobotOverride* over,
    const std::string& file) {
  // Roots, scene objects, then the template's frames (parents resolved in any order).
  frame_names = {kWorldFrame, kBaseFrame, kTcpFrame};
  // (Not `{root, {}}`: that would default-construct the Isometry, which Eigen leaves
  // uninitialised.)
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  frames = {{kRootWorld, I}, {kRootBase, I}, {kRootTcp, I}};
  object_count = static_cast<int>(object_names.size());
  for (std::size_t i = 0; i < object_names.size(); ++i) {
    frame_names.push_back(object_names[i]);
    frames.push_back({kFirstObject + static_cast<int>(i), I});
  }
  std::vector<const FrameDef*> pending;
  for (const FrameDef& f : t.frames) pending.push_back(&f);
  while (!pending.empty()) {
    bool progress = false;
    for (auto it = pending.begin(); it != pending.end();) {
      const int parent = find((*it)->parent);
      if (parent < 0) {
        ++it;
        continue;
      }
      Eigen::Isometry3d X_PF = (*it)->X_PF;
      if (over != nullptr) {
        if (const auto o = over->frame_offsets.find((*it)->name); o != over->frame_offsets.end()) {
          X_PF = o->second;
        }
      }
      const CompiledFrame& p = frames[static_cast<std::size_t>(parent)];
      frame_names.push_back((*it)->name);
      frames.push_back({p.root, p.X_RF * X_PF});
      it = pending.erase(it);
      progress = true;
    }
    if (!progress) {
      return template_error(file, pending.front()->line,
                            "frame '" + pending.front()->name + "' has an unknown parent '" +
                                pending.front()->parent + "' (or its parents form a cycle)");
    }
  }
  return std::nullopt;
}

namespace {

// The index of frame `name`, or the diagnostic at `line` of `file`.
std::optional<Diagnostic> frame_id(const SctEngine::Impl& im, const std::string& file,
                                   const std::string& name, int line, int& out) {
  out = im.find(name);
  if (out < 0) return template_error(file, line, "unknown frame '" + name + "'");
  return std::nullopt;
}

}  // namespace

std::optional<Diagnostic> SctEngine::Impl::compile_mapping(const State& s, double gain_scale,
                                                           const std::string& file,
                                                           CompiledState& cs) const {
  const auto frame = [&](const std::string& name, int& out) {
    return frame_id(*this, file, name, s.line, out);
  };
  if (auto err = frame(s.mapping.controlled, cs.controlled)) return err;
  for (const AxisMapping& a : s.mapping.axes) {
    CompiledAxis ca;
    ca.input = a.input;
    ca.kind = a.kind;
    ca.axis_F = a.axis.normalized();
    ca.gain = a.gain * gain_scale;
    if (auto err = frame(a.frame, ca.frame)) return err;
    if (!a.pivot.empty()) {
      if (auto err = frame(a.pivot, ca.pivot)) return err;
    }
    cs.axes.push_back(ca);
  }
  if (s.mapping.orient) {
    CompiledOrient co;
    if (auto err = frame(s.mapping.orient->target, co.target)) return err;
    co.axis_C = s.mapping.orient->axis.normalized();
    co.up_W = s.mapping.orient->up.normalized();
    // q3: the local axis least aligned with q1, made perpendicular (a fixed convention,
    // so the orientation is a function of the position alone).
    Eigen::Index least = 0;
    co.axis_C.cwiseAbs().minCoeff(&least);
    Eigen::Vector3d q3 = Eigen::Vector3d::Unit(least);
    q3 = (q3 - q3.dot(co.axis_C) * co.axis_C).normalized();
    co.Q.col(0) = co.axis_C;
    co.Q.col(2) = q3;
    co.Q.col(1) = q3.cross(co.axis_C);
    cs.orient = co;
  }
  if (s.mapping.path) {
    CompiledPath cp;
    cp.input = s.mapping.path->input;
    cp.points_F = s.mapping.path->points;
    cp.gain = s.mapping.path->gain * gain_scale;
    if (auto err = frame(s.mapping.path->frame, cp.frame)) return err;
    if (cp.points_F.size() < 2) {
      return template_error(file, s.line, "a path needs at least 2 points");
    }
    cs.path = cp;
  }
  return std::nullopt;
}

Expected<CompiledState> SctEngine::Impl::compile_state(const Template& t, const State& s,
                                                       double gain_scale,
                                                       const std::string& file) const {
  // The index of a named frame, or the unknown-frame diagnostic at `line`.
  const auto frame_at = [&](const std::string& name, int line, int& out) {
    return frame_id(*this, file, name, line, out);
  };
  CompiledState cs;
  if (auto err = compile_mapping(s, gain_scale, file, cs)) return *err;
  for (const ActiveConstraint& c : s.constraints) {
    CompiledConstraint cc;
    cc.source = &c;
    const std::string* frame = std::visit(
        [](const auto& shape) -> const std::string* {
          using T = std::decay_t<decltype(shape)>;
          if constexpr (std::is_same_v<T, MaxTilt>) {
            return nullptr;
          } else {
            return &shape.frame;
          }
        },
        c.shape);
    if (frame != nullptr) {
      if (auto err = frame_at(*frame, c.line, cc.frame)) return *err;
    }
    cs.constraints.push_back(cc);
  }
  cs.locked_R_FC.assign(s.constraints.size(), Eigen::Matrix3d::Identity());
  for (const Transition& tr : s.transitions) {
    int a = kRootTcp, b = kRootWorld, axis_frame = kRootWorld;
    if (!tr.metric.a.empty()) {
      if (auto err = frame_at(tr.metric.a, tr.line, a)) return *err;
    }
    if (!tr.metric.b.empty()) {
      if (auto err = frame_at(tr.metric.b, tr.line, b)) return *err;
    }
    if (!tr.metric.frame.empty()) {
      if (auto err = frame_at(tr.metric.frame, tr.line, axis_frame)) return *err;
    }
    if (t.state_index(tr.to) < 0) {
      return template_error(file, tr.line, "transition to unknown state '" + tr.to + "'");
    }
    cs.metric_frames.emplace_back(a, b);
    cs.metric_axis_frame.push_back(axis_frame);
  }
  if (s.auto_motion) {
    if (auto err = frame_at(s.auto_motion->target, s.line, cs.auto_target)) {
      return *err;
    }
  }
  return cs;
}

namespace {

// Orientation whose q1 axis points along `a` with q3 turned towards `up` (exact function
// of the direction; keeps `fallback` where up is parallel to a).
Eigen::Matrix3d look_along(const CompiledOrient& o, const Eigen::Vector3d& a,
                           const Eigen::Matrix3d& fallback) {
  Eigen::Vector3d w3 = o.up_W - o.up_W.dot(a) * a;
  if (w3.norm() < 1e-9) return fallback;
  w3.normalize();
  Eigen::Matrix3d W;
  W.col(0) = a;
  W.col(2) = w3;
  W.col(1) = w3.cross(a);
  return W * o.Q.transpose();
}

// 2-D projection onto the cone {(along, r) : r <= along tan(alpha), along >= 0}.
Eigen::Vector3d project_cone(const Eigen::Vector3d& d, const Eigen::Vector3d& u, double alpha) {
  const double along = d.dot(u);
  const Eigen::Vector3d radial = d - along * u;
  const double r = radial.norm();
  if (along >= 0.0 && r <= along * std::tan(alpha)) return d;
  const double c = std::cos(alpha), s = std::sin(alpha);
  const double t = along * c + r * s;  // position along the cone's surface ray
  if (t <= 0.0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d e = r > 1e-12 ? Eigen::Vector3d(radial / r) : perpendicular(u);
  return t * (c * u + s * e);
}

}  // namespace

SctEngine::~SctEngine() = default;

Expected<std::unique_ptr<SctEngine>> SctEngine::create(Template t,
                                                       const std::vector<std::string>& object_names,
                                                       const EngineOptions& options) {
  std::unique_ptr<SctEngine> e(new SctEngine());
  e->options_ = options;
  e->impl_ = std::make_unique<Impl>();
  Impl& im = *e->impl_;
  const std::string file = t.source.empty() ? t.name : t.source;
  auto fail = [&](int line, std::string message) {
    return template_error(file, line, std::move(message));
  };
  for (const std::string& o : t.objects) {
    if (std::find(object_names.begin(), object_names.end(), o) == object_names.end()) {
      std::string have;
      for (const std::string& n : object_names) have += (have.empty() ? "" : ", ") + n;
      return fail(0, "the scene has no object '" + o + "' (it has: " + have + ")");
    }
  }
  const RobotOverride* over = nullptr;
  if (const auto it = t.overrides.find(options.robot_id); it != t.overrides.end()) {
    over = &it->second;
  }

  if (auto err = im.compile_frames(t, object_names, over, file)) return *err;
  const double gain_scale = over != nullptr ? over->gain_scale : 1.0;
  for (const State& s : t.states) {
    Expected<CompiledState> cs = im.compile_state(t, s, gain_scale, file);
    if (!cs) return cs.error();
    im.states.push_back(std::move(*cs));
  }
  if (t.states.empty()) return fail(0, "a template needs at least one state");
  const int initial = t.state_index(t.initial);
  const int goal = t.state_index(t.goal);
  if (initial < 0) return fail(0, "unknown initial state '" + t.initial + "'");
  if (goal < 0) return fail(0, "unknown goal state '" + t.goal + "'");
  e->t_ = std::move(t);
  // The compiled constraints point into the template: re-point them at the moved copy.
  for (std::size_t s = 0; s < e->t_.states.size(); ++s) {
    for (std::size_t c = 0; c < e->t_.states[s].constraints.size(); ++c) {
      im.states[s].constraints[c].source = &e->t_.states[s].constraints[c];
    }
  }
  e->state_ = initial;
  e->goal_ = goal;
  im.X_W_root.assign(static_cast<std::size_t>(kFirstObject + im.object_count),
                     Eigen::Isometry3d::Identity());
  im.X_WF_fixed.assign(im.frames.size(), Eigen::Isometry3d::Identity());
  im.X_FW_fixed.assign(im.frames.size(), Eigen::Isometry3d::Identity());
  return e;
}

void SctEngine::reset(const WorldState& world) { jump(world, t_.state_index(t_.initial)); }

void SctEngine::jump(const WorldState& world, int s) {
  resume(world, s, world.X_WT);
  pending_gripper_ = t_.states[static_cast<std::size_t>(state_)].on_enter_gripper;
}

void SctEngine::resume(const WorldState& world, int s, const Eigen::Isometry3d& H) {
  Impl& im = *impl_;
  im.X_W_root[kRootBase] = orthonormal(world.X_WB);
  for (int i = 0; i < im.object_count && i < static_cast<int>(world.X_WO.size()); ++i) {
    im.X_W_root[static_cast<std::size_t>(kFirstObject + i)] =
        orthonormal(world.X_WO[static_cast<std::size_t>(i)]);
  }
  H_ = orthonormal(H);
  im.grasped_object = world.grasped_object;  // held already: not a new grasp (chaining)
  came_from_ = -1;
  moving_to_.reset();
  pending_gripper_ = GripperAction::kNone;
  const bool known = s >= 0 && s < static_cast<int>(t_.states.size());
  enter(known ? s : t_.state_index(t_.initial), -1);
}

// --- eq. (1): phi_s --------------------------------------------------------------------------

Eigen::Isometry3d SctEngine::phi(int s, const Eigen::Vector3d& x,
                                 const Eigen::Isometry3d& H_prev) const {
  // Safety rule and eq. (2) for x = 0: the pose stays exactly where it is (recomputing an
  // orientation from the position would change it by rounding every tick).
  if (x.isZero(0.0)) return H_prev;
  return map_and_project(s, x, H_prev, tick_constants(s, H_prev));
}

Eigen::Isometry3d SctEngine::project(int s, const Eigen::Isometry3d& H) const {
  return map_and_project(s, Eigen::Vector3d::Zero(), H, tick_constants(s, H));
}

SctEngine::TickConstants SctEngine::tick_constants(int s, const Eigen::Isometry3d& H_prev) const {
  const Impl& im = *impl_;
  const CompiledState& cs = im.states[static_cast<std::size_t>(s)];
  TickConstants c;
  c.X_TC = im.X_TC(cs.controlled);
  c.X_CT = c.X_TC.inverse();
  c.C_prev = H_prev * c.X_TC;
  const auto rides = [&](int f) {
    return im.rides_with_hand(im.frames[static_cast<std::size_t>(f)]);
  };
  for (const CompiledConstraint& cc : cs.constraints)
    c.frames_ride = c.frames_ride || rides(cc.frame);
  if (cs.orient) c.frames_ride = c.frames_ride || rides(cs.orient->target);
  return c;
}

std::span<const Eigen::Isometry3d> SctEngine::phi_and_loss(int s, int k, double scale,
                                                           std::span<const Eigen::Vector3d> u,
                                                           const Eigen::Isometry3d& H_prev,
                                                           std::span<double> L) const {
  const Impl& im = *impl_;
  if (im.candidates.size() < u.size()) im.candidates.resize(u.size());
  im.fill_fixed();
  im.use_fixed = true;
  const TickConstants c = tick_constants(s, H_prev);
  for (std::size_t i = 0; i < u.size(); ++i) {
    const Eigen::Vector3d x = scale * u[i];
    Eigen::Isometry3d& H = im.candidates[i];
    H = x.isZero(0.0) ? H_prev : map_and_project(s, x, H_prev, c);  // as phi()
    L[i] = loss(s, k, H, H_prev);
  }
  im.use_fixed = false;
  return {im.candidates.data(), u.size()};
}

Eigen::Isometry3d SctEngine::map_and_project(int s, const Eigen::Vector3d& x,
                                             const Eigen::Isometry3d& H_prev,
                                             const TickConstants& tc) const {
  const Impl& im = *impl_;
  const CompiledState& cs = im.states[static_cast<std::size_t>(s)];
  const double dt = options_.dt_s;
  Eigen::Isometry3d C = tc.C_prev;

  // Input mapping: each x_i moves the controlled frame along / about its axis.
  for (const CompiledAxis& a : cs.axes) {
    const double u = x[a.input];
    if (u == 0.0) continue;
    const Eigen::Vector3d axis_W = im.pose(a.frame, H_prev).linear() * a.axis_F;
    if (a.kind == MotionKind::kTranslate) {
      C.translation() += a.gain * u * dt * axis_W;
    } else {
      const Eigen::Vector3d p =
          a.pivot < 0 ? Eigen::Vector3d(C.translation()) : im.pose(a.pivot, H_prev).translation();
      const Eigen::Matrix3d R = rotation_about(axis_W, a.gain * u * dt);
      C.translation() = p + R * (C.translation() - p);
      C.linear() = R * C.linear();
    }
  }
  if (cs.path && x[cs.path->input] != 0.0) {
    // 1-D motion along the polyline: project, advance by the arc length, clamp to the ends.
    const Eigen::Isometry3d X_WF = im.pose(cs.path->frame, H_prev);
    const Eigen::Vector3d p_F =
        im.pose_inverse(cs.path->frame, H_prev) * Eigen::Vector3d(C.translation());
    const auto& pts = cs.path->points_F;
    double best = std::numeric_limits<double>::infinity(), s_at = 0.0, s_run = 0.0;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const Eigen::Vector3d seg = pts[i + 1] - pts[i];
      const double len = seg.norm();
      const double t = len > 0 ? std::clamp((p_F - pts[i]).dot(seg) / (len * len), 0.0, 1.0) : 0.0;
      const double d = (pts[i] + t * seg - p_F).norm();
      if (d < best) {
        best = d;
        s_at = s_run + t * len;
      }
      s_run += len;
    }
    double target = std::clamp(s_at + cs.path->gain * x[cs.path->input] * dt, 0.0, s_run);
    Eigen::Vector3d q = pts.back();
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const double len = (pts[i + 1] - pts[i]).norm();
      if (target <= len || i + 2 == pts.size()) {
        q = pts[i] + (len > 0 ? std::min(target / len, 1.0) : 0.0) * (pts[i + 1] - pts[i]);
        break;
      }
      target -= len;
    }
    C.translation() = X_WF * q;
  }

  // Active constraints as projections (eq. 2): positions first, a few passes since one
  // projection can push out of another, then the orientation that follows the position.
  // Frames are read at the new pose (only those riding with the hand depend on it).
  const Eigen::Isometry3d H_of_C = tc.frames_ride ? C * tc.X_CT : H_prev;
  for (int pass = 0; pass < options_.projection_passes; ++pass) {
    bool moved = false;
    for (const CompiledConstraint& cc : cs.constraints) {
      Eigen::Vector3d p = C.translation();
      const Eigen::Vector3d before = p;
      std::visit(
          [&](const auto& shape) {
            using T = std::decay_t<decltype(shape)>;
            if constexpr (std::is_same_v<T, Cone>) {
              const Eigen::Isometry3d F = im.pose(cc.frame, H_of_C);
              const Eigen::Vector3d u = (F.linear() * shape.axis).normalized();
              p = F.translation() + project_cone(p - F.translation(), u, shape.half_angle_rad);
            } else if constexpr (std::is_same_v<T, Plane>) {
              const Eigen::Isometry3d F = im.pose(cc.frame, H_of_C);
              const Eigen::Vector3d n = (F.linear() * shape.normal).normalized();
              const double below = shape.offset_m - n.dot(p - F.translation());
              if (below > 0.0) p += below * n;
            } else if constexpr (std::is_same_v<T, DistanceBounds>) {
              const Eigen::Vector3d c = im.pose(cc.frame, H_of_C).translation();
              const Eigen::Vector3d d = p - c;
              const double r = d.norm();
              const double r_ok = std::clamp(r, shape.min_m, shape.max_m);
              if (r_ok != r) {
                p = c + r_ok * (r > 1e-12 ? Eigen::Vector3d(d / r) : Eigen::Vector3d::UnitZ());
              }
            } else if constexpr (std::is_same_v<T, Box>) {
              const Eigen::Isometry3d F = im.pose(cc.frame, H_of_C);
              const Eigen::Vector3d q = im.pose_inverse(cc.frame, H_of_C) * p;
              p = F * q.cwiseMax(shape.min).cwiseMin(shape.max);
            } else if constexpr (std::is_same_v<T, Cylinder>) {
              const Eigen::Isometry3d F = im.pose(cc.frame, H_of_C);
              Eigen::Vector3d q = im.pose_inverse(cc.frame, H_of_C) * p;
              const double r = q.head<2>().norm();
              if (r > shape.radius_m) q.head<2>() *= shape.radius_m / r;
              q.z() = std::clamp(q.z(), shape.z_min_m, shape.z_max_m);
              p = F * q;
            }
          },
          cc.source->shape);
      if ((p - before).squaredNorm() > 0.0) {
        C.translation() = p;
        moved = true;
      }
    }
    if (!moved) break;
  }
  if (cs.orient) {
    const Eigen::Vector3d to = im.pose(cs.orient->target, H_of_C).translation() - C.translation();
    if (to.norm() > 1e-9) C.linear() = look_along(*cs.orient, to.normalized(), C.linear());
  }
  for (std::size_t i = 0; i < cs.constraints.size(); ++i) {
    const ActiveConstraint& c = *cs.constraints[i].source;
    if (const auto* tilt = std::get_if<MaxTilt>(&c.shape)) {
      const Eigen::Vector3d a = C.linear() * tilt->axis.normalized();
      const Eigen::Vector3d ref = tilt->reference.normalized();
      const double theta = angle_between(a, ref);
      if (theta > tilt->max_angle_rad) {
        // Turn back about the controlled frame's origin (the bottle's tip stays put).
        Eigen::Vector3d n = a.cross(ref);
        n = n.norm() > 1e-12 ? Eigen::Vector3d(n.normalized()) : perpendicular(ref);
        C.linear() = rotation_about(n, theta - tilt->max_angle_rad) * C.linear();
      }
    } else if (const auto* lock = std::get_if<OrientationLock>(&c.shape)) {
      const Eigen::Matrix3d R_WF = im.pose(cs.constraints[i].frame, H_of_C).linear();
      C.linear() = R_WF * (lock->R_FC ? *lock->R_FC : cs.locked_R_FC[i]);
    }
  }
  const Eigen::Isometry3d H = orthonormal(orthonormal(C) * tc.X_CT);
  // eq. (2) by construction: a step the projections cannot bring onto M(s) is refused.
  if (violation(s, H, tc.X_TC) > options_.tolerance) return H_prev;
  return H;
}

double SctEngine::violation(int s, const Eigen::Isometry3d& H) const {
  return violation(s, H, impl_->X_TC(impl_->states[static_cast<std::size_t>(s)].controlled));
}

double SctEngine::violation(int s, const Eigen::Isometry3d& H,
                            const Eigen::Isometry3d& X_TC) const {
  const Impl& im = *impl_;
  const CompiledState& cs = im.states[static_cast<std::size_t>(s)];
  const Eigen::Isometry3d C = H * X_TC;
  const Eigen::Vector3d p = C.translation();
  double worst = 0.0;
  for (std::size_t i = 0; i < cs.constraints.size(); ++i) {
    const CompiledConstraint& cc = cs.constraints[i];
    const double v = std::visit(
        [&](const auto& shape) -> double {
          using T = std::decay_t<decltype(shape)>;
          if constexpr (std::is_same_v<T, MaxTilt>) {
            return std::max(0.0, angle_between(C.linear() * shape.axis.normalized(),
                                               shape.reference.normalized()) -
                                     shape.max_angle_rad);
          } else if constexpr (std::is_same_v<T, Cone>) {
            const Eigen::Isometry3d F = im.pose(cc.frame, H);
            const Eigen::Vector3d d = p - F.translation();
            return (project_cone(d, (F.linear() * shape.axis).normalized(), shape.half_angle_rad) -
                    d)
                .norm();
          } else if constexpr (std::is_same_v<T, Plane>) {
            const Eigen::Isometry3d F = im.pose(cc.frame, H);
            return std::max(
                0.0,
                shape.offset_m - (F.linear() * shape.normal).normalized().dot(p - F.translation()));
          } else if constexpr (std::is_same_v<T, DistanceBounds>) {
            const double r = (p - im.pose(cc.frame, H).translation()).norm();
            return std::max({0.0, shape.min_m - r, r - shape.max_m});
          } else if constexpr (std::is_same_v<T, Box>) {
            const Eigen::Vector3d q = im.pose_inverse(cc.frame, H) * p;
            return ((q - shape.max).cwiseMax(0.0) + (shape.min - q).cwiseMax(0.0)).norm();
          } else if constexpr (std::is_same_v<T, Cylinder>) {
            const Eigen::Vector3d q = im.pose_inverse(cc.frame, H) * p;
            return std::max({0.0, q.head<2>().norm() - shape.radius_m, shape.z_min_m - q.z(),
                             q.z() - shape.z_max_m});
          } else {  // OrientationLock
            const Eigen::Matrix3d R_WF = im.pose(cc.frame, H).linear();
            const Eigen::Matrix3d R = R_WF * (shape.R_FC ? *shape.R_FC : cs.locked_R_FC[i]);
            return Eigen::AngleAxisd(R.transpose() * C.linear()).angle();
          }
        },
        cc.source->shape);
    worst = std::max(worst, v);
  }
  if (cs.orient) {
    const Eigen::Vector3d to = im.pose(cs.orient->target, H).translation() - p;
    if (to.norm() > 1e-9) {
      const Eigen::Matrix3d R = look_along(*cs.orient, to.normalized(), C.linear());
      worst = std::max(worst, Eigen::AngleAxisd(R.transpose() * C.linear()).angle());
    }
  }
  return worst;
}

bool SctEngine::on_manifold(int s, const Eigen::Isometry3d& H) const {
  return violation(s, H) <= options_.tolerance;
}

// --- transitions -----------------------------------------------------------------------------

double SctEngine::metric(int s, int k, const Eigen::Isometry3d& H) const {
  const Impl& im = *impl_;
  const CompiledState& cs = im.states[static_cast<std::size_t>(s)];
  const Transition& tr =
      t_.states[static_cast<std::size_t>(s)].transitions[static_cast<std::size_t>(k)];
  const auto [a, b] = cs.metric_frames[static_cast<std::size_t>(k)];
  switch (tr.metric.kind) {
    case MetricKind::kDistance:
      return (im.pose(b, H).translation() - im.pose(a, H).translation()).norm();
    case MetricKind::kAxisDistance: {
      const Eigen::Vector3d axis_W =
          im.pose(cs.metric_axis_frame[static_cast<std::size_t>(k)], H).linear() *
          tr.metric.axis.normalized();
      return (im.pose(b, H).translation() - im.pose(a, H).translation()).dot(axis_W);
    }
    case MetricKind::kAngle:
      return angle_between(im.pose(a, H).linear() * tr.metric.axis,
                           im.pose(b, H).linear() * tr.metric.axis_b);
    case MetricKind::kForce:
      return im.wrench_W.head<3>().dot(tr.metric.axis.normalized());
    case MetricKind::kGripper:
      return !im.grasped_object.empty() &&
                     (tr.metric.object.empty() || tr.metric.object == im.grasped_object)
                 ? 1.0
                 : 0.0;
    case MetricKind::kTime:
      return t_in_state_s_;
  }
  return 0.0;
}

double SctEngine::loss(int s, int k, const Eigen::Isometry3d& H,
                       const Eigen::Isometry3d& H_prev) const {
  const Transition& tr =
      t_.states[static_cast<std::size_t>(s)].transitions[static_cast<std::size_t>(k)];
  if (tr.metric.kind == MetricKind::kForce) {
    // Move the way the expected force pushes back (sct §IV-A.1, wrenches).
    const CompiledState& cs = impl_->states[static_cast<std::size_t>(s)];
    const Eigen::Isometry3d X_TC = impl_->X_TC(cs.controlled);
    const Eigen::Vector3d motion = (H * X_TC).translation() - (H_prev * X_TC).translation();
    const Eigen::Vector3d expected = tr.expected_motion
                                         ? tr.expected_motion->normalized()
                                         : Eigen::Vector3d(-tr.metric.axis.normalized());
    if (motion.norm() < 1e-12) return M_PI / 2;  // no motion: neither towards nor away
    return angle_between(motion, expected);
  }
  const double v = metric(s, k, H);
  return tr.when == Comparison::kBelow ? v : tr.threshold - v;
}

bool SctEngine::fires(int s, int k, double value) const {
  const Transition& tr =
      t_.states[static_cast<std::size_t>(s)].transitions[static_cast<std::size_t>(k)];
  // Hysteresis: going back where we came from needs the metric further past the threshold,
  // so noise at the threshold cannot flip the state every tick.
  const bool back = t_.state_index(tr.to) == came_from_;
  const double h = back ? tr.hysteresis : 0.0;
  return tr.when == Comparison::kBelow ? value < tr.threshold - h : value > tr.threshold + h;
}

std::vector<std::pair<int, int>> SctEngine::plan(int from, int to) const {
  if (to < 0) to = goal_;
  const int n = static_cast<int>(t_.states.size());
  std::vector<std::pair<int, int>> via(static_cast<std::size_t>(n), {-1, -1});
  std::vector<bool> seen(static_cast<std::size_t>(n), false);
  std::deque<int> queue{from};
  seen[static_cast<std::size_t>(from)] = true;
  while (!queue.empty()) {
    const int s = queue.front();
    queue.pop_front();
    if (s == to) break;
    const auto& trs = t_.states[static_cast<std::size_t>(s)].transitions;
    for (std::size_t k = 0; k < trs.size(); ++k) {
      const int next = t_.state_index(trs[k].to);
      if (next < 0 || seen[static_cast<std::size_t>(next)]) continue;
      seen[static_cast<std::size_t>(next)] = true;
      via[static_cast<std::size_t>(next)] = {s, static_cast<int>(k)};
      queue.push_back(next);
    }
  }
  std::vector<std::pair<int, int>> path;
  if (from == to || !seen[static_cast<std::size_t>(to)]) return path;
  for (int s = to; s != from; s = via[static_cast<std::size_t>(s)].first) {
    path.push_back(via[static_cast<std::size_t>(s)]);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::optional<Eigen::Isometry3d> SctEngine::frame_pose(const std::string& name,
                                                       const Eigen::Isometry3d& H) const {
  const int f = impl_->find(name);
  if (f < 0) return std::nullopt;
  return impl_->pose(f, H);
}

Expected<Eigen::Isometry3d> frame_pose_in_world(const std::vector<FrameDef>& frames,
                                                const std::vector<std::string>& object_names,
                                                const WorldState& world, const std::string& name) {
  // A one-state machine that only carries the frames: the engine resolves them.
  Template t;
  t.name = "frames";
  t.frames = frames;
  State s;
  s.name = "frames";
  t.states.push_back(s);
  t.initial = t.goal = s.name;
  Expected<std::unique_ptr<SctEngine>> engine = SctEngine::create(std::move(t), object_names);
  if (!engine) return engine.error();
  (*engine)->reset(world);
  std::optional<Eigen::Isometry3d> X_WF = (*engine)->frame_pose(name, world.X_WT);
  if (!X_WF) return Diagnostic{"", 0, 0, "unknown frame '" + name + "'", ""};
  return *X_WF;
}

Eigen::Isometry3d SctEngine::controlled_pose(int s, const Eigen::Isometry3d& H) const {
  return H * impl_->X_TC(impl_->states[static_cast<std::size_t>(s)].controlled);
}

// --- the tick -----------------------------------------------------------------------------

void SctEngine::capture_locks() {
  Impl& im = *impl_;
  CompiledState& cs = im.states[static_cast<std::size_t>(state_)];
  const State& st = t_.states[static_cast<std::size_t>(state_)];
  const Eigen::Isometry3d C = H_ * im.X_TC(cs.controlled);
  for (std::size_t i = 0; i < st.constraints.size(); ++i) {
    if (std::holds_alternative<OrientationLock>(st.constraints[i].shape)) {
      cs.locked_R_FC[i] = im.pose(cs.constraints[i].frame, H_).linear().transpose() * C.linear();
    }
  }
}

void SctEngine::enter(int s, int from) {
  Impl& im = *impl_;
  came_from_ = from;
  state_ = s;
  t_in_state_s_ = 0.0;
  held_s_.assign(t_.states[static_cast<std::size_t>(s)].transitions.size(), 0.0);
  CompiledState& cs = im.states[static_cast<std::size_t>(s)];
  const State& st = t_.states[static_cast<std::size_t>(s)];
  const Eigen::Isometry3d C = H_ * im.X_TC(cs.controlled);
  capture_locks();
  moving_to_.reset();
  if (st.auto_motion) {
    const AutoMotion& m = *st.auto_motion;
    Eigen::Isometry3d goal_C = im.pose(cs.auto_target, H_) * m.X_target_goal;
    if (!m.position) goal_C.translation() = C.translation();
    if (!m.orientation) goal_C.linear() = C.linear();
    moving_to_ = goal_C * im.X_TC(cs.controlled).inverse();
    moving_speed_m_s_ = m.speed_m_s;
    moving_rate_rad_s_ = m.rate_rad_s;
  } else if (!on_manifold(s, H_)) {
    // Not on the new state's manifold yet (orient towards the object, say): the robot
    // aligns itself, the user input silenced, then the user drives on M(s).
    moving_to_ = project(s, H_);
    moving_speed_m_s_ = options_.align_speed_m_s;
    moving_rate_rad_s_ = options_.align_rate_rad_s;
    if (!on_manifold(s, *moving_to_)) moving_to_.reset();  // cannot reach it: user drives
  }
}

StepResult SctEngine::step(const Eigen::Vector3d& x, const WorldState& world) {
  Impl& im = *impl_;
  im.X_W_root[kRootBase] = orthonormal(world.X_WB);
  for (int i = 0; i < im.object_count && i < static_cast<int>(world.X_WO.size()); ++i) {
    im.X_W_root[static_cast<std::size_t>(kFirstObject + i)] =
        orthonormal(world.X_WO[static_cast<std::size_t>(i)]);
  }
  im.wrench_W = world.wrench_W;
  const bool new_grasp = !world.grasped_object.empty() && im.grasped_object.empty();
  im.grasped_object = world.grasped_object;
  im.grasped_root = -1;
  if (!world.grasped_object.empty()) {
    const int f = im.find(world.grasped_object);
    if (f >= kFirstObject && f < kFirstObject + im.object_count) {
      im.grasped_root = f;
      // The grasp as it is now: the object rides with the hand at this offset.
      im.X_TG =
          orthonormal(orthonormal(world.X_WT).inverse() * im.X_W_root[static_cast<std::size_t>(f)]);
    }
  }

  if (new_grasp && options_.transitions_on_actual_pose) {
    // The fingers pulled the hand onto the object as they closed: from now on hand and
    // object are one body, and a target left where the hand was before would make the
    // arm strain against the grasp. The target restarts from the hand as it is.
    H_ = project(state_, orthonormal(world.X_WT));
    capture_locks();
  }
  StepResult r;
  r.user_silenced = moving_to_.has_value();
  // Safety rule (sct §III): without a command nothing moves, automatic motions
  // included. They advance only while a command comes in (its direction is ignored):
  // the user holds any direction, or the automaton, which always commands, is on.
  const bool commanded = !x.isZero(0.0);
  if (commanded && pending_gripper_ != GripperAction::kNone) {
    r.gripper = pending_gripper_;
    pending_gripper_ = GripperAction::kNone;
  }
  Eigen::Isometry3d H_next = H_;
  bool arrived = false;
  if (moving_to_ && !commanded) {
    // Held where it is.
  } else if (moving_to_) {
    // Automatic motion at limited speed, user input ignored (footnote 7: the automaton
    // resets here too).
    const Eigen::Vector3d dp = moving_to_->translation() - H_.translation();
    const Eigen::AngleAxisd dR(moving_to_->linear() * H_.linear().transpose());
    // Position and orientation arrive together: the slower of the two sets the pace.
    const double max_dp = moving_speed_m_s_ * options_.dt_s;
    const double max_dr = moving_rate_rad_s_ * options_.dt_s;
    const double sp = dp.norm() > max_dp ? max_dp / dp.norm() : 1.0;
    const double sr = dR.angle() > max_dr ? max_dr / dR.angle() : 1.0;
    const double f = std::min(sp, sr);
    if (f >= 1.0) {
      H_next = *moving_to_;
      arrived = true;
    } else {
      H_next.translation() += f * dp;
      H_next.linear() =
          Eigen::AngleAxisd(f * dR.angle(), dR.axis()).toRotationMatrix() * H_.linear();
    }
  } else {
    H_next = phi(state_, x, H_);  // eq. (1)
  }
  // A blocked hand (pressing on the handle, the table) must not wind up the spring between
  // target and robot: a step that takes H further from the actual TCP is refused once H
  // leads by max_lead, and a step into what pushes back on the hand harder than
  // max_push_force is refused at once. H_{t-1} was on M(s), so eq. (2) still holds;
  // backing off and sliding along the obstacle are never refused.
  const Eigen::Isometry3d X_WT_actual = orthonormal(world.X_WT);
  const auto lead = [&](const Eigen::Isometry3d& H) {
    return std::pair{(H.translation() - X_WT_actual.translation()).norm(),
                     Eigen::AngleAxisd(H.linear() * X_WT_actual.linear().transpose()).angle()};
  };
  const auto [lead_m, lead_rad] = lead(H_next);
  const auto [prev_lead_m, prev_lead_rad] = lead(H_);
  const Eigen::Vector3d& f_W = world.contact_force_W;
  const bool into_push = f_W.norm() > options_.max_push_force_N &&
                         (H_next.translation() - H_.translation()).dot(f_W) < 0.0;
  // (A rotation about the TCP leaves the position lead as it was, up to rounding.)
  constexpr double kGrowth = 1e-9;
  r.held_back = into_push || (lead_m > options_.max_lead_m && lead_m > prev_lead_m + kGrowth) ||
                (lead_rad > options_.max_lead_rad && lead_rad > prev_lead_rad + kGrowth);
  if (!r.held_back) {
    H_ = H_next;
    if (arrived) {
      moving_to_.reset();
      capture_locks();  // the orientation the motion arrived at is the one to keep
    }
  }
  t_in_state_s_ += options_.dt_s;

  const State& st = t_.states[static_cast<std::size_t>(state_)];
  const Eigen::Isometry3d H_metric = options_.transitions_on_actual_pose ? X_WT_actual : H_;
  if (!moving_to_) {
    for (std::size_t k = 0; k < st.transitions.size(); ++k) {
      const bool holds =
          fires(state_, static_cast<int>(k), metric(state_, static_cast<int>(k), H_metric));
      held_s_[k] = holds ? held_s_[k] + options_.dt_s : 0.0;
      // hold_s: the condition held for that long without a break (debounce). The
      // tolerance keeps n ticks of dt from missing n * dt by rounding.
      if (holds && held_s_[k] + 1e-9 >= st.transitions[k].hold_s + options_.dt_s) {
        const int from = state_;
        enter(t_.state_index(st.transitions[k].to), from);
        r.entered = true;
        pending_gripper_ = GripperAction::kNone;  // the new state's own action counts
        const GripperAction g = t_.states[static_cast<std::size_t>(state_)].on_enter_gripper;
        if (g != GripperAction::kNone) r.gripper = g;
        break;
      }
    }
  }
  r.state = state_;
  r.X_WT_target = H_;
  r.goal_reached = state_ == goal_;
  const State& now = t_.states[static_cast<std::size_t>(state_)];
  for (std::size_t k = 0; k < now.transitions.size(); ++k) {
    const Transition& tr = now.transitions[k];
    TransitionStatus ts;
    ts.to = tr.to;
    ts.value = metric(state_, static_cast<int>(k), H_metric);
    const bool back = t_.state_index(tr.to) == came_from_;
    const double h = back ? tr.hysteresis : 0.0;
    ts.threshold = tr.when == Comparison::kBelow ? tr.threshold - h : tr.threshold + h;
    ts.when = tr.when;
    ts.fires = fires(state_, static_cast<int>(k), ts.value);  // the condition, hold_s aside
    r.transitions.push_back(ts);
  }
  return r;
}

}  // namespace scs::sct
