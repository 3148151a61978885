#include "ui/binding_editor.h"

#include <QApplication>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>
#include <array>
#include <utility>

#include "ui/key_names.h"
#include "ui/scroll_safe_combo_box.h"

namespace scs::ui {

namespace {

QString qstr(const std::string& s) { return QString::fromStdString(s); }

}  // namespace

QString device_kind_label(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::kGamepad:
      return BindingEditor::tr("Gamepad");
    case DeviceKind::kJoystick:
      return BindingEditor::tr("Joystick");
    case DeviceKind::kKeyboard:
      return BindingEditor::tr("Keyboard");
  }
  return {};
}

QString device_kind_qname(DeviceKind kind) { return QString::fromLatin1(device_kind_name(kind)); }

BindingEditor::BindingEditor(Host host, QWidget* parent)
    : QGroupBox(tr("Binding Editor"), parent), host_(std::move(host)) {
  auto* layout = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  top->addWidget(new QLabel(tr("Edit:")));
  kind_combo_ = new ScrollSafeComboBox;
  kind_combo_->setObjectName(QStringLiteral("input.edit_kind"));
  connect(kind_combo_, &QComboBox::currentIndexChanged, this, [this](int index) {
    if (index < 0) return;
    if (auto kind = device_kind_from_name(kind_combo_->itemData(index).toString().toStdString())) {
      set_edited_kind(*kind);
    }
  });
  top->addWidget(kind_combo_, 1);
  layout->addLayout(top);

  table_ = new QTableWidget(0, 2);
  table_->setObjectName(QStringLiteral("input.binding_table"));
  table_->setHorizontalHeaderLabels({tr("Channel"), tr("Control")});
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->setVisible(false);
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setMinimumHeight(180);
  table_->setToolTip(
      tr("Double-click a channel (or select it and press Remap), then press the "
         "button or key, or move the axis, it should follow"));
  connect(table_, &QTableWidget::cellDoubleClicked, this, [this] { start_capture(); });
  layout->addWidget(table_, 1);

  auto* buttons = new QHBoxLayout;
  remap_ = new QPushButton(tr("Remap"));
  remap_->setObjectName(QStringLiteral("input.remap"));
  connect(remap_, &QPushButton::clicked, this, [this] {
    if (capture_.active()) {
      cancel_capture();
    } else {
      start_capture();
    }
  });
  clear_ = new QPushButton(tr("Clear"));
  clear_->setObjectName(QStringLiteral("input.clear"));
  clear_->setToolTip(tr("Unbind the selected channel"));
  connect(clear_, &QPushButton::clicked, this, &BindingEditor::clear_selected);
  save_ = new QPushButton(tr("Save As…"));
  save_->setObjectName(QStringLiteral("input.save_bindings"));
  save_->setToolTip(tr("Write the edited bindings to a YAML file"));
  connect(save_, &QPushButton::clicked, this, [this] {
    if (host_.save_as) host_.save_as();
  });
  buttons->addWidget(remap_);
  buttons->addWidget(clear_);
  buttons->addStretch(1);
  buttons->addWidget(save_);
  layout->addLayout(buttons);

  capture_label_ = new QLabel;
  capture_label_->setObjectName(QStringLiteral("input.capture"));
  capture_label_->setWordWrap(true);
  layout->addWidget(capture_label_);
}

BindingEditor::~BindingEditor() {
  if (capture_.active()) qApp->removeEventFilter(this);
}

void BindingEditor::set_edited_kind(DeviceKind kind) {
  if (kind == edited_kind_) return;
  if (capture_.active()) end_capture(tr("Remap cancelled"));
  edited_kind_ = kind;
  refresh();
}

void BindingEditor::refresh(std::optional<DeviceKind> fallback) {
  if (edited() == nullptr) {
    if (fallback && host_.bindings(*fallback) != nullptr) {
      edited_kind_ = *fallback;
    } else {
      for (const DeviceKind k : kDeviceKinds) {
        if (host_.bindings(k) != nullptr) {
          edited_kind_ = k;
          break;
        }
      }
    }
  }
  rebuild_kind_combo();
  rebuild_table();
}

void BindingEditor::rebuild_kind_combo() {
  const QSignalBlocker blocker(kind_combo_);
  kind_combo_->clear();
  for (const DeviceKind kind : kDeviceKinds) {
    const Bindings* b = host_.bindings(kind);
    if (b == nullptr) continue;
    kind_combo_->addItem(tr("%1: %2").arg(device_kind_label(kind), qstr(b->name)),
                         device_kind_qname(kind));
    if (kind == edited_kind_) kind_combo_->setCurrentIndex(kind_combo_->count() - 1);
  }
  const bool any = kind_combo_->count() > 0;
  kind_combo_->setEnabled(any);
  save_->setEnabled(any);
}

void BindingEditor::rebuild_table() {
  const int keep = selected_row();
  const std::string keep_label = keep >= 0 ? rows_[static_cast<std::size_t>(keep)].label : "";
  const Bindings* b = edited();
  rows_ = b != nullptr ? binding_rows(*b) : std::vector<BindingRow>{};
  const QSignalBlocker blocker(table_);
  table_->setRowCount(static_cast<int>(rows_.size()));
  int select = -1;
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const BindingRow& row = rows_[i];
    const std::string control = row_control(*b, row);
    auto* label = new QTableWidgetItem(qstr(row.label));
    auto* value = new QTableWidgetItem(control.empty() ? QStringLiteral("—") : qstr(control));
    table_->setItem(static_cast<int>(i), 0, label);
    table_->setItem(static_cast<int>(i), 1, value);
    if (row.label == keep_label) select = static_cast<int>(i);
  }
  if (select >= 0) table_->selectRow(select);
  const bool any = !rows_.empty();
  remap_->setEnabled(any);
  clear_->setEnabled(any);
}

int BindingEditor::selected_row() const {
  if (table_ == nullptr) return -1;
  const QList<QTableWidgetItem*> items = table_->selectedItems();
  if (items.isEmpty()) return -1;
  const int row = items.first()->row();
  return row >= 0 && row < static_cast<int>(rows_.size()) ? row : -1;
}

bool BindingEditor::select_row(const std::string& label) {
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    if (rows_[i].label == label) {
      table_->selectRow(static_cast<int>(i));
      return true;
    }
  }
  return false;
}

// --- capture ---------------------------------------------------------------------------------

void BindingEditor::start_capture() {
  if (capture_.active()) return;
  const int row = selected_row();
  if (row < 0 || edited() == nullptr) {
    capture_label_->setText(tr("Select a channel to remap first."));
    return;
  }
  capture_.start(edited_kind_, last_frame_);
  capture_row_ = row;
  // Until the capture ends, key presses anywhere in the application are the user's
  // answer (or Esc), not shortcuts and not teleoperation.
  qApp->installEventFilter(this);
  remap_->setText(tr("Cancel Remap"));
  const QString what =
      edited_kind_ == DeviceKind::kKeyboard
          ? tr("Press a key")
          : tr("Press a button or move an axis of the %1").arg(device_kind_qname(edited_kind_));
  capture_label_->setText(
      tr("%1 for '%2'… Esc cancels.").arg(what, qstr(rows_[static_cast<std::size_t>(row)].label)));
}

void BindingEditor::cancel_capture() {
  if (capture_.active()) end_capture(tr("Remap cancelled."));
}

void BindingEditor::cancel_capture_of(DeviceKind kind, const QString& message) {
  if (capture_.active() && capture_.kind() == kind) end_capture(message);
}

void BindingEditor::end_capture(const QString& message) {
  capture_.cancel();
  capture_row_ = -1;
  qApp->removeEventFilter(this);
  remap_->setText(tr("Remap"));
  capture_label_->setText(message);
}

void BindingEditor::finish_capture(const CapturedControl& control) {
  const int row_index = capture_row_;
  const DeviceKind kind = capture_.kind();
  const Bindings* current = host_.bindings(kind);
  if (row_index < 0 || row_index >= static_cast<int>(rows_.size()) || current == nullptr) {
    end_capture(tr("Remap cancelled."));
    return;
  }
  const BindingRow row = rows_[static_cast<std::size_t>(row_index)];
  Bindings b = *current;
  const std::string error = assign_control(b, row, control);
  if (!error.empty()) {
    end_capture(tr("Not bound: %1.").arg(qstr(error)));
    host_.log(LogLevel::kWarning, tr("Remap of '%1' failed: %2").arg(qstr(row.label), qstr(error)));
    return;
  }
  const bool axis_row =
      row.kind == BindingRow::Kind::kAxisPositive || row.kind == BindingRow::Kind::kAxisNegative;
  std::string assigned = control.control;
  if (control.analog && !axis_row) assigned += control.direction > 0 ? "+" : "-";
  const std::vector<std::string> others = rows_using(b, assigned, row);
  QString message = tr("'%1' is now %2.").arg(qstr(row.label), qstr(row_control(b, row)));
  if (!others.empty()) {
    QStringList labels;
    for (const std::string& o : others) labels << qstr(o);
    message += QLatin1Char(' ') +
               tr("%1 is also bound to %2.").arg(qstr(assigned), labels.join(QStringLiteral(", ")));
  }
  const QString name = qstr(b.name);
  end_capture(message);
  host_.log(LogLevel::kInfo,
            tr("%1 bindings '%2': %3").arg(device_kind_qname(kind), name, message));
  host_.commit(kind, std::move(b));
  select_row(row.label);
  Q_EMIT control_remapped(qstr(row.label), qstr(assigned));
}

void BindingEditor::clear_selected() {
  const int row_index = selected_row();
  const Bindings* current = edited();
  if (row_index < 0 || current == nullptr) return;
  if (capture_.active()) end_capture(QString());
  const BindingRow row = rows_[static_cast<std::size_t>(row_index)];
  if (row_control(*current, row).empty()) return;
  Bindings b = *current;
  clear_control(b, row);
  capture_label_->setText(tr("'%1' unbound.").arg(qstr(row.label)));
  host_.commit(edited_kind_, std::move(b));
  select_row(row.label);
}

void BindingEditor::update_frame(const InputFrame& frame) {
  last_frame_ = frame;
  if (capture_.active()) {
    if (std::optional<CapturedControl> c = capture_.update(frame)) finish_capture(*c);
  }
}

void BindingEditor::hideEvent(QHideEvent* event) {
  cancel_capture();
  QGroupBox::hideEvent(event);
}

bool BindingEditor::eventFilter(QObject* watched, QEvent* event) {
  if (!capture_.active()) return QGroupBox::eventFilter(watched, event);
  switch (event->type()) {
    case QEvent::ShortcutOverride:
      // No shortcut fires while capturing: the key is the answer.
      event->accept();
      return true;
    case QEvent::KeyPress: {
      const auto* key = static_cast<QKeyEvent*>(event);
      if (key->isAutoRepeat()) return true;
      if (key->key() == Qt::Key_Escape) {
        cancel_capture();
        return true;
      }
      if (capture_.kind() == DeviceKind::kKeyboard) {
        const std::string name = sdl_key_name(*key);
        if (!name.empty()) finish_capture({kKeyboardDeviceId, "Keyboard", name, false, 1});
      }
      return true;  // swallowed either way: no key drives the robot during a capture
    }
    default:
      return false;
  }
}

}  // namespace scs::ui
