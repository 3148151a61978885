#include "ui/control_modes_dock.h"

#include <QSignalBlocker>
#include <QVBoxLayout>

#include "render/hud_overlay.h"

namespace scs::ui {

ControlModesDock::ControlModesDock(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  combo_ = new QComboBox(this);
  combo_->setObjectName(QStringLiteral("modes.control"));
  combo_->addItem(tr("Direct teleoperation"));
  combo_->addItem(tr("Classic cardinal modes"));
  combo_->addItem(tr("Adaptive DoF"));
  combo_->setToolTip(
      tr("Classic: the 2-axis input drives cardinal modes (XY, Z+yaw, roll+pitch, gripper), "
         "cycled with the mode button. Adaptive: it drives the DoF the behaviors suggest; "
         "accept a new suggestion, or fall back to the cardinal modes."));
  layout->addWidget(combo_);
  panel_ = new SmartGlassesPanel(this);
  panel_->setObjectName(QStringLiteral("modes.glasses"));
  layout->addWidget(panel_, 1);
  counters_ = new QLabel(this);
  counters_->setObjectName(QStringLiteral("modes.counters"));
  counters_->setWordWrap(true);
  layout->addWidget(counters_);
  connect(combo_, &QComboBox::currentIndexChanged, this,
          [this](int index) { Q_EMIT control_chosen(index); });
  show_status(nullptr);
}

void ControlModesDock::select(int choice) {
  const QSignalBlocker block(combo_);
  combo_->setCurrentIndex(choice);
}

void ControlModesDock::show_status(const DofControlStatus* status) {
  if (status == nullptr || !status->modes) {
    panel_->set_state(render::HudState{});
    counters_->setText(status != nullptr && !status->error.empty()
                           ? tr("Cannot run: %1").arg(QString::fromStdString(status->error))
                       : combo_->currentIndex() == kDirect
                           ? tr("Direct teleoperation: no DoF modes.")
                           : tr("No DoF modes: another control scheme drives (Simulation > "
                                "Control)."));
    return;
  }
  panel_->set_state(render::hud_state(*status));
  const adof::DofModeCounters& c = status->modes->counters();
  counters_->setText(tr("Mode switches %1 · selection gestures %2 · accepted %3 · objects "
                        "remembered %4")
                         .arg(c.mode_switches)
                         .arg(c.selection_gestures)
                         .arg(c.accepts)
                         .arg(status->targets));
}

}  // namespace scs::ui
