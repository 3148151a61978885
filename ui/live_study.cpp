#include "ui/live_study.h"

#include <QMetaObject>
#include <QPointer>
#include <chrono>
#include <future>
#include <nlohmann/json.hpp>

#include "core/study/study_log.h"
#include "ui/participant_window.h"
#include "ui/questionnaire_form.h"

namespace scs::ui {
namespace {

QString qstr(const std::string& s) { return QString::fromStdString(s); }

// "success in 14.2 s" or "time limit in grasp/approach after 60.0 s", then the metrics.
QString summary(const study::TrialOutcome& out, bool stopped) {
  QString text =
      stopped ? LiveStudy::tr("aborted after %1 s").arg(out.duration_s, 0, 'f', 1)
      : out.success
          ? LiveStudy::tr("success in %1 s").arg(out.duration_s, 0, 'f', 1)
          : LiveStudy::tr("%1 after %2 s").arg(qstr(out.failure)).arg(out.duration_s, 0, 'f', 1);
  const nlohmann::json m = nlohmann::json::parse(out.metrics_json, nullptr, false);
  if (m.is_object()) {
    for (const auto& [key, value] : m.items()) {
      if (value.is_number_float()) {
        text += QStringLiteral("\n%1: %2").arg(qstr(key)).arg(value.get<double>(), 0, 'g', 4);
      } else {
        text += QStringLiteral("\n%1: %2").arg(qstr(key), qstr(value.dump()));
      }
    }
  }
  return text;
}

}  // namespace

LiveStudy::LiveStudy(Session& session, study::Protocol protocol, std::string db_path,
                     ParticipantWindow* participant, QObject* parent)
    : QObject(parent),
      session_(session),
      protocol_(std::move(protocol)),
      db_path_(std::move(db_path)),
      participant_(participant) {}

LiveStudy::~LiveStudy() {
  cancelled_.store(true);
  {
    const std::lock_guard lock(trial_mutex_);
    if (trial_) trial_->cancel("the study window was closed during the trial");
  }
  // Whatever the engine waits for ends now: the start, a pause.
  control_.start();
  control_.resume();
  if (thread_.joinable()) thread_.join();
}

Expected<void> LiveStudy::start(const Start& start) {
  if (thread_.joinable()) return Diagnostic{db_path_, 0, 0, "a session is running already", ""};
  Expected<std::unique_ptr<study::StudyLog>> log =
      study::StudyLog::open(db_path_, protocol_.id, protocol_.text);
  if (!log) return log.error();
  running_.store(true);
  thread_ = std::thread(
      [this, start, log = std::shared_ptr<study::StudyLog>(std::move(log.value()))]() mutable {
        study::SessionOptions o;
        o.participant_id = start.participant_id;
        o.group = start.group;
        o.seed = start.seed;
        o.resume = start.resume;
        o.control = &control_;
        o.driver = this;
        o.info.app_version = SCS_VERSION;
        if (!start.notes.empty()) control_.note(start.notes);  // goes in with the session
        const Expected<study::SessionReport> r = study::run_session(protocol_, *log, o);
        // Cancelled by a quit: left resumable, as after a crash (the cut trial runs again).
        if (!r && cancelled_.load()) {
          (void)log->interrupt_session(start.participant_id, cut_trial_.load());
        }
        log.reset();  // written and closed before anyone is told
        const bool ok = r.ok();
        const QString message = ok ? tr("Session of %1 finished: %2 trials")
                                         .arg(qstr(start.participant_id))
                                         .arg(r->trials.size())
                                   : qstr(r.error().str());
        running_.store(false);
        if (cancelled_.load()) return;
        QMetaObject::invokeMethod(
            this,
            [this, ok, message] {
              if (thread_.joinable()) thread_.join();
              if (participant_ != nullptr) participant_->show_thanks();
              // The session's own scheme drives again.
              if (session_.runner() != nullptr) {
                session_.runner()->set_command_source(session_.command_source());
              }
              Q_EMIT finished(ok, message);
            },
            Qt::QueuedConnection);
      });
  return {};
}

std::shared_ptr<study::LiveTrial> LiveStudy::trial() const {
  const std::lock_guard lock(trial_mutex_);
  return trial_;
}

template <typename T>
std::optional<T> LiveStudy::on_gui(std::function<T()> f) {
  auto promise = std::make_shared<std::promise<T>>();
  std::future<T> future = promise->get_future();
  QMetaObject::invokeMethod(
      this, [promise, f = std::move(f)] { promise->set_value(f()); }, Qt::QueuedConnection);
  while (future.wait_for(std::chrono::milliseconds(20)) != std::future_status::ready) {
    if (cancelled_.load()) return std::nullopt;
  }
  return future.get();
}

void LiveStudy::condition_starts(const study::Condition& c, const study::TrialKey& first) {
  (void)on_gui<bool>([this, &c, first] {
    progress_.condition_id = qstr(c.id);
    progress_.condition = first.condition_position;
    waiting_for_start_.store(true);
    if (participant_ != nullptr) {
      participant_->show_instructions(c.instructions.empty() ? tr("Get ready.")
                                                             : qstr(c.instructions));
    }
    Q_EMIT condition_started(qstr(c.id), qstr(c.instructions));
    return true;
  });
}

Expected<std::shared_ptr<study::LiveTrial>> LiveStudy::stage(const study::Condition& c,
                                                             const study::TrialKey& key,
                                                             std::uint64_t seed,
                                                             study::TrialSink& sink) {
  waiting_for_start_.store(false);
  // The scene first, so the robot's runner is built once, in its scene; what the session
  // shows already stays (the condition names a shipped scene and a robot id).
  const std::string scene_file = "/" + c.scene + ".yaml";
  const std::string& shown_scene = session_.scene_source();
  if (session_.scene() == nullptr || shown_scene.size() < scene_file.size() ||
      shown_scene.compare(shown_scene.size() - scene_file.size(), scene_file.size(), scene_file) !=
          0) {
    if (auto r = session_.load_scene(c.scene); !r) return r.error();
  }
  if (session_.robot() == nullptr || session_.robot()->spec.id != c.robot) {
    if (auto r = session_.load_robot(c.robot); !r) return r.error();
  }
  // The trial starts on a fresh loop (robot at home, the scene as its file puts it): the
  // runner's reset, which publishes a snapshot of a new generation before its first tick.
  RealtimeRunner* runner = session_.runner();
  const std::uint64_t generation = runner->snapshot()->loop_generation;
  std::shared_ptr<const arb::ReachAgent> agent;
  if (c.task.kind == study::TaskKind::kReachGrasp) {
    // a_R as a headless trial and its replay have it.
    Expected<std::shared_ptr<const arb::ReachAgent>> a = resources_.reach_agent();
    if (!a) return a.error();
    agent = *a;
  }
  study::LiveTrialHooks hooks;
  hooks.ready = [runner, generation] { return runner->snapshot()->loop_generation > generation; };
  hooks.fresh_scene = [runner] { runner->reset(); };  // the next reach goal's scene
  Expected<std::shared_ptr<study::LiveTrial>> trial = study::make_live_trial(
      c, seed, sink, session_.input(), std::move(hooks), db_path_ + " (its protocol)", agent);
  if (!trial) return trial.error();
  session_.set_paused(false);
  runner->set_command_source(*trial);
  runner->reset(study::trial_loop_options(c, seed));  // the IK seeded as the headless trial's
  {
    const std::lock_guard lock(trial_mutex_);
    trial_ = *trial;
  }
  const std::vector<int> order = study::participant_conditions(protocol_, 1);
  progress_.condition_id = qstr(c.id);
  progress_.condition = key.condition_position;
  progress_.conditions = static_cast<int>(order.size());
  progress_.trial = key.trial_index;
  progress_.trials = protocol_.practice_trials + protocol_.trials_per_condition;
  progress_.practice = key.practice;
  progress_.time_limit_s = c.task.time_limit_s;
  if (participant_ != nullptr) {
    participant_->set_trial(*trial);
    participant_->show_trial(qstr(c.instructions), c.control.hud);
  }
  Q_EMIT trial_started();
  return trial;
}

Expected<study::TrialOutcome> LiveStudy::run_trial(const study::Condition& c,
                                                   const study::TrialKey& key, std::uint64_t seed,
                                                   study::TrialSink& sink) {
  using Staged = Expected<std::shared_ptr<study::LiveTrial>>;
  std::optional<Staged> staged = on_gui<Staged>([&] { return stage(c, key, seed, sink); });
  if (!staged) {
    cut_trial_.store(true);
    return Diagnostic{db_path_, 0, 0, "the study window was closed", ""};
  }
  if (!*staged) return staged->error();
  const std::shared_ptr<study::LiveTrial> trial = **staged;
  if (cancelled_.load()) trial->cancel("the study window was closed");
  Expected<study::TrialOutcome> out = trial->wait();
  if (!out) {
    cut_trial_.store(cancelled_.load());
    out = Diagnostic{db_path_, 0, 0, out.error().message, ""};  // cancelled
  }
  {
    const std::lock_guard lock(trial_mutex_);
    trial_.reset();
  }
  if (out) {
    const QString text = summary(*out, sink.stop_requested());
    (void)on_gui<bool>([this, text] {
      if (participant_ != nullptr) {
        participant_->set_trial(nullptr);
        participant_->show_wait();
      }
      Q_EMIT trial_ended(text);
      return true;
    });
  }
  return out;
}

std::optional<std::map<std::string, std::string>> LiveStudy::answers(
    const std::string& where, const study::Questionnaire& q) {
  auto given = std::make_shared<std::promise<std::map<std::string, std::string>>>();
  std::future<std::map<std::string, std::string>> future = given->get_future();
  const bool shown = on_gui<bool>([this, &q, where, given] {
                       if (participant_ == nullptr) {
                         given->set_value({});
                         return true;
                       }
                       QuestionnaireForm* form = participant_->show_questionnaire(q);
                       auto done = std::make_shared<bool>(false);
                       connect(form, &QuestionnaireForm::submitted, this, [form, given, done] {
                         if (*done || !form->complete()) return;
                         *done = true;
                         given->set_value(form->answers());
                       });
                       Q_EMIT questionnaire_shown(qstr(where), qstr(q.id));
                       return true;
                     }).value_or(false);
  if (!shown) return std::nullopt;
  while (future.wait_for(std::chrono::milliseconds(20)) != std::future_status::ready) {
    if (cancelled_.load()) return std::nullopt;
  }
  std::map<std::string, std::string> out = future.get();
  (void)on_gui<bool>([this] {
    if (participant_ != nullptr) participant_->show_wait();
    return true;
  });
  return out;
}

}  // namespace scs::ui
