#include "ui/task_dock.h"

#include <QComboBox>
#include <QFont>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>

#include "core/sct/sct_yaml.h"

namespace scs::ui {

namespace {

constexpr int kRefreshIntervalMs = 100;

QString number(double v) { return QString::number(v, 'g', 4); }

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

  layout->addWidget(new QLabel(tr("States")));
  states_ = new QListWidget;
  states_->setObjectName(QStringLiteral("task.states"));
  states_->setSelectionMode(QAbstractItemView::SingleSelection);
  layout->addWidget(states_, 1);

  layout->addWidget(new QLabel(tr("Transitions of the current state")));
  transitions_ = new QTableWidget(0, 4);
  transitions_->setObjectName(QStringLiteral("task.transitions"));
  transitions_->setHorizontalHeaderLabels({tr("To"), tr("Value"), tr("Threshold"), tr("Fires")});
  transitions_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  transitions_->verticalHeader()->setVisible(false);
  transitions_->horizontalHeader()->setStretchLastSection(true);
  layout->addWidget(transitions_, 1);

  connect(combo_, &QComboBox::activated, this,
          [this](int index) { Q_EMIT template_chosen(index, combo_->itemData(index).toString()); });
  timer_ = new QTimer(this);
  timer_->setInterval(kRefreshIntervalMs);
  connect(timer_, &QTimer::timeout, this, &TaskDock::refresh);
  timer_->start();
  refresh();
}

void TaskDock::set_source(std::shared_ptr<const TemplateCommandSource> source) {
  source_ = std::move(source);
  shown_states_.clear();
  refresh();
}

void TaskDock::select_template(int index) {
  const QSignalBlocker block(combo_);
  combo_->setCurrentIndex(index);
}

int TaskDock::selected_index() const { return combo_->currentIndex(); }

void TaskDock::refresh() {
  if (!source_) {
    if (states_->count() > 0) states_->clear();
    shown_states_.clear();
    transitions_->setRowCount(0);
    status_->setText(tr("Direct teleoperation: no template."));
    return;
  }
  const TaskStatus s = source_->status();
  show_states(s);
  show_transitions(s);
  if (!s.error.empty()) {
    status_->setText(
        tr("Cannot run %1: %2")
            .arg(QString::fromStdString(s.template_name), QString::fromStdString(s.error)));
  } else if (s.goal_reached) {
    status_->setText(tr("Goal reached"));
  } else if (s.user_silenced) {
    status_->setText(tr("Robot aligning: hold any direction"));
  } else if (s.current >= 0 && s.current < static_cast<int>(s.states.size())) {
    status_->setText(
        tr("State: %1").arg(QString::fromStdString(s.states[static_cast<std::size_t>(s.current)])));
  } else {
    status_->clear();
  }
}

void TaskDock::show_states(const TaskStatus& s) {
  if (s.states != shown_states_) {
    states_->clear();
    for (std::size_t i = 0; i < s.states.size(); ++i) {
      QString text = QString::fromStdString(s.states[i]);
      if (static_cast<int>(i) == s.goal) text += QStringLiteral("  ") + tr("(goal)");
      auto* item = new QListWidgetItem(text, states_);
      item->setData(Qt::UserRole, QString::fromStdString(s.states[i]));
    }
    shown_states_ = s.states;
  }
  for (int i = 0; i < states_->count(); ++i) {
    QListWidgetItem* item = states_->item(i);
    QFont font = item->font();
    const bool current = i == s.current;
    if (font.bold() != current) {
      font.setBold(current);
      item->setFont(font);
    }
    if (item->isSelected() != current) item->setSelected(current);
  }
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
    set(r, 1, number(t.value));
    const QString op =
        t.when == sct::Comparison::kBelow ? QStringLiteral("< ") : QStringLiteral("> ");
    set(r, 2, op + number(t.threshold));
    set(r, 3, t.fires ? tr("yes") : tr("no"));
  }
}

}  // namespace scs::ui
