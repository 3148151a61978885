#pragma once
// The "Task" dock: which Shared Control Template runs (or none: direct teleoperation),
// its state machine as a graph with the current state and the goal (FsmGraphView), the
// current state's transitions with their metrics, and what the robot does. Reads
// TemplateCommandSource::status() on a ~10 Hz timer; the window installs the source the user picks
// (template_chosen).
//
// For template authors: a click on a state's box selects it and shows its mappings,
// constraints and transitions (as the template's YAML); Jump (or a double click) asks the
// engine to enter it, Run From Here also switches the automaton on (jump_requested: the
// window hands it to TemplateCommandSource::request_jump).
#include <QString>
#include <QWidget>
#include <memory>
#include <optional>

#include "core/sct/template_command_source.h"

class QComboBox;
class QLabel;
class QPlainTextEdit;
class QPushButton;
class QTableWidget;
class QTimer;

namespace scs::ui {

class FsmGraphView;

class TaskDock : public QWidget {
  Q_OBJECT

 public:
  explicit TaskDock(QWidget* parent = nullptr);

  // What the dock shows (null: no template). Does not change the combo.
  void set_source(std::shared_ptr<const TemplateCommandSource> source);
  // Read-only (a study trial's template): no other template can be chosen, no state jumped
  // to; the graph, the transitions and the status still follow the template.
  void set_read_only(bool on);
  [[nodiscard]] bool read_only() const { return read_only_; }
  // Selects a combo entry without emitting template_chosen (0 = none).
  void select_template(int index);
  // Re-reads the status now (the timer does it ~10 times a second).
  void refresh();

  [[nodiscard]] QComboBox* template_combo() const { return combo_; }
  [[nodiscard]] FsmGraphView* graph_view() const { return graph_; }
  [[nodiscard]] QTableWidget* transition_table() const { return transitions_; }
  [[nodiscard]] QLabel* status_label() const { return status_; }
  [[nodiscard]] QPlainTextEdit* state_details() const { return details_; }
  [[nodiscard]] QLabel* state_details_title() const { return details_title_; }
  [[nodiscard]] QPushButton* jump_button() const { return jump_; }
  [[nodiscard]] QPushButton* run_from_here_button() const { return run_from_here_; }
  [[nodiscard]] int selected_index() const;
  // "Automaton: on (κ 12.3, loss 0.04 → lift)": the status label's automaton line.
  [[nodiscard]] static QString automaton_text(const TaskStatus& s);

 Q_SIGNALS:
  // The user picked combo entry `index`; 0 = none (name empty), else a shipped template.
  void template_chosen(int index, const QString& name);
  // Jump (run_automaton false) or Run From Here (true) on the selected state.
  void jump_requested(const QString& state, bool run_automaton);

 private:
  void show_transitions(const TaskStatus& s);
  // The selected state's YAML, or the current state's while none is selected.
  void show_state_details(const TaskStatus& s);
  void request_jump(bool run_automaton);
  [[nodiscard]] QWidget* create_state_panel();

  QComboBox* combo_ = nullptr;
  FsmGraphView* graph_ = nullptr;
  QTableWidget* transitions_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* details_title_ = nullptr;
  QPlainTextEdit* details_ = nullptr;
  QPushButton* jump_ = nullptr;
  QPushButton* run_from_here_ = nullptr;
  QTimer* timer_ = nullptr;
  std::shared_ptr<const TemplateCommandSource> source_;
  int shown_revision_ = 0;                   // TaskStatus::revision the graph shows
  std::optional<sct::Template> definition_;  // what the graph shows (details are read here)
  int details_state_ = -2;                   // the state details_ shows (-2: none yet)
  bool read_only_ = false;
  bool details_selected_ = false;  // ... as the selected one (else the current)
};

}  // namespace scs::ui
