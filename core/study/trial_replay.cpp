#include "core/study/trial_replay.h"

#include <sqlite3.h>

#include <filesystem>

#include "core/adaptive_dof/adaptive_dof_controller.h"
#include "core/arbitration/arbitration_controller.h"
#include "core/control/teleop.h"
#include "core/sct/sct_controller.h"
#include "core/study/condition_trial.h"
#include "core/study/protocol.h"
#include "core/study/study_log_schema.h"
#include "core/study/trial_recording.h"

namespace scs::study {
namespace {

// A read-only query's rows, every column as text.
class ReadOnlyDb {
 public:
  explicit ReadOnlyDb(const std::string& path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      sqlite3_close(db_);
      db_ = nullptr;
    }
  }
  ~ReadOnlyDb() { sqlite3_close(db_); }
  ReadOnlyDb(const ReadOnlyDb&) = delete;
  ReadOnlyDb& operator=(const ReadOnlyDb&) = delete;
  [[nodiscard]] std::vector<std::vector<std::string>> rows(const std::string& sql,
                                                           const std::string& arg = "") const {
    return text_rows(db_, sql, arg);
  }

 private:
  sqlite3* db_ = nullptr;
};

Diagnostic unknown_event(const std::string& event, std::int64_t tick) {
  return Diagnostic{
      "", 0, 0, "input recording: unknown event '" + event + "' at tick " + std::to_string(tick),
      "event"};
}

// Each replay runs the trial's own set-up (TrialResources::trial_session, with the
// recording's seed) and feeds the recorded input where the scripted user gave its own.
Expected<std::string> replay_dof(const CommandRecording& rec, Session& session) {
  ControlLoop& loop = *session.loop();
  AdaptiveDofController& controller = *session.trial().dof;
  CommandPlayback play(rec);
  std::vector<std::string> events;
  bool settling = false;
  std::int64_t user_tick = 0;  // the controller's ticks: the settling is not one of them
  for (std::int64_t tick = 0; tick < rec.end_tick; ++tick) {
    const CommandSample* s = play.at(tick, events);
    for (const std::string& e : events) {
      if (e == "reset_arm") {
        session.put_arm_home();
      } else if (e == "settle") {
        settling = true;
      } else {
        return unknown_event(e, tick);
      }
    }
    Command cmd;
    if (!settling) {
      if (s != nullptr) controller.set_command_override(dof_command(*s));
      cmd = controller.next_command(user_tick++, loop.sim().time_s(), loop);
    }
    (void)session.tick_with(cmd);
  }
  return final_state_json(loop);
}

Expected<std::string> replay_arbitration(const CommandRecording& rec, Session& session) {
  CommandPlayback play(rec);
  std::vector<std::string> events;
  for (std::int64_t tick = 0; tick < rec.end_tick; ++tick) {
    const CommandSample* s = play.at(tick, events);
    for (const std::string& e : events) {
      if (e != "next_goal") return unknown_event(e, tick);
      session.reset();  // the next goal's controller on a fresh scene
      if (!session.trial().arbitration) {
        return unknown_event("next_goal (after the last goal)", tick);
      }
    }
    // Each goal's ticks count from 0 on its own loop.
    InputCommand input;
    if (s != nullptr) {
      input = arbitration_input(*s, session.ticks());
    } else {
      input.tick = session.ticks();
    }
    (void)session.tick_with(session.trial().arbitration->next_command(input, *session.loop()));
  }
  return final_state_json(*session.loop());
}

Expected<std::string> replay_direct(const CommandRecording& rec, Session& session) {
  CommandPlayback play(rec);
  std::vector<std::string> events;
  for (std::int64_t tick = 0; tick < rec.end_tick; ++tick) {
    const CommandSample* s = play.at(tick, events);
    for (const std::string& e : events) {
      if (e != "next_goal") return unknown_event(e, tick);
      session.reset();  // the next goal on a fresh scene
    }
    InputCommand input;
    if (s != nullptr) input = direct_input(*s, session.ticks());
    const ControlLoop& loop = *session.loop();
    (void)session.tick_with(teleop_command(input, TeleopOptions{}, loop.target_pose()));
  }
  return final_state_json(*session.loop());
}

Expected<std::string> replay_template(const CommandRecording& rec, Session& session) {
  CommandPlayback play(rec);
  std::vector<std::string> events;
  TemplateInputApplier input;  // as the live trial applied its person's input
  for (std::int64_t tick = 0; tick < rec.end_tick; ++tick) {
    const CommandSample* s = play.at(tick, events);
    for (const std::string& e : events) {
      if (e == "template") {
        Expected<bool> started = session.next_template();
        if (!started) return started.error();
        if (!*started) return unknown_event("template (after the last one)", tick);
        input.reset();
      } else if (session.trial().sct == nullptr || !input.apply_event(*session.trial().sct, e)) {
        return unknown_event(e, tick);
      }
    }
    SctController* sct = session.trial().sct.get();
    if (sct == nullptr) return unknown_event("(no template started)", tick);
    input.apply(*sct, s);
    const ControlLoop& loop = *session.loop();
    (void)session.tick_with(sct->next_command(tick, loop.sim().time_s(), loop));
  }
  return final_state_json(*session.loop());
}

}  // namespace

Expected<std::string> replay_recording(const Condition& c, const CommandRecording& recording,
                                       TrialResources& resources) {
  const CommandRecordingHeader want = recording_header(c, 0);
  const CommandRecordingHeader& got = recording.header;
  // A template recording from before the gripper buttons has none: never held.
  const bool buttons_fit = got.buttons == want.buttons ||
                           (c.control.scheme == ControlScheme::kTemplate && got.buttons.empty());
  if (got.command != want.command || got.axes != want.axes || !buttons_fit ||
      got.dt_s != want.dt_s) {
    return Diagnostic{"", 0, 0,
                      "input recording: a '" + got.command +
                          "' recording does not fit condition '" + c.id + "' (" +
                          scheme_name(c.control.scheme) + ", '" + want.command + "' commands)",
                      "command"};
  }
  Expected<std::unique_ptr<Session>> session =
      resources.trial_session(c, static_cast<std::uint64_t>(recording.header.seed));
  if (!session) return session.error();
  switch (c.control.scheme) {
    case ControlScheme::kClassicModes:
    case ControlScheme::kAdaptiveDof:
      return replay_dof(recording, **session);
    case ControlScheme::kArbitration:
      return replay_arbitration(recording, **session);
    case ControlScheme::kTemplate:
      return replay_template(recording, **session);
    case ControlScheme::kDirect:
      return replay_direct(recording, **session);
  }
  return Diagnostic{"", 0, 0, "condition '" + c.id + "': no replay for its scheme", "command"};
}

Expected<ReplayResult> replay_trial(const std::string& db_path, const std::string& participant_id,
                                    int n) {
  const auto fail = [&](const std::string& m) { return Diagnostic{db_path, 0, 0, m, ""}; };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(db_path, ec)) return fail("no such study database");
  const ReadOnlyDb db(db_path);
  const auto yaml = db.rows("SELECT value FROM study WHERE key = 'protocol_yaml'");
  if (yaml.empty()) return fail("not a study database");
  Expected<Protocol> protocol = load_protocol_string(yaml[0][0], db_path + " (its protocol)");
  if (!protocol) return protocol.error();
  const auto session =
      db.rows("SELECT MAX(session_id) FROM sessions WHERE participant_id = ?", participant_id);
  if (session.empty() || session[0][0].empty()) {
    return fail("participant '" + participant_id + "' has no session in this study");
  }
  const auto trials = db.rows(
      "SELECT trial_id, condition_id, condition_position, trial_index, practice, "
      "final_state_json, input_recording FROM trials WHERE status = 'completed' AND session_id = " +
      session[0][0] + " ORDER BY condition_position, trial_index");
  if (n < 1 || n > static_cast<int>(trials.size())) {
    return fail("participant '" + participant_id + "' has " + std::to_string(trials.size()) +
                " completed trials; --trial must be 1.." + std::to_string(trials.size()));
  }
  const std::vector<std::string>& t = trials[static_cast<std::size_t>(n - 1)];
  ReplayResult r;
  r.trial_id = std::stoll(t[0]);
  r.key = {t[1], std::stoi(t[2]), std::stoi(t[3]), t[4] == "1"};
  r.logged_final_state = t[5];
  const auto who =
      db.rows("SELECT detail FROM events WHERE kind = 'synthetic_user' AND trial_id = " + t[0]);
  if (!who.empty()) r.user = who[0][0].substr(0, who[0][0].find(' '));
  const std::string which = "trial " + std::to_string(n) + " (" + r.key.condition_id +
                            (r.key.practice ? " practice trial " : " trial ") +
                            std::to_string(r.key.trial_index) + ")";
  if (const Condition* c = protocol->condition(r.key.condition_id);
      c != nullptr && c->task.kind == TaskKind::kSctTrial) {
    return fail(which +
                " is an sct_trial run: the automaton drove it from the start, there is no "
                "input to replay; `scstudio trials --first <seed - 1> --trials 1` runs it again");
  }
  if (t[6].empty()) {
    return fail(which +
                " has no input recording (it was logged before the study log stored them), so "
                "it cannot be replayed");
  }
  r.recording_bytes = t[6].size();
  Expected<CommandRecording> recording =
      parse_command_recording(t[6], db_path + ": " + which + "'s input recording");
  if (!recording) return recording.error();
  r.seed = static_cast<std::uint64_t>(recording->header.seed);
  r.recorded_ticks = recording->end_tick;
  const Condition* c = protocol->condition(r.key.condition_id);
  if (c == nullptr) return fail(which + ": no condition '" + r.key.condition_id + "'");
  TrialResources resources;
  Expected<std::string> replayed = replay_recording(*c, *recording, resources);
  if (!replayed) {
    Diagnostic d = replayed.error();
    if (d.file.empty()) d.file = db_path + ": " + which;
    return d;
  }
  r.replayed_final_state = *replayed;
  return r;
}

}  // namespace scs::study
