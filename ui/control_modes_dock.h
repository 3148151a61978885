#pragma once
// The "Control Modes" dock (adaptive-dof-heuristic-behaviors §5): which DoF control drives
// the robot — direct teleoperation, classic cardinal modes, or adaptive DoF — the
// smart-glasses panel of the running scheme, and the study's counters for the trial.
#include <QComboBox>
#include <QLabel>
#include <QWidget>

#include "core/adaptive_dof/dof_command_source.h"
#include "ui/smart_glasses_panel.h"

namespace scs::ui {

class ControlModesDock : public QWidget {
  Q_OBJECT

 public:
  enum Choice : int { kDirect = 0, kClassic = 1, kAdaptive = 2 };

  explicit ControlModesDock(QWidget* parent = nullptr);

  // The choice without emitting control_chosen (the window restores a previous one).
  void select(int choice);
  [[nodiscard]] int choice() const { return combo_->currentIndex(); }
  // Shows a status snapshot (the panel, the counters); null or an empty status clears.
  void show_status(const DofControlStatus* status);

  [[nodiscard]] SmartGlassesPanel& panel() const { return *panel_; }
  [[nodiscard]] QLabel& counters_label() const { return *counters_; }

 Q_SIGNALS:
  void control_chosen(int choice);

 private:
  QComboBox* combo_ = nullptr;
  SmartGlassesPanel* panel_ = nullptr;
  QLabel* counters_ = nullptr;
};

}  // namespace scs::ui
