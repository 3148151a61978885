#pragma once
// The participant's screen: a second top-level window for a second monitor (or full
// screen) that shows only what the participant needs: the 3-D view of the trial, the
// smart-glasses HUD where the condition uses it, the condition's instructions in large
// type, "please wait" between trials, and the questionnaires (QuestionnaireForm) where the
// protocol puts them. Nothing of the experimenter's console is in it: no menus, no
// buttons but the questionnaire's, no shortcuts (tests walk its widget tree).
//
// It draws the session's runner from a display timer of its own, as the main window does,
// and feeds the keys pressed on it to the keyboard the session's input reads, so the
// participant drives from this window while the experimenter works in the other.
#include <QWidget>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "core/session/session.h"
#include "core/study/live_trial.h"
#include "core/study/protocol.h"
#include "render/frame_state.h"
#include "ui/camera_controller.h"
#include "ui/gui_main.h"

class QLabel;
class QStackedLayout;
class QTimer;
class QVBoxLayout;

namespace scs {
class KeyboardState;
}  // namespace scs

namespace scs::ui {

class QuestionnaireForm;
class SmartGlassesPanel;
class Viewport;

class ParticipantWindow : public QWidget {
  Q_OBJECT

 public:
  static constexpr int kDisplayIntervalMs = 16;
  // `session` and `keyboard` outlive the window.
  ParticipantWindow(Session& session, std::shared_ptr<KeyboardState> keyboard,
                    GuiOptions::ViewportKind viewport = GuiOptions::ViewportKind::kAuto,
                    QWidget* parent = nullptr);
  ~ParticipantWindow() override;

  // Before a condition: its instructions, large, alone.
  void show_instructions(const QString& text);
  // A trial runs: the view (and the HUD if `hud`), the instructions above it, smaller.
  void show_trial(const QString& instructions, bool hud);
  // Between trials: "Please wait".
  void show_wait();
  // The end of the session.
  void show_thanks();
  // A questionnaire on its own page; the form is the window's until the next page.
  QuestionnaireForm* show_questionnaire(const study::Questionnaire& q);
  // The running trial (null: none): the view draws its template's cues, and the HUD (where
  // show_trial() turned it on) what the trial's controller shows the participant — the
  // DoF modes and the suggestion, or the reach goal — each display tick.
  void set_trial(std::shared_ptr<const study::LiveTrial> trial) { trial_ = std::move(trial); }
  [[nodiscard]] const SmartGlassesPanel& hud() const { return *hud_; }
  [[nodiscard]] bool hud_shown() const { return hud_shown_; }
  void set_full_screen(bool on);

  [[nodiscard]] QString page() const;  // "instructions", "trial", "wait", "questionnaire", "thanks"
  [[nodiscard]] QString message_text() const;
  [[nodiscard]] QWidget* view_widget() const;
  // The frames the view presented per second (the console shows it to the experimenter).
  [[nodiscard]] double view_fps() const;
  [[nodiscard]] QuestionnaireForm* form() const { return form_; }

 public Q_SLOTS:
  void display_tick();

 private:
  void show_message(const QString& page, const QString& text);
  // The HUD from the trial's status; the DoF arrows for the view (none without a HUD).
  std::vector<OverlayShape> refresh_hud();

  Session& session_;
  std::shared_ptr<KeyboardState> keyboard_;
  std::shared_ptr<const study::LiveTrial> trial_;
  bool hud_shown_ = false;
  QStackedLayout* pages_ = nullptr;
  QWidget* questionnaire_scroll_ = nullptr;
  QLabel* message_ = nullptr;
  QLabel* trial_instructions_ = nullptr;
  QWidget* trial_page_ = nullptr;
  QWidget* questionnaire_page_ = nullptr;
  QVBoxLayout* questionnaire_layout_ = nullptr;
  QuestionnaireForm* form_ = nullptr;
  SmartGlassesPanel* hud_ = nullptr;
  Viewport* viewport_ = nullptr;
  CameraController camera_;
  QString page_;
  QTimer* display_timer_ = nullptr;
  std::shared_ptr<const SimSnapshot> shown_snapshot_;
  std::optional<render::FrameState> frame_;  // what the view shows
  const Robot* shown_robot_ = nullptr;
  const Scene* shown_scene_ = nullptr;
  std::uint64_t shown_camera_revision_ = ~0ull;
};

}  // namespace scs::ui
