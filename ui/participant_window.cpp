#include "ui/participant_window.h"

#include <QGuiApplication>
#include <QLabel>
#include <QScrollArea>
#include <QStackedLayout>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>

#include "core/sct/template_command_source.h"
#include "render/hud_overlay.h"
#include "ui/keyboard_input.h"
#include "ui/questionnaire_form.h"
#include "ui/sim_frame.h"
#include "ui/smart_glasses_panel.h"
#include "ui/viewport_placeholder.h"
#include "ui/viewport_widget.h"

namespace scs::ui {
namespace {

bool platform_lacks_opengl() {
  const QString platform = QGuiApplication::platformName();
  return platform == QLatin1String("offscreen") || platform == QLatin1String("minimal");
}

// Large type for what the participant reads from a distance.
QLabel* large_label(QWidget* parent, int point_size, const char* name) {
  auto* label = new QLabel(parent);
  label->setObjectName(QString::fromLatin1(name));
  label->setWordWrap(true);
  label->setAlignment(Qt::AlignCenter);
  QFont font = label->font();
  font.setPointSize(point_size);
  label->setFont(font);
  label->setTextInteractionFlags(Qt::NoTextInteraction);
  return label;
}

}  // namespace

ParticipantWindow::ParticipantWindow(Session& session, std::shared_ptr<KeyboardState> keyboard,
                                     GuiOptions::ViewportKind viewport, QWidget* parent)
    : QWidget(parent, Qt::Window), session_(session), keyboard_(std::move(keyboard)) {
  setObjectName(QStringLiteral("participant_window"));
  setWindowTitle(tr("Shared Control Studio — Participant"));
  resize(1280, 720);
  // One page at a time: the trial's view, a message (instructions, "Please wait", the
  // thanks) or a questionnaire. Never one over the other: the 3-D view is a native window
  // (ui/viewport_widget.h), which X11 stacks above every non-native sibling, so a label
  // laid over it is never seen. Off its page the view is hidden and draws nothing.
  pages_ = new QStackedLayout(this);
  pages_->setContentsMargins(0, 0, 0, 0);
  trial_page_ = new QWidget(this);
  trial_page_->setObjectName(QStringLiteral("participant.trial"));
  auto* trial_layout = new QVBoxLayout(trial_page_);
  trial_instructions_ = large_label(trial_page_, 18, "participant.instructions");
  trial_layout->addWidget(trial_instructions_);
  const bool use_gl = viewport == GuiOptions::ViewportKind::kOpenGl ||
                      (viewport == GuiOptions::ViewportKind::kAuto && !platform_lacks_opengl());
  if (use_gl) {
    viewport_ = new ViewportWidget(trial_page_);
  } else {
    viewport_ = new ViewportPlaceholder(trial_page_);
  }
  viewport_->widget()->setObjectName(QStringLiteral("participant.view"));
  viewport_->widget()->setFocusPolicy(Qt::StrongFocus);
  trial_layout->addWidget(viewport_->widget(), 1);
  hud_ = new SmartGlassesPanel(trial_page_);
  hud_->setMinimumHeight(160);
  hud_->hide();
  trial_layout->addWidget(hud_);
  pages_->addWidget(trial_page_);

  message_ = large_label(this, 28, "participant.message");
  message_->setMargin(48);
  pages_->addWidget(message_);

  auto* scroll = new QScrollArea(this);
  scroll->setObjectName(QStringLiteral("participant.questionnaire"));
  scroll->setWidgetResizable(true);
  questionnaire_page_ = new QWidget(scroll);
  questionnaire_layout_ = new QVBoxLayout(questionnaire_page_);
  scroll->setWidget(questionnaire_page_);
  pages_->addWidget(scroll);
  questionnaire_scroll_ = scroll;

  // The participant's keys drive the robot from this window too.
  new KeyboardInput(keyboard_, this, viewport_->widget());
  display_timer_ = new QTimer(this);
  display_timer_->setInterval(kDisplayIntervalMs);
  connect(display_timer_, &QTimer::timeout, this, &ParticipantWindow::display_tick);
  display_timer_->start();
  show_wait();
}

ParticipantWindow::~ParticipantWindow() = default;

void ParticipantWindow::show_message(const QString& page, const QString& text) {
  page_ = page;
  hud_shown_ = false;
  hud_->set_state(render::HudState{});  // nothing of the trial stays on the glasses
  message_->setText(text);
  pages_->setCurrentWidget(message_);
}

void ParticipantWindow::show_instructions(const QString& text) {
  show_message(QStringLiteral("instructions"), text);
}

void ParticipantWindow::show_trial(const QString& instructions, bool hud) {
  page_ = QStringLiteral("trial");
  trial_instructions_->setText(instructions);
  trial_instructions_->setVisible(!instructions.isEmpty());
  hud_shown_ = hud;
  hud_->set_state(render::HudState{});  // nothing of the last trial's
  hud_->setVisible(hud);
  pages_->setCurrentWidget(trial_page_);
  viewport_->widget()->setFocus(Qt::OtherFocusReason);
  display_tick();
}

void ParticipantWindow::show_wait() { show_message(QStringLiteral("wait"), tr("Please wait")); }

void ParticipantWindow::show_thanks() {
  show_message(QStringLiteral("thanks"), tr("Thank you! The session is over."));
}

QuestionnaireForm* ParticipantWindow::show_questionnaire(const study::Questionnaire& q) {
  if (form_ != nullptr) form_->deleteLater();
  form_ = new QuestionnaireForm(q, questionnaire_page_);
  questionnaire_layout_->addWidget(form_);
  form_->show();  // at once: the window is visible, so a child added to it waits for a show
  page_ = QStringLiteral("questionnaire");
  pages_->setCurrentWidget(questionnaire_scroll_);
  return form_;
}

void ParticipantWindow::set_full_screen(bool on) {
  if (on) {
    showFullScreen();
  } else {
    showNormal();
  }
}

QString ParticipantWindow::page() const { return page_; }
QString ParticipantWindow::message_text() const { return message_->text(); }
QWidget* ParticipantWindow::view_widget() const { return viewport_->widget(); }
double ParticipantWindow::view_fps() const { return viewport_->fps(); }

std::vector<OverlayShape> ParticipantWindow::refresh_hud() {
  if (!hud_shown_) return {};
  render::HudState state;
  std::vector<OverlayShape> arrows;
  if (trial_) {
    const study::LiveTrialHud h = trial_->status().hud;
    // The Control Modes dock's HUD and 3-D arrows, from the same status.
    if (h.dof) {
      state = render::hud_state(*h.dof);
      arrows = h.dof->arrows;
    } else if (h.reach_goal) {
      state = render::reach_hud_state(h.reach_goal->goal, h.reach_goal->rgba, h.gripper_opening,
                                      h.holding);
    }
  }
  hud_->set_state(state);
  return arrows;
}

void ParticipantWindow::display_tick() {
  if (page_ != QLatin1String("trial") || !isVisible()) return;
  RealtimeRunner* runner = session_.runner();
  const Robot* robot = session_.robot();
  if (runner == nullptr || robot == nullptr) return;
  if (robot != shown_robot_ || session_.scene() != shown_scene_) {
    shown_robot_ = robot;
    shown_scene_ = session_.scene();
    viewport_->set_content(&robot->model, robot->tcp_link, shown_scene_);
    // The robot at home, from the front, a little above: what the participant faces.
    const std::shared_ptr<const SimSnapshot> s = runner->snapshot();
    Eigen::Vector3d focus(0.4, 0.0, 0.3);
    if (!s->X_WL.empty()) focus = s->sample.X_WT.translation();
    camera_.set_home(focus, 1.6);
    camera_.apply_preset(render::CameraPreset::kIso);
    shown_snapshot_.reset();
    frame_.reset();
  }
  std::shared_ptr<const SimSnapshot> snapshot = runner->snapshot();
  std::vector<OverlayShape> arrows = refresh_hud();
  if (snapshot == shown_snapshot_ && camera_.revision() == shown_camera_revision_) return;
  render::FrameState frame = frame_from_snapshot(*snapshot);
  frame.dof_arrows = std::move(arrows);
  if (trial_) {
    if (const std::shared_ptr<TemplateCommandSource> t = trial_->stage()) {
      add_task_overlay(t->status(), &frame);
    }
  }
  shown_snapshot_ = std::move(snapshot);
  // A still robot in a still scene draws the same picture: no frame for it (as in the
  // main window), so a participant who waits costs the machine nothing.
  if (frame_ && same_picture(frame, *frame_) && camera_.revision() == shown_camera_revision_) {
    return;
  }
  shown_camera_revision_ = camera_.revision();
  frame_ = frame;
  viewport_->show_frame(frame, camera_.camera(), render::VisualAids{});
}

}  // namespace scs::ui
