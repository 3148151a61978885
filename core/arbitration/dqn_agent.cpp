#include "core/arbitration/dqn_agent.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/common/yaml_reader.h"
#include "core/robot/robot_registry.h"

namespace scs::arb {
namespace {

using Node = YAML::Node;

constexpr std::array<int, 4> kLayerSizes = {kDqnFeatureCount, kDqnHiddenCount, kDqnHiddenCount,
                                            kDqnActionCount};

std::string layer_sizes_text(const std::vector<int>& sizes) {
  std::string s = "[";
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    s += (i ? ", " : "") + std::to_string(sizes[i]);
  }
  return s + "]";
}

// The shortest decimal that reads back as the same double (std::to_chars).
std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

template <typename V>
std::string list(const V& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

template <typename W, typename B>
void write_layer(std::ostringstream& out, const W& weights, const B& bias, bool last) {
  out << "    {\n      \"weights\": [\n";
  for (Eigen::Index i = 0; i < weights.rows(); ++i) {
    const Eigen::Matrix<double, 1, Eigen::Dynamic> row = weights.row(i);
    out << "        " << list(row) << (i + 1 < weights.rows() ? ",\n" : "\n");
  }
  out << "      ],\n      \"bias\": " << list(bias) << "\n    }" << (last ? "\n" : ",\n");
}

class Parser {
 public:
  explicit Parser(const std::string& file) : r_(file) {}

  DqnAgentFile parse(const Node& root) {
    DqnAgentFile f;
    r_.expect_map(root, "");
    r_.check_keys(root, "",
                  {"format", "version", "command", "training", "task", "features", "reward",
                   "output", "evaluation", "layer_sizes", "layers"});
    const Node format = r_.require(root, "format", "");
    if (r_.string(format, "format") != kDqnFileFormat) {
      r_.fail(format,
              "not a DQN weight file: format is '" + format.Scalar() + "', expected '" +
                  kDqnFileFormat + "'",
              "format");
    }
    const Node version = r_.require(root, "version", "");
    f.version = whole(version, "version", 0, 1000000);
    if (f.version != kDqnFileVersion) {
      r_.fail(version,
              "unsupported version " + std::to_string(f.version) + " (this build reads " +
                  std::to_string(kDqnFileVersion) + ")",
              "version");
    }
    f.command = r_.string(r_.require(root, "command", ""), "command");
    parse_training(r_.require(root, "training", ""), f.training);
    parse_task(r_.require(root, "task", ""), f.task);
    const Node features = r_.require(root, "features", "");
    r_.expect_map(features, "features");
    r_.check_keys(features, "features", {"delta_scale_m", "inputs"});
    f.scaling.delta_scale_m = r_.positive(r_.require(features, "delta_scale_m", "features"),
                                          "features.delta_scale_m", "delta_scale_m");
    f.scaling.workspace_min_W = f.task.workspace_min_W;
    f.scaling.workspace_max_W = f.task.workspace_max_W;
    if (const Node n = features["inputs"]) (void)r_.strings(n, "features.inputs");
    if (const Node n = root["reward"]) (void)r_.string(n, "reward");
    if (const Node n = root["output"]) (void)r_.string(n, "output");
    if (const Node n = root["evaluation"]) parse_evaluation(n, f);
    parse_layers(r_.require(root, "layer_sizes", ""), r_.require(root, "layers", ""), f.network);
    return f;
  }

 private:
  int whole(const Node& n, const std::string& path, double lo, double hi) {
    const double v = r_.number(n, path);
    if (v != std::floor(v) || v < lo || v > hi) {
      r_.fail(n,
              "expected a whole number from " + num(lo) + " to " + num(hi) + ", got " + n.Scalar(),
              path);
    }
    return static_cast<int>(v);
  }

  double number(const Node& map, const char* key, const std::string& section, bool required) {
    const Node n = required ? r_.require(map, key, section) : map[key];
    return r_.number(n, YamlReader::join(section, key));
  }

  void parse_training(const Node& n, DqnTrainingOptions& t) {
    r_.expect_map(n, "training");
    r_.check_keys(
        n, "training",
        {"seed", "episodes", "max_episode_steps", "gamma", "batch_size", "replay_capacity",
         "warmup_transitions", "target_sync_updates", "learning_rate", "learning_rate_final",
         "epsilon_start", "epsilon_final", "epsilon_decay_fraction", "huber_delta"});
    const Node seed = r_.require(n, "seed", "training");
    const double s = r_.number(seed, "training.seed");
    if (s < 0 || s != std::floor(s) || s > 9.0e15) {
      r_.fail(seed, "seed must be a whole number >= 0", "training.seed");
    }
    t.seed = static_cast<std::uint64_t>(s);
    t.episodes = whole(r_.require(n, "episodes", "training"), "training.episodes", 0, 1e9);
    auto opt_int = [&](const char* key, int& out) {
      if (const Node v = n[key]) out = whole(v, YamlReader::join("training", key), 0, 1e9);
    };
    auto opt_num = [&](const char* key, double& out) {
      if (n[key]) out = number(n, key, "training", false);
    };
    opt_int("max_episode_steps", t.max_episode_steps);
    opt_num("gamma", t.gamma);
    opt_int("batch_size", t.batch_size);
    opt_int("replay_capacity", t.replay_capacity);
    opt_int("warmup_transitions", t.warmup_transitions);
    opt_int("target_sync_updates", t.target_sync_updates);
    opt_num("learning_rate", t.learning_rate);
    opt_num("learning_rate_final", t.learning_rate_final);
    opt_num("epsilon_start", t.epsilon_start);
    opt_num("epsilon_final", t.epsilon_final);
    opt_num("epsilon_decay_fraction", t.epsilon_decay_fraction);
    opt_num("huber_delta", t.huber_delta);
  }

  void parse_task(const Node& n, ReachTaskSettings& t) {
    r_.expect_map(n, "task");
    r_.check_keys(n, "task", {"step_m", "goal_tolerance_m", "workspace_min_W", "workspace_max_W"});
    t.step_m = r_.positive(r_.require(n, "step_m", "task"), "task.step_m", "step_m");
    t.goal_tolerance_m = r_.positive(r_.require(n, "goal_tolerance_m", "task"),
                                     "task.goal_tolerance_m", "goal_tolerance_m");
    t.workspace_min_W =
        r_.vector3(r_.require(n, "workspace_min_W", "task"), "task.workspace_min_W");
    t.workspace_max_W =
        r_.vector3(r_.require(n, "workspace_max_W", "task"), "task.workspace_max_W");
    if (!(t.workspace_min_W.array() < t.workspace_max_W.array()).all()) {
      r_.fail(n, "workspace_min_W must be below workspace_max_W in x, y and z", "task");
    }
  }

  void parse_evaluation(const Node& n, DqnAgentFile& f) {
    r_.expect_map(n, "evaluation");
    r_.check_keys(n, "evaluation",
                  {"episodes", "seed", "max_steps", "successes", "success_rate", "mean_steps",
                   "greedy_mean_steps", "step_ratio"});
    AgentEvaluation e;
    e.episodes = whole(r_.require(n, "episodes", "evaluation"), "evaluation.episodes", 0, 1e9);
    const double seed = number(n, "seed", "evaluation", true);
    if (seed < 0 || seed != std::floor(seed) || seed > 9.0e15) {
      r_.fail(n["seed"], "seed must be a whole number >= 0", "evaluation.seed");
    }
    f.evaluation_seed = static_cast<std::uint64_t>(seed);
    f.evaluation_max_steps =
        whole(r_.require(n, "max_steps", "evaluation"), "evaluation.max_steps", 1, 1e9);
    e.successes = whole(r_.require(n, "successes", "evaluation"), "evaluation.successes", 0, 1e9);
    e.success_rate = number(n, "success_rate", "evaluation", true);
    e.mean_steps = number(n, "mean_steps", "evaluation", true);
    e.greedy_mean_steps = number(n, "greedy_mean_steps", "evaluation", true);
    e.step_ratio = number(n, "step_ratio", "evaluation", true);
    f.evaluation = e;
  }

  template <typename W, typename B>
  void parse_layer(const Node& layer, const std::string& path, W& weights, B& bias) {
    r_.expect_map(layer, path);
    r_.check_keys(layer, path, {"weights", "bias"});
    const Node w = r_.require(layer, "weights", path);
    const std::string wpath = YamlReader::join(path, "weights");
    if (!w.IsSequence() || static_cast<Eigen::Index>(w.size()) != weights.rows()) {
      r_.fail(w,
              "wrong shape: expected " + std::to_string(weights.rows()) + " rows of " +
                  std::to_string(weights.cols()) + " weights, got " +
                  (w.IsSequence() ? std::to_string(w.size()) + " rows"
                                  : std::string(YamlReader::kind_name(w))),
              wpath);
    }
    for (Eigen::Index i = 0; i < weights.rows(); ++i) {
      const Node row = w[static_cast<std::size_t>(i)];
      weights.row(i) = r_.vector(row, YamlReader::index(wpath, static_cast<std::size_t>(i)),
                                 static_cast<int>(weights.cols()))
                           .transpose();
    }
    bias = r_.vector(r_.require(layer, "bias", path), YamlReader::join(path, "bias"),
                     static_cast<int>(bias.size()));
  }

  void parse_layers(const Node& sizes, const Node& layers, QNetwork& net) {
    const Eigen::VectorXd s = r_.vector(sizes, "layer_sizes", -1);
    std::vector<int> got;
    for (Eigen::Index i = 0; i < s.size(); ++i) got.push_back(static_cast<int>(s[i]));
    const std::vector<int> want(kLayerSizes.begin(), kLayerSizes.end());
    bool same = got.size() == want.size();
    for (std::size_t i = 0; same && i < got.size(); ++i)
      same = s[static_cast<Eigen::Index>(i)] == want[i];
    if (!same) {
      r_.fail(sizes,
              "wrong shape: layer sizes " + layer_sizes_text(got) + ", this build's network is " +
                  layer_sizes_text(want),
              "layer_sizes");
    }
    if (!layers.IsSequence() || layers.size() != 3) {
      r_.fail(layers,
              "expected a list of 3 layers, got " +
                  (layers.IsSequence() ? std::to_string(layers.size()) + " entries"
                                       : std::string(YamlReader::kind_name(layers))),
              "layers");
    }
    parse_layer(layers[0], "layers[0]", net.W1, net.b1);
    parse_layer(layers[1], "layers[1]", net.W2, net.b2);
    parse_layer(layers[2], "layers[2]", net.W3, net.b3);
  }

  YamlReader r_;
};

bool all_finite(const QNetwork& n) {
  return n.W1.allFinite() && n.b1.allFinite() && n.W2.allFinite() && n.b2.allFinite() &&
         n.W3.allFinite() && n.b3.allFinite();
}

}  // namespace

std::string dqn_agent_file_text(const DqnAgentFile& f) {
  const DqnTrainingOptions& t = f.training;
  std::ostringstream out;
  out << "{\n";
  out << "  \"format\": " << quoted(kDqnFileFormat) << ",\n";
  out << "  \"version\": " << f.version << ",\n";
  out << "  \"command\": " << quoted(f.command) << ",\n";
  out << "  \"training\": {\n"
      << "    \"seed\": " << t.seed << ",\n"
      << "    \"episodes\": " << t.episodes << ",\n"
      << "    \"max_episode_steps\": " << t.max_episode_steps << ",\n"
      << "    \"gamma\": " << num(t.gamma) << ",\n"
      << "    \"batch_size\": " << t.batch_size << ",\n"
      << "    \"replay_capacity\": " << t.replay_capacity << ",\n"
      << "    \"warmup_transitions\": " << t.warmup_transitions << ",\n"
      << "    \"target_sync_updates\": " << t.target_sync_updates << ",\n"
      << "    \"learning_rate\": " << num(t.learning_rate) << ",\n"
      << "    \"learning_rate_final\": " << num(t.learning_rate_final) << ",\n"
      << "    \"epsilon_start\": " << num(t.epsilon_start) << ",\n"
      << "    \"epsilon_final\": " << num(t.epsilon_final) << ",\n"
      << "    \"epsilon_decay_fraction\": " << num(t.epsilon_decay_fraction) << ",\n"
      << "    \"huber_delta\": " << num(t.huber_delta) << "\n"
      << "  },\n";
  out << "  \"task\": {\n"
      << "    \"step_m\": " << num(f.task.step_m) << ",\n"
      << "    \"goal_tolerance_m\": " << num(f.task.goal_tolerance_m) << ",\n"
      << "    \"workspace_min_W\": " << list(f.task.workspace_min_W) << ",\n"
      << "    \"workspace_max_W\": " << list(f.task.workspace_max_W) << "\n"
      << "  },\n";
  out << "  \"features\": {\n"
      << "    \"delta_scale_m\": " << num(f.scaling.delta_scale_m) << ",\n"
      << "    \"inputs\": [\"(g - s) / delta_scale_m\", "
         "\"2 (s - workspace_min_W) / (workspace_max_W - workspace_min_W) - 1\"]\n"
      << "  },\n";
  out << "  \"reward\": \"-||s_next - g||^2 / step_m^2\",\n";
  out << "  \"output\": \"h(Q) per action +x -x +y -y +z -z, h(x) = sign(x) (sqrt(|x| + 1) - 1) "
         "+ 0.001 x\",\n";
  if (f.evaluation) {
    const AgentEvaluation& e = *f.evaluation;
    out << "  \"evaluation\": {\n"
        << "    \"episodes\": " << e.episodes << ",\n"
        << "    \"seed\": " << f.evaluation_seed << ",\n"
        << "    \"max_steps\": " << f.evaluation_max_steps << ",\n"
        << "    \"successes\": " << e.successes << ",\n"
        << "    \"success_rate\": " << num(e.success_rate) << ",\n"
        << "    \"mean_steps\": " << num(e.mean_steps) << ",\n"
        << "    \"greedy_mean_steps\": " << num(e.greedy_mean_steps) << ",\n"
        << "    \"step_ratio\": " << num(e.step_ratio) << "\n"
        << "  },\n";
  }
  out << "  \"layer_sizes\": [" << kLayerSizes[0] << ", " << kLayerSizes[1] << ", "
      << kLayerSizes[2] << ", " << kLayerSizes[3] << "],\n";
  out << "  \"layers\": [\n";
  write_layer(out, f.network.W1, f.network.b1, false);
  write_layer(out, f.network.W2, f.network.b2, false);
  write_layer(out, f.network.W3, f.network.b3, true);
  out << "  ]\n}\n";
  return out.str();
}

std::optional<Diagnostic> save_dqn_agent_file(const DqnAgentFile& file, const std::string& path) {
  if (!all_finite(file.network)) {
    return Diagnostic{path, 0, 0, "not written: the network has non-finite weights", ""};
  }
  const std::string text = dqn_agent_file_text(file);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Diagnostic{path, 0, 0, "cannot open for writing", ""};
  out << text;
  out.flush();
  if (!out) return Diagnostic{path, 0, 0, "cannot write", ""};
  return std::nullopt;
}

Expected<DqnAgentFile> load_dqn_agent_file(const std::string& path) {
  Expected<YAML::Node> root = load_yaml_file(path);  // JSON is YAML: file:line:col errors
  if (!root) return root.error();
  return parse_yaml(path, [&] { return Parser(path).parse(root.value()); });
}

std::optional<std::string> dqn_task_mismatch(const ReachTaskSettings& file_task,
                                             const ReachTaskSettings& task) {
  auto vec = [](const Eigen::Vector3d& v) { return list(v); };
  std::string what;
  auto add = [&](const std::string& name, const std::string& file_value,
                 const std::string& task_value) {
    what +=
        (what.empty() ? "" : ", ") + name + " " + file_value + " (the task has " + task_value + ")";
  };
  if (file_task.step_m != task.step_m) add("step_m", num(file_task.step_m), num(task.step_m));
  if (file_task.goal_tolerance_m != task.goal_tolerance_m) {
    add("goal_tolerance_m", num(file_task.goal_tolerance_m), num(task.goal_tolerance_m));
  }
  if (file_task.workspace_min_W != task.workspace_min_W) {
    add("workspace_min_W", vec(file_task.workspace_min_W), vec(task.workspace_min_W));
  }
  if (file_task.workspace_max_W != task.workspace_max_W) {
    add("workspace_max_W", vec(file_task.workspace_max_W), vec(task.workspace_max_W));
  }
  if (what.empty()) return std::nullopt;
  return "the weights were trained for another reach task: " + what +
         "; retrain with scstudio train-agent";
}

Expected<std::unique_ptr<DqnReachAgent>> DqnReachAgent::load(const std::string& path,
                                                             const ReachTask& task) {
  Expected<DqnAgentFile> f = load_dqn_agent_file(path);
  if (!f) return f.error();
  if (const auto mismatch = dqn_task_mismatch(f->task, task.settings())) {
    return Diagnostic{path, 0, 0, *mismatch, "task"};
  }
  return std::make_unique<DqnReachAgent>(f->network, f->scaling);
}

std::string shipped_dqn_agent_path() { return assets_dir() + "/agents/reach_dqn.json"; }

}  // namespace scs::arb
