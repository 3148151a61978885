#include "ui/task_dock.h"

#include <QComboBox>
#include <QFontDatabase>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSplitter>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>

#include "core/sct/sct_yaml.h"
#include "ui/fsm_graph_view.h"
#include "ui/yaml_highlighter.h"

namespace scs::ui {

namespace {

constexpr int kRefreshIntervalMs = 100;

}  // namespace

TaskDock::TaskDock(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  combo_ = new QComboBox;
  combo_->setObjectName(QStringLiteral("task.template"));
  combo_->addItem(tr("None (direct teleoperation)"));
  for (const std::string& name : sct::shipped_template_names()) {
    combo_->addItem(QString::fromStdString(name), QString::fromStdString(name));
  }
  form->addRow(tr("Template"), combo_);
  layout->addLayout(form);

  status_ = new QLabel;
  status_->setObjectName(QStringLiteral("task.status"));
  status_->setWordWrap(true);
  layout->addWidget(status_);

  // The graph above the table; the user moves the split.
  auto* split = new QSplitter(Qt::Vertical);
  split->setObjectName(QStringLiteral("task.split"));
  split->setChildrenCollapsible(false);
  graph_ = new FsmGraphView;
  split->addWidget(graph_);
  auto* below = new QWidget;
  auto* below_layout = new QVBoxLayout(below);
  below_layout->setContentsMargins(0, 0, 0, 0);
  below_layout->addWidget(new QLabel(tr("Transitions of the current state")));
  transitions_ = new QTableWidget(0, 4);
  transitions_->setObjectName(QStringLiteral("task.transitions"));
  transitions_->setHorizontalHeaderLabels({tr("To"), tr("Value"), tr("Threshold"), tr("Fires")});
  transitions_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  transitions_->verticalHeader()->setVisible(false);
  transitions_->horizontalHeader()->setStretchLastSection(true);
  below_layout->addWidget(transitions_);
  split->addWidget(below);
  split->addWidget(create_state_panel());
  split->setStretchFactor(0, 2);
  split->setStretchFactor(1, 1);
  layout->addWidget(split, 1);

  connect(graph_, &FsmGraphView::state_selected, this, [this] {
    if (source_) show_state_details(source_->status());
  });
  connect(graph_, &FsmGraphView::state_activated, this, [this](int state) {
    graph_->set_selected_state(state);
    request_jump(false);
  });
  connect(combo_, &QComboBox::activated, this,
          [this](int index) { Q_EMIT template_chosen(index, combo_->itemData(index).toString()); });
  timer_ = new QTimer(this);
  timer_->setInterval(kRefreshIntervalMs);
  connect(timer_, &QTimer::timeout, this, &TaskDock::refresh);
  timer_->start();
  refresh();
}

QWidget* TaskDock::create_state_panel() {
  auto* panel = new QWidget;
  auto* layout = new QVBoxLayout(panel);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* row = new QHBoxLayout;
  details_title_ = new QLabel;
  details_title_->setObjectName(QStringLiteral("task.state_title"));
  row->addWidget(details_title_, 1);
  jump_ = new QPushButton(tr("&Jump"));
  jump_->setObjectName(QStringLiteral("task.jump"));
  jump_->setToolTip(
      tr("Enter the selected state now, from where the hand is (also: double-click its box). "
         "The automaton starts afresh"));
  run_from_here_ = new QPushButton(tr("&Run From Here"));
  run_from_here_->setObjectName(QStringLiteral("task.run_from_here"));
  run_from_here_->setToolTip(tr("Enter the selected state and let the automaton drive from it"));
  row->addWidget(jump_);
  row->addWidget(run_from_here_);
  layout->addLayout(row);
  details_ = new QPlainTextEdit;
  details_->setObjectName(QStringLiteral("task.state_details"));
  details_->setReadOnly(true);
  details_->setLineWrapMode(QPlainTextEdit::NoWrap);
  details_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  new YamlHighlighter(details_->document());
  layout->addWidget(details_, 1);
  connect(jump_, &QPushButton::clicked, this, [this] { request_jump(false); });
  connect(run_from_here_, &QPushButton::clicked, this, [this] { request_jump(true); });
  return panel;
}

void TaskDock::set_source(std::shared_ptr<const TemplateCommandSource> source) {
  source_ = std::move(source);
  definition_.reset();
  if (source_) {
    definition_ = source_->definition();
    graph_->set_template(*definition_);
    shown_revision_ = source_->status().revision;
  } else {
    graph_->clear();
  }
  details_state_ = -2;
  refresh();
}

void TaskDock::set_read_only(bool on) {
  read_only_ = on;
  combo_->setEnabled(!on);
  if (on) {
    jump_->setEnabled(false);
    run_from_here_->setEnabled(false);
  }
  details_state_ = -2;  // the buttons' state again at the next refresh
  refresh();
}

void TaskDock::request_jump(bool run_automaton) {
  const int s = graph_->selected_state();
  if (read_only_ || !source_ || !definition_ || s < 0) return;
  Q_EMIT jump_requested(
      QString::fromStdString(definition_->states[static_cast<std::size_t>(s)].name), run_automaton);
}

void TaskDock::show_state_details(const TaskStatus& s) {
  const int selected = graph_->selected_state();
  const int state = selected >= 0 ? selected : s.current;
  const bool can_jump = !read_only_ && source_ && definition_ && selected >= 0 && s.error.empty();
  jump_->setEnabled(can_jump);
  run_from_here_->setEnabled(can_jump);
  // The text only changes with the state (and the title with the selection).
  if (state == details_state_ && (selected >= 0) == details_selected_) return;
  details_state_ = state;
  details_selected_ = selected >= 0;
  if (!definition_ || state < 0 || state >= static_cast<int>(definition_->states.size())) {
    details_title_->setText(tr("Click a state to see it"));
    details_->clear();
    return;
  }
  const sct::State& st = definition_->states[static_cast<std::size_t>(state)];
  details_title_->setText(selected >= 0 ? tr("Selected: %1").arg(QString::fromStdString(st.name))
                                        : tr("Current: %1").arg(QString::fromStdString(st.name)));
  details_->setPlainText(QString::fromStdString(sct::state_to_yaml(st)));
}

void TaskDock::select_template(int index) {
  const QSignalBlocker block(combo_);
  combo_->setCurrentIndex(index);
}

int TaskDock::selected_index() const { return combo_->currentIndex(); }

void TaskDock::refresh() {
  if (!source_) {
    transitions_->setRowCount(0);
    status_->setText(tr("Direct teleoperation: no template."));
    show_state_details(TaskStatus{});
    return;
  }
  const TaskStatus s = source_->status();
  if (s.revision != shown_revision_) {
    // A hot reload replaced the template (the Template Editor's Apply): its graph.
    definition_ = source_->definition();
    graph_->set_template(*definition_);
    shown_revision_ = s.revision;
    details_state_ = -2;
  }
  graph_->set_status(s);
  show_transitions(s);
  show_state_details(s);
  if (!s.error.empty()) {
    status_->setText(
        tr("Cannot run %1: %2")
            .arg(QString::fromStdString(s.template_name), QString::fromStdString(s.error)));
  } else if (s.current >= 0 && s.current < static_cast<int>(s.states.size())) {
    QString text;
    if (s.goal_reached) {
      text = tr("Goal reached");
    } else if (s.user_silenced) {
      text = tr("Robot aligning: hold any direction");
    } else {
      text = tr("State: %1")
                 .arg(QString::fromStdString(s.states[static_cast<std::size_t>(s.current)]));
    }
    status_->setText(text + QLatin1Char('\n') + automaton_text(s));
  } else if (s.goal_reached) {
    status_->setText(tr("Goal reached"));
  } else {
    status_->clear();
  }
}

QString TaskDock::automaton_text(const TaskStatus& s) {
  const AutomatonStatus& a = s.automaton;
  const QString on = s.autonomy_on ? tr("on") : tr("off");
  // Alg. 1 ran: its kappa, best loss and the transition it aims at (§IV, Fig. 5 centre).
  if (a.status == sct::SciaStatus::kActive) {
    QString text = tr("Automaton: %1 (κ %2, loss %3")
                       .arg(on)
                       .arg(a.kappa, 0, 'f', 1)
                       .arg(a.best_loss, 0, 'g', 2);
    if (!a.target.empty()) text += QStringLiteral(" → ") + QString::fromStdString(a.target);
    return text + QLatin1Char(')');
  }
  if (a.status_text.empty()) return tr("Automaton: %1").arg(on);  // not ticked yet
  return tr("Automaton: %1 (%2)").arg(on, QString::fromStdString(a.status_text));
}

void TaskDock::show_transitions(const TaskStatus& s) {
  const int rows = static_cast<int>(s.transitions.size());
  if (transitions_->rowCount() != rows) transitions_->setRowCount(rows);
  const auto set = [this](int row, int column, const QString& text) {
    QTableWidgetItem* item = transitions_->item(row, column);
    if (item == nullptr) {
      transitions_->setItem(row, column, new QTableWidgetItem(text));
    } else if (item->text() != text) {
      item->setText(text);
    }
  };
  for (int r = 0; r < rows; ++r) {
    const sct::TransitionStatus& t = s.transitions[static_cast<std::size_t>(r)];
    set(r, 0, QString::fromStdString(t.to));
    set(r, 1, transition_value_text(t));
    set(r, 2, transition_threshold_text(t));
    set(r, 3, t.fires ? tr("yes") : tr("no"));
  }
}

}  // namespace scs::ui
