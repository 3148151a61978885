// The shipped templates (templates/*.yaml) against eq. (2) of sct-integrated-autonomy:
// for every state, random commands from random poses on M(s) keep the pose on M(s), and
// no active constraint is ever violated.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "core/sct/sct_engine.h"
#include "core/sct/sct_yaml.h"
#include "core/sim/scene.h"

namespace scs::sct {
namespace {

const Scene& table() {
  static const Scene scene = load_scene_by_name("table").value();
  return scene;
}

// The scene object a frame is attached to, or "" (builtin frames).
std::string object_of(const Template& t, std::string frame) {
  for (int guard = 0; guard < 32; ++guard) {
    if (std::find(t.objects.begin(), t.objects.end(), frame) != t.objects.end()) return frame;
    const FrameDef* f = t.frame(frame);
    if (f == nullptr) return "";
    frame = f->parent;
  }
  return "";
}

// The worst breach of the state's cones, measured as the angle between the controlled
// origin's offset from the apex and the cone's axis (not through the engine's own
// projection, which a wrong but idempotent cone would pass).
double cone_breach_rad(const SctEngine& engine, const State& st, int s,
                       const Eigen::Isometry3d& H) {
  double worst = 0.0;
  const Eigen::Vector3d p_WC = engine.controlled_pose(s, H).translation();
  for (const ActiveConstraint& c : st.constraints) {
    const auto* cone = std::get_if<Cone>(&c.shape);
    if (cone == nullptr) continue;
    const std::optional<Eigen::Isometry3d> X_WF = engine.frame_pose(cone->frame, H);
    if (!X_WF) {
      ADD_FAILURE() << "cone frame '" << cone->frame << "' does not resolve";
      continue;
    }
    const Eigen::Vector3d d = p_WC - X_WF->translation();
    const Eigen::Vector3d axis_W = (X_WF->linear() * cone->axis).normalized();
    const double angle = std::atan2(d.cross(axis_W).norm(), d.dot(axis_W));
    worst = std::max(worst, angle - cone->half_angle_rad);
  }
  return worst;
}

TEST(SctTemplates, TheFourTemplatesOfThePaperAreShipped) {
  EXPECT_THAT(shipped_template_names(),
              ::testing::IsSupersetOf({"grasp", "pour", "pick-and-place", "drawer-open"}));
}

// `scstudio validate` prints it as "goal G reachable in K transitions".
TEST(SctTemplates, TransitionsToGoalCountsTheShortestWayThroughTheStates) {
  // approach -> align -> grasp, with a shortcut approach -> grasp and a way back.
  Template t;
  t.initial = "approach";
  t.goal = "grasp";
  t.states.resize(3);
  t.states[0].name = "approach";
  t.states[1].name = "align";
  t.states[2].name = "grasp";
  t.states[0].transitions.resize(1);
  t.states[0].transitions[0].to = "align";
  t.states[1].transitions.resize(2);
  t.states[1].transitions[0].to = "approach";
  t.states[1].transitions[1].to = "grasp";
  EXPECT_EQ(t.transitions_to_goal(), 2);
  t.states[0].transitions.resize(2);
  t.states[0].transitions[1].to = "grasp";
  EXPECT_EQ(t.transitions_to_goal(), 1);
  // A goal no transition leads to (the loader refuses it; a hand-built one gives -1).
  t.states[0].transitions.resize(1);
  t.states[1].transitions.resize(1);
  EXPECT_EQ(t.transitions_to_goal(), -1);
  t.goal = t.initial;
  EXPECT_EQ(t.transitions_to_goal(), 0);
}

// The table scene's objects by name and at their poses, as an engine's world sees them.
struct TableWorld {
  std::vector<std::string> objects;
  WorldState world;
};
TableWorld table_world() {
  TableWorld t;
  for (const SceneObject& o : table().objects) {
    t.objects.push_back(o.name);
    t.world.X_WO.push_back(o.X_WO);
  }
  return t;
}

TEST(SctTemplates, EveryStateKeepsRandomCommandsOnItsManifold) {
  const auto [objects, base_world] = table_world();
  for (const std::string& name : shipped_template_names()) {
    Expected<Template> t = resolve_template(name);
    ASSERT_TRUE(t.ok()) << t.error().str();
    auto created = SctEngine::create(t.value(), objects);
    ASSERT_TRUE(created.ok()) << created.error().str();
    SctEngine& engine = *created.value();
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> ux(0.2, 0.8), uy(-0.6, 0.5), uz(0.02, 0.6), u(-1, 1);
    for (int s = 0; s < static_cast<int>(t->states.size()); ++s) {
      const State& st = t->states[static_cast<std::size_t>(s)];
      WorldState world = base_world;
      world.grasped_object = object_of(*t, st.mapping.controlled);
      int starts = 0, commands = 0, attempts = 0, moved = 0;
      while (commands < 10000 && attempts < 20000) {
        ++attempts;
        // A random pose, projected onto M(s) by a zero command; kept if it landed there.
        world.X_WT = Eigen::Isometry3d::Identity();
        world.X_WT.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
        world.X_WT.translation() = Eigen::Vector3d(ux(rng), uy(rng), uz(rng));
        engine.reset(world);
        engine.jump_to(s);
        (void)engine.step(Eigen::Vector3d::Zero(), world);  // the grasp offset, projection
        Eigen::Isometry3d H = engine.project(s, engine.pose());
        if (!engine.on_manifold(s, H)) continue;
        ++starts;
        for (int i = 0; i < 200; ++i, ++commands) {
          const Eigen::Vector3d x(u(rng), u(rng), u(rng));
          const Eigen::Isometry3d H_next = engine.phi(s, x, H);
          moved += H_next.isApprox(H, 1e-12) ? 0 : 1;
          H = H_next;
          ASSERT_LE(engine.violation(s, H), 1e-6)
              << name << " state '" << st.name << "' start " << starts << " command " << i;
          ASSERT_LE(cone_breach_rad(engine, st, s, H), 1e-6)
              << name << " state '" << st.name << "' start " << starts << " command " << i;
        }
      }
      EXPECT_GE(commands, 10000) << name << " state '" << st.name << "': only " << starts << " of "
                                 << attempts << " random poses reached M(s)";
      // The constraints hold by projecting, not by refusing: the user still moves.
      if (!st.mapping.axes.empty() || st.mapping.path) {
        EXPECT_GT(moved, commands / 2) << name << " state '" << st.name << "'";
      }
    }
  }
}

// The automaton evaluates its n candidates through phi_and_loss (what they share computed
// once): every shipped state and transition gives bit for bit what phi and loss give one
// candidate at a time, with and without the object grasped, from poses on M(s).
TEST(SctTemplates, CandidatesAtOnceAreBitForBitTheOneAtATimeResults) {
  const auto [objects, base_world] = table_world();
  const auto same = [](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return std::memcmp(a.data(), b.data(), sizeof(double) * 16) == 0;
  };
  int compared = 0, moved = 0;
  for (const std::string& name : shipped_template_names()) {
    Expected<Template> t = resolve_template(name);
    ASSERT_TRUE(t.ok()) << t.error().str();
    auto created = SctEngine::create(t.value(), objects);
    ASSERT_TRUE(created.ok()) << created.error().str();
    SctEngine& engine = *created.value();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(0.2, 0.8), uy(-0.6, 0.5), uz(0.02, 0.6), u(-1, 1);
    std::vector<Eigen::Vector3d> x(40);
    std::vector<double> L(x.size());
    for (int s = 0; s < static_cast<int>(t->states.size()); ++s) {
      const State& st = t->states[static_cast<std::size_t>(s)];
      for (const std::string& grasped : {std::string(), object_of(*t, st.mapping.controlled)}) {
        WorldState world = base_world;
        world.grasped_object = grasped;
        for (int start = 0; start < 20; ++start) {
          world.X_WT = Eigen::Isometry3d::Identity();
          world.X_WT.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
          world.X_WT.translation() = Eigen::Vector3d(ux(rng), uy(rng), uz(rng));
          engine.reset(world);
          engine.jump_to(s);
          (void)engine.step(Eigen::Vector3d::Zero(), world);
          const Eigen::Isometry3d H_prev = engine.project(s, engine.pose());
          for (auto& xi : x) xi = Eigen::Vector3d(u(rng), u(rng), u(rng));
          x[0].setZero();  // no command: H_prev itself
          for (int k = 0; k < static_cast<int>(st.transitions.size()); ++k) {
            const auto H = engine.phi_and_loss(s, k, 0.5, x, H_prev, L);
            ASSERT_EQ(H.size(), x.size());
            for (std::size_t i = 0; i < x.size(); ++i, ++compared) {
              const Eigen::Isometry3d H_one = engine.phi(s, 0.5 * x[i], H_prev);
              const double L_one = engine.loss(s, k, H_one, H_prev);
              moved += same(H_one, H_prev) ? 0 : 1;
              ASSERT_TRUE(same(H[i], H_one))
                  << name << " state '" << st.name << "' candidate " << i << "\n"
                  << H[i].matrix() << "\nvs\n"
                  << H_one.matrix();
              ASSERT_EQ(std::memcmp(&L[i], &L_one, sizeof(double)), 0)
                  << name << " state '" << st.name << "' transition " << k << ": " << L[i] << " vs "
                  << L_one;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(compared, 10000);
  EXPECT_GT(moved, compared / 2);  // most candidates moved: the projections were exercised
}

}  // namespace
}  // namespace scs::sct
