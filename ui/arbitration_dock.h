#pragma once
// The "Arbitration" dock (adaptive-arbitration-expertise §V): the reach-and-grasp task with
// the blend a_E = beta a_H + (1 - beta) a_R. The method (direct, SA only, discretized,
// adaptive; switchable at run time), the goal to reach next with its colour, "trial k of
// 4" and the recorded seed, the agent a_R and the settings' SA variant and discretized rule,
// the live beta / e_x / alpha and the last a_H / a_R, the current trial's intervention two
// ways (Fig. 7: robot authority, the mean of 1 - beta; intervention share, beta != 1), the
// plot of beta and e_x over steps (Fig. 4) and the finished trials' metrics.
//
// Reads ArbitrationCommandSource::status() on a ~10 Hz timer (refresh()); without a source
// it says so and how to start one.
#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QWidget>
#include <cstdint>
#include <memory>

#include "core/arbitration/adaptive_arbitration.h"
#include "core/arbitration/arbitration_command_source.h"
#include "ui/arbitration_plot.h"

class QTimer;

namespace scs::ui {

class ArbitrationDock : public QWidget {
  Q_OBJECT

 public:
  static constexpr int kRefreshIntervalMs = 100;
  enum TrialColumn {
    kGoalColumn = 0,
    kMethodColumn,
    kTimeColumn,
    kStepsColumn,
    kRobotAuthorityColumn,     // mean of 1 - beta, %
    kInterventionShareColumn,  // steps with beta != 1, %
    kTrialColumnCount
  };

  explicit ArbitrationDock(QWidget* parent = nullptr);

  // The running task (null: none). Also sets the run button and the method selector.
  void set_source(std::shared_ptr<const ArbitrationCommandSource> source);
  [[nodiscard]] bool has_source() const { return source_ != nullptr; }
  // Reads the status now (the timer does it ~10 times a second).
  void refresh();
  // Shows a status snapshot; null: no arbitration running.
  void show_status(const ArbitrationStatus* status);

  // The selector's method, and setting it without emitting method_chosen.
  [[nodiscard]] arb::ArbitrationMethod method() const;
  void select_method(arb::ArbitrationMethod method);

  [[nodiscard]] QComboBox& method_combo() const { return *method_; }
  [[nodiscard]] QPushButton& run_button() const { return *run_; }
  [[nodiscard]] QLabel& message_label() const { return *message_; }
  [[nodiscard]] QLabel& goal_label() const { return *goal_; }
  [[nodiscard]] QLabel& goal_swatch() const { return *swatch_; }
  [[nodiscard]] QLabel& order_label() const { return *order_; }
  [[nodiscard]] QLabel& agent_label() const { return *agent_; }
  [[nodiscard]] QLabel& variant_label() const { return *variant_; }
  [[nodiscard]] QLabel& values_label() const { return *values_; }
  [[nodiscard]] QLabel& intervention_label() const { return *intervention_; }
  [[nodiscard]] QTableWidget& trials_table() const { return *trials_; }
  [[nodiscard]] ArbitrationPlot& plot() const { return *plot_; }

  // "red_cube" -> "Red cube".
  [[nodiscard]] static QString goal_text(const std::string& goal);

 Q_SIGNALS:
  // The user picked a method in the selector (an arb::ArbitrationMethod as int).
  void method_chosen(int method);
  // The user asked to drive with arbitration (true) or to stop (false).
  void run_toggled(bool on);

 private:
  std::shared_ptr<const ArbitrationCommandSource> source_;
  std::uint64_t shown_revision_ = 0;
  QComboBox* method_ = nullptr;
  QPushButton* run_ = nullptr;
  QLabel* message_ = nullptr;
  QLabel* swatch_ = nullptr;
  QLabel* goal_ = nullptr;
  QLabel* order_ = nullptr;
  QLabel* agent_ = nullptr;
  QLabel* variant_ = nullptr;
  QLabel* values_ = nullptr;
  QLabel* intervention_ = nullptr;
  ArbitrationPlot* plot_ = nullptr;
  QTableWidget* trials_ = nullptr;
  QTimer* timer_ = nullptr;
};

}  // namespace scs::ui
