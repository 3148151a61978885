#include "ui/arbitration_dock.h"

#include <QColor>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QPixmap>
#include <QSignalBlocker>
#include <QStringList>
#include <QTableWidgetItem>
#include <QTimer>
#include <QVBoxLayout>
#include <utility>

#include "core/input/bindings.h"

namespace scs::ui {

namespace {

constexpr int kSwatchPx = 18;

QString qstr(const std::string& s) { return QString::fromStdString(s); }

QString action_text(DiscreteAction a) { return QString::fromLatin1(discrete_action_name(a)); }

QString method_label(arb::ArbitrationMethod m) {
  return QString::fromUtf8(arb::arbitration_method_label(m));
}

QString percent(double fraction) { return QString::number(100.0 * fraction, 'f', 0); }

QPixmap swatch(const QColor& colour) {
  QPixmap pixmap(kSwatchPx, kSwatchPx);
  pixmap.fill(colour);
  return pixmap;
}

}  // namespace

QString ArbitrationDock::goal_text(const std::string& goal) {
  QString text = qstr(goal);
  text.replace(QLatin1Char('_'), QLatin1Char(' '));
  if (!text.isEmpty()) text[0] = text[0].toUpper();
  return text;
}

ArbitrationDock::ArbitrationDock(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("arbitration.dock"));
  auto* layout = new QVBoxLayout(this);

  auto* form = new QFormLayout;
  method_ = new QComboBox(this);
  method_->setObjectName(QStringLiteral("arbitration.method"));
  for (int i = 0; i < arb::kArbitrationMethodCount; ++i) {
    method_->addItem(method_label(static_cast<arb::ArbitrationMethod>(i)), i);
  }
  method_->setCurrentIndex(static_cast<int>(arb::ArbitrationMethod::kAdaptive));
  method_->setToolTip(
      tr("How the user's action a_H and the agent's a_R are blended, a_E = β a_H + (1 − β) a_R: "
         "direct (β = 1), simulated annealing only (β = α), discretized (β = 1 if a_H passes "
         "the settings' rule, else 0), adaptive (β = (α + e_x) / 2). Takes effect at the next "
         "step."));
  form->addRow(tr("Method"), method_);
  layout->addLayout(form);

  run_ = new QPushButton(tr("Drive with arbitration (F10)"), this);
  run_->setObjectName(QStringLiteral("arbitration.run"));
  run_->setCheckable(true);
  run_->setToolTip(
      tr("The reach-and-grasp task: W/S, A/D, R/F move the hand one step along ±x, ±y, ±z, "
         "blended with the agent's action; C grasps the goal, O lets go and the scene resets "
         "for the next one. Simulation > Reset starts the current trial again."));
  layout->addWidget(run_);

  message_ = new QLabel(this);
  message_->setObjectName(QStringLiteral("arbitration.message"));
  message_->setWordWrap(true);
  layout->addWidget(message_);

  auto* goal_row = new QHBoxLayout;
  swatch_ = new QLabel(this);
  swatch_->setObjectName(QStringLiteral("arbitration.goal_swatch"));
  swatch_->setFixedSize(kSwatchPx, kSwatchPx);
  goal_row->addWidget(swatch_);
  goal_ = new QLabel(this);
  goal_->setObjectName(QStringLiteral("arbitration.goal"));
  goal_->setWordWrap(true);
  goal_row->addWidget(goal_, 1);
  layout->addLayout(goal_row);

  order_ = new QLabel(this);
  order_->setObjectName(QStringLiteral("arbitration.order"));
  order_->setWordWrap(true);
  layout->addWidget(order_);
  agent_ = new QLabel(this);
  agent_->setObjectName(QStringLiteral("arbitration.agent"));
  layout->addWidget(agent_);
  variant_ = new QLabel(this);
  variant_->setObjectName(QStringLiteral("arbitration.variant"));
  variant_->setWordWrap(true);
  variant_->setToolTip(
      tr("From the arbitration settings (assets/settings/arbitration.yaml): Algorithm 2 as we "
         "read it (symmetric proposal, α in [0, 1]) or as printed (α only grows, β clipped), "
         "and when the discretized baseline leaves the user in control (a_H the optimal action "
         "of the six, or a_H reduces the distance)."));
  layout->addWidget(variant_);
  values_ = new QLabel(this);
  values_->setObjectName(QStringLiteral("arbitration.values"));
  values_->setWordWrap(true);
  values_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(values_);
  intervention_ = new QLabel(this);
  intervention_->setObjectName(QStringLiteral("arbitration.intervention"));
  intervention_->setWordWrap(true);
  intervention_->setToolTip(
      tr("Intervention (Fig. 7), two ways: robot authority, the mean of 1 − β over the steps "
         "(the amount of assistance), and the intervention share, the steps with β ≠ 1 (any "
         "assistance at all)."));
  layout->addWidget(intervention_);

  plot_ = new ArbitrationPlot(this);
  layout->addWidget(plot_, 2);

  trials_ = new QTableWidget(0, kTrialColumnCount, this);
  trials_->setObjectName(QStringLiteral("arbitration.trials"));
  trials_->setHorizontalHeaderLabels(
      {tr("Goal"), tr("Method"), tr("Time s"), tr("Steps"), tr("Robot %"), tr("β≠1 %")});
  trials_->horizontalHeaderItem(kRobotAuthorityColumn)
      ->setToolTip(tr("Robot authority: the mean of 1 − β over the trial's steps, the amount "
                      "of assistance"));
  trials_->horizontalHeaderItem(kInterventionShareColumn)
      ->setToolTip(tr("Intervention share: the steps with β ≠ 1 (the agent's action in the "
                      "blend at all)"));
  trials_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  trials_->setSelectionBehavior(QAbstractItemView::SelectRows);
  trials_->verticalHeader()->setVisible(false);
  trials_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  trials_->horizontalHeader()->setSectionResizeMode(kGoalColumn, QHeaderView::Stretch);
  trials_->setToolTip(
      tr("Finished trials: completion time, steps taken, the robot's authority (mean 1 − β) "
         "and the share of steps where the agent intervened (β ≠ 1)."));
  layout->addWidget(trials_, 1);

  connect(method_, &QComboBox::currentIndexChanged, this,
          [this](int index) { Q_EMIT method_chosen(method_->itemData(index).toInt()); });
  connect(run_, &QPushButton::clicked, this, [this](bool on) { Q_EMIT run_toggled(on); });
  timer_ = new QTimer(this);
  timer_->setInterval(kRefreshIntervalMs);
  connect(timer_, &QTimer::timeout, this, &ArbitrationDock::refresh);
  timer_->start();
  show_status(nullptr);
}

arb::ArbitrationMethod ArbitrationDock::method() const {
  return static_cast<arb::ArbitrationMethod>(method_->currentData().toInt());
}

void ArbitrationDock::select_method(arb::ArbitrationMethod method) {
  const QSignalBlocker block(method_);
  method_->setCurrentIndex(method_->findData(static_cast<int>(method)));
}

void ArbitrationDock::set_source(std::shared_ptr<const ArbitrationCommandSource> source) {
  source_ = std::move(source);
  shown_revision_ = 0;
  {
    const QSignalBlocker block(run_);
    run_->setChecked(source_ != nullptr);
  }
  run_->setText(source_ ? tr("Arbitration drives: click to stop")
                        : tr("Drive with arbitration (F10)"));
  if (source_) select_method(source_->method());
  trials_->setRowCount(0);
  show_status(nullptr);
  refresh();
}

void ArbitrationDock::refresh() {
  if (!source_) return;
  const ArbitrationStatus status = source_->status();
  if (status.revision == shown_revision_ && shown_revision_ != 0) return;
  shown_revision_ = status.revision;
  show_status(&status);
}

void ArbitrationDock::show_status(const ArbitrationStatus* status) {
  if (status == nullptr || !status->running) {
    if (status != nullptr && !status->error.empty()) {
      message_->setText(tr("Cannot run the reach-and-grasp task: %1").arg(qstr(status->error)));
    } else if (status != nullptr || source_) {
      message_->setText(
          tr("Arbitration is chosen: it starts with the simulation's next tick "
             "(is the simulation paused, or no robot loaded?)."));
    } else {
      message_->setText(
          tr("No arbitration running. Start the reach-and-grasp task with the "
             "button above or Simulation > Control > Arbitration (F10)."));
    }
    swatch_->clear();
    swatch_->setVisible(false);
    goal_->setText(tr("Goal: —"));
    order_->clear();
    agent_->clear();
    variant_->clear();
    values_->clear();
    intervention_->clear();
    plot_->set_series({});
    plot_->set_message(status != nullptr && !status->error.empty()
                           ? tr("Nothing to plot: the task could not start.")
                           : tr("No arbitration running: nothing to plot."));
    if (status == nullptr) trials_->setRowCount(0);
    return;
  }
  const ArbitrationStatus& s = *status;
  const int count = static_cast<int>(s.goal_order.size());
  if (s.phase == ArbitrationController::Phase::kFinished) {
    message_->setText(tr("All %1 goals reached and grasped: the run is complete. Simulation > "
                         "Reset starts a new run.")
                          .arg(count));
  } else if (s.trial_done) {
    message_->setText(tr("Goal grasped. Open the gripper (O) for trial %1 of %2: the scene "
                         "resets.")
                          .arg(s.trial + 2)
                          .arg(count));
  } else if (s.goal_reached) {
    message_->setText(tr("At the goal: close the gripper (C) to grasp it."));
  } else if (s.phase == ArbitrationController::Phase::kMoving) {
    message_->setText(tr("Moving one step…"));
  } else {
    message_->setText(tr("Waiting for a key: W/S, A/D, R/F move the hand one step."));
  }

  const QColor colour =
      QColor::fromRgbF(static_cast<float>(s.goal_rgba[0]), static_cast<float>(s.goal_rgba[1]),
                       static_cast<float>(s.goal_rgba[2]));
  swatch_->setPixmap(swatch(colour));
  swatch_->setVisible(true);
  goal_->setText(tr("Goal: %1 — trial %2 of %3%4")
                     .arg(goal_text(s.goal))
                     .arg(s.trial + 1)
                     .arg(count)
                     .arg(s.trial_done ? tr(" (grasped)") : QString()));
  QStringList order;
  for (const std::string& g : s.goal_order) order << goal_text(g);
  order_->setText(tr("Order (seed %1): %2").arg(s.seed).arg(order.join(QStringLiteral(", "))));
  agent_->setText(tr("Agent a_R: %1").arg(qstr(s.agent)));
  variant_->setText(tr("SA: %1 · discretized: %2")
                        .arg(QString::fromLatin1(arb::annealing_variant_name(s.annealing_variant)),
                             QString::fromLatin1(arb::discretized_rule_name(s.discretized_rule))));
  if (s.last_step) {
    const ArbitrationStepView& v = *s.last_step;
    values_->setText(tr("β = %1   e_x = %2   α = %3\nstep %4: a_H %5 (%6, τ = %7 s), a_R %8")
                         .arg(v.beta, 0, 'f', 2)
                         .arg(v.e_x, 0, 'f', 2)
                         .arg(v.alpha, 0, 'f', 2)
                         .arg(v.step)
                         .arg(action_text(v.a_H), v.correct ? tr("correct") : tr("wrong"))
                         .arg(v.tau_s, 0, 'f', 2)
                         .arg(action_text(v.a_R)));
    intervention_->setText(
        tr("This trial: robot authority %1 % (mean 1 − β), intervention "
           "share %2 % (β ≠ 1)")
            .arg(percent(s.trial_robot_authority), percent(s.trial_intervention_share)));
  } else {
    values_->setText(tr("β, e_x, α: no step yet"));
    intervention_->setText(tr("This trial: robot authority —, intervention share —"));
  }

  plot_->set_message(tr("No steps yet in this trial: press a move key."));
  plot_->set_series(
      s.series, s.series_trial >= 0 && s.series_trial < count
                    ? tr("Trial %1: %2")
                          .arg(s.series_trial + 1)
                          .arg(goal_text(s.goal_order[static_cast<std::size_t>(s.series_trial)]))
                    : QString());

  const int rows = static_cast<int>(s.finished.size());
  if (trials_->rowCount() != rows) {
    trials_->setRowCount(rows);
    for (int r = 0; r < rows; ++r) {
      const ArbitrationTrialView& t = s.finished[static_cast<std::size_t>(r)];
      const QString cells[] = {goal_text(t.goal),
                               QString::fromLatin1(arb::arbitration_method_name(t.method)),
                               QString::number(t.completion_time_s, 'f', 1),
                               QString::number(t.steps),
                               percent(t.robot_authority),
                               percent(t.intervention_share)};
      for (int c = 0; c < kTrialColumnCount; ++c) {
        auto* item = new QTableWidgetItem(cells[c]);
        if (c >= kTimeColumn) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        if (c == kMethodColumn) item->setToolTip(method_label(t.method));
        trials_->setItem(r, c, item);
      }
    }
  }
}

}  // namespace scs::ui
