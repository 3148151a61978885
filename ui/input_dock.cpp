#include "ui/input_dock.h"

#include <QComboBox>
#include <QDir>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSaveFile>
#include <QScrollArea>
#include <QSettings>
#include <QSignalBlocker>
#include <QStandardPaths>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <utility>

#include "ui/scroll_safe_combo_box.h"

namespace scs::ui {

namespace {

const QString kNone = QStringLiteral("none");
const QString kCurrent = QStringLiteral("current");
const QString kShippedPrefix = QStringLiteral("shipped:");
const QString kLastBindingsDirKey = QStringLiteral("paths/last_bindings_dir");

QString qstr(const std::string& s) { return QString::fromStdString(s); }

QString vector_text(const Eigen::VectorXd& v) {
  if (v.size() == 0) return QStringLiteral("—");
  QStringList parts;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    parts << QStringLiteral("%1%2")
                 .arg(v[i] >= 0.0 ? QStringLiteral("+") : QString())
                 .arg(v[i], 0, 'f', 2);
  }
  return QStringLiteral("(") + parts.join(QStringLiteral(", ")) + QStringLiteral(")");
}

QSettings app_settings() {
  return QSettings(QStringLiteral("scstudio"), QStringLiteral("scstudio"));
}

// A file name from a bindings name: "Default keyboard" -> "default-keyboard".
QString file_stem(const std::string& name) {
  QString stem;
  for (const QChar c : qstr(name).toLower()) {
    if (c.isLetterOrNumber()) {
      stem += c;
    } else if (!stem.isEmpty() && !stem.endsWith(QLatin1Char('-'))) {
      stem += QLatin1Char('-');
    }
  }
  while (stem.endsWith(QLatin1Char('-'))) stem.chop(1);
  return stem.isEmpty() ? QStringLiteral("bindings") : stem;
}

}  // namespace

InputDock::InputDock(std::shared_ptr<InputPipeline> pipeline, Hooks hooks, QWidget* parent)
    : QWidget(parent), pipeline_(std::move(pipeline)), hooks_(std::move(hooks)) {
  setObjectName(QStringLiteral("input.panel"));
  for (const std::string& name : shipped_bindings_names()) {
    Expected<Bindings> b = load_shipped_bindings(name);
    if (!b.ok()) {
      log(LogLevel::kWarning, tr("Skipped shipped bindings: %1").arg(qstr(b.error().str())));
      continue;
    }
    shipped_.push_back({name, std::move(b).value()});
  }

  auto* inner = new QWidget;
  auto* column = new QVBoxLayout(inner);
  column->addWidget(build_devices_box());
  column->addWidget(build_command_box());
  column->addWidget(build_bindings_box());
  editor_ =
      new BindingEditor({[this](DeviceKind kind) { return bindings(kind); },
                         [this](DeviceKind kind, Bindings b) { commit_edit(kind, std::move(b)); },
                         [this] { save_bindings_as(); },
                         [this](LogLevel level, const QString& text) { log(level, text); }});
  connect(editor_, &BindingEditor::control_remapped, this, &InputDock::control_remapped);
  column->addWidget(editor_, 1);
  auto* scroll = new QScrollArea;
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setWidget(inner);
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 0, 0, 0);
  outer->addWidget(scroll);

  rebuild_binding_combos();
  editor_->refresh();
  update_status(last_status_);
}

InputDock::~InputDock() = default;

// --- building --------------------------------------------------------------------------------

QWidget* InputDock::build_devices_box() {
  auto* box = new QGroupBox(tr("Devices"));
  auto* layout = new QVBoxLayout(box);
  devices_ = new QTreeWidget;
  devices_->setObjectName(QStringLiteral("input.devices"));
  devices_->setHeaderLabels({tr("Name"), tr("Kind"), tr("Id")});
  devices_->setRootIsDecorated(false);
  devices_->setUniformRowHeights(true);
  devices_->setMaximumHeight(110);
  devices_->header()->setStretchLastSection(false);
  devices_->header()->setSectionResizeMode(0, QHeaderView::Stretch);
  devices_->setToolTip(tr("Connected input devices; select one to see its live state"));
  connect(devices_, &QTreeWidget::currentItemChanged, this,
          [this] { update_live(last_status_.frame); });
  layout->addWidget(devices_);
  devices_note_ = new QLabel;
  devices_note_->setObjectName(QStringLiteral("input.devices_note"));
  devices_note_->setWordWrap(true);
  devices_note_->setEnabled(false);
  devices_note_->setText(tr("No input device. Devices are read while a robot is loaded."));
  layout->addWidget(devices_note_);

  live_title_ = new QLabel;
  live_title_->setObjectName(QStringLiteral("input.live_title"));
  layout->addWidget(live_title_);
  axes_layout_ = new QGridLayout;
  axes_layout_->setColumnStretch(1, 1);
  layout->addLayout(axes_layout_);
  pressed_ = new QLabel;
  pressed_->setObjectName(QStringLiteral("input.pressed"));
  pressed_->setWordWrap(true);
  layout->addWidget(pressed_);
  return box;
}

QWidget* InputDock::build_command_box() {
  auto* box = new QGroupBox(tr("Command"));
  auto* form = new QFormLayout(box);
  const auto add = [&](const char* name, const QString& label, const QString& tip) {
    auto* value = new QLabel;
    value->setObjectName(QString::fromLatin1(name));
    value->setToolTip(tip);
    value->setWordWrap(true);
    value->setTextInteractionFlags(Qt::TextSelectableByMouse);
    form->addRow(label, value);
    return value;
  };
  command_x_ = add("input.command.x", tr("x"), tr("The SCT command x in [-1, 1]³"));
  command_c_ = add("input.command.c", tr("c"), tr("The DoF-mode command c"));
  command_rotation_ =
      add("input.command.rotation", tr("Rotation"), tr("Angular command (roll, pitch, yaw)"));
  command_held_ = add("input.command.held", tr("Held"), tr("Actions and discrete moves held"));
  command_deadman_ =
      add("input.command.deadman", tr("Dead-man"), tr("Motion only while the dead-man is held"));
  return box;
}

QWidget* InputDock::build_bindings_box() {
  auto* box = new QGroupBox(tr("Bindings"));
  auto* grid = new QGridLayout(box);
  grid->setColumnStretch(1, 1);
  int row = 0;
  for (const DeviceKind kind : kDeviceKinds) {
    const auto k = static_cast<std::size_t>(kind);
    auto* combo = new ScrollSafeComboBox;
    combo->setObjectName(QStringLiteral("input.bindings.") + device_kind_qname(kind));
    combo->setToolTip(tr("Bindings for the %1").arg(device_kind_qname(kind)));
    combo->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    connect(combo, &QComboBox::currentIndexChanged, this,
            [this, kind](int index) { on_combo_activated(kind, index); });
    combos_[k] = combo;
    auto* file = new QLabel;
    file->setObjectName(QStringLiteral("input.bindings_file.") + device_kind_qname(kind));
    file->setForegroundRole(QPalette::PlaceholderText);  // secondary text, tooltip still shown
    file->setWordWrap(true);
    files_[k] = file;
    grid->addWidget(new QLabel(device_kind_label(kind)), row, 0);
    grid->addWidget(combo, row, 1);
    grid->addWidget(file, row + 1, 1);
    row += 2;
  }
  auto* load = new QPushButton(tr("Load Bindings File…"));
  load->setObjectName(QStringLiteral("input.load_bindings"));
  load->setToolTip(
      tr("Bindings from a YAML file (docs/bindings.md); they replace the "
         "bindings of the device kind the file names"));
  connect(load, &QPushButton::clicked, this, &InputDock::open_bindings_file);
  grid->addWidget(load, row, 0, 1, 2);
  return box;
}

// --- bindings --------------------------------------------------------------------------------

void InputDock::log(LogLevel level, const QString& text) const {
  if (hooks_.log) hooks_.log(level, text);
}

void InputDock::report(const QString& title, const QString& text) const {
  if (hooks_.report_error) hooks_.report_error(title, text);
}

const Bindings* InputDock::bindings(DeviceKind kind) const {
  const Slot& s = slot(kind);
  return s.bindings ? &*s.bindings : nullptr;
}

bool InputDock::edited(DeviceKind kind) const { return slot(kind).edited; }

void InputDock::set_bindings(Bindings b, const std::string& file) {
  const DeviceKind kind = b.device;
  editor_->cancel_capture_of(kind, tr("Remap cancelled: the bindings changed"));
  Slot& s = slot(kind);
  s.bindings = std::move(b);
  s.file = file;
  s.edited = false;
  apply(kind);
}

void InputDock::remove_bindings(DeviceKind kind) {
  editor_->cancel_capture_of(kind, tr("Remap cancelled: the bindings changed"));
  slot(kind) = Slot{};
  apply();
}

void InputDock::apply(std::optional<DeviceKind> fallback) {
  std::vector<Bindings> all;
  for (const DeviceKind kind : kDeviceKinds) {
    if (const Bindings* b = bindings(kind)) all.push_back(*b);
  }
  pipeline_->set_bindings(std::move(all));
  rebuild_binding_combos();
  editor_->refresh(fallback);
  Q_EMIT bindings_changed();
}

void InputDock::commit_edit(DeviceKind kind, Bindings b) {
  Slot& s = slot(kind);
  b.source.clear();  // edited: from no file any more (Bindings::source)
  s.bindings = std::move(b);
  s.edited = true;
  apply();
}

bool InputDock::select_shipped(const std::string& name) {
  Expected<Bindings> b = load_shipped_bindings(name);
  if (!b.ok()) {
    const QString diagnostic = qstr(b.error().str());
    log(LogLevel::kError, tr("Could not load bindings: %1").arg(diagnostic));
    report(tr("Could not load bindings"),
           diagnostic + QStringLiteral("\n\n") + tr("The bindings before stay active."));
    rebuild_binding_combos();  // back to what is active
    return false;
  }
  const std::string source = b->source;
  const DeviceKind kind = b->device;
  log(LogLevel::kInfo,
      tr("%1 bindings: %2 (%3)").arg(device_kind_label(kind), qstr(b->name), qstr(source)));
  set_bindings(std::move(b).value(), source);
  return true;
}

bool InputDock::load_bindings_file(const QString& path) {
  Expected<Bindings> b = scs::load_bindings_file(path.toStdString());
  if (!b.ok()) {
    const QString diagnostic = qstr(b.error().str());
    log(LogLevel::kError, tr("Could not load bindings: %1").arg(diagnostic));
    QStringList active;
    for (const DeviceKind kind : kDeviceKinds) {
      if (const Bindings* current = bindings(kind)) {
        active << tr("%1 (%2)").arg(qstr(current->name), device_kind_qname(kind));
      }
    }
    QString text = diagnostic;
    if (!active.isEmpty()) {
      text +=
          QStringLiteral("\n\n") +
          tr("The bindings loaded before stay active: %1.").arg(active.join(QStringLiteral(", ")));
    }
    report(tr("Could not load bindings"), text);
    return false;
  }
  const DeviceKind kind = b->device;
  log(LogLevel::kInfo,
      tr("Loaded %1 bindings '%2' from %3").arg(device_kind_qname(kind), qstr(b->name), path));
  set_bindings(std::move(b).value(), path.toStdString());
  set_edited_kind(kind);
  return true;
}

void InputDock::open_bindings_file() {
  if (!hooks_.open_file) return;
  QSettings settings = app_settings();
  QString dir = settings.value(kLastBindingsDirKey).toString();
  if (dir.isEmpty())
    dir = QDir(default_save_dir()).exists() ? default_save_dir() : qstr(bindings_dir());
  const QString path =
      hooks_.open_file(tr("Load Bindings"), dir, tr("Bindings (*.yaml *.yml);;All files (*)"));
  if (path.isEmpty()) return;
  settings.setValue(kLastBindingsDirKey, QFileInfo(path).absolutePath());
  load_bindings_file(path);
}

QString InputDock::default_save_dir() {
  // GenericConfigLocation is $XDG_CONFIG_HOME, else ~/.config (and a test directory in
  // QStandardPaths' test mode).
  return QStandardPaths::writableLocation(QStandardPaths::GenericConfigLocation) +
         QStringLiteral("/scstudio/bindings");
}

bool InputDock::save_bindings_as() {
  const Bindings* b = bindings(edited_kind());
  if (b == nullptr) {
    report(tr("Could not save bindings"),
           tr("There are no %1 bindings to save.").arg(device_kind_qname(edited_kind())));
    return false;
  }
  if (!hooks_.save_file) return false;
  const QString dir = default_save_dir();
  if (!QDir().mkpath(dir)) {
    log(LogLevel::kWarning, tr("Could not create %1").arg(dir));
  }
  const Slot& s = slot(edited_kind());
  const QString stem =
      s.file.empty() ? file_stem(b->name) : QFileInfo(qstr(s.file)).completeBaseName();
  QString path = hooks_.save_file(tr("Save Bindings As"),
                                  dir + QLatin1Char('/') + stem + QStringLiteral(".yaml"),
                                  tr("Bindings (*.yaml *.yml);;All files (*)"));
  if (path.isEmpty()) return false;
  if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".yaml");
  return save_bindings_to(edited_kind(), path);
}

bool InputDock::save_bindings_to(DeviceKind kind, const QString& path) {
  Slot& s = slot(kind);
  if (!s.bindings) return false;
  const QByteArray yaml = QByteArray::fromStdString(bindings_to_yaml(*s.bindings));
  QSaveFile file(path);
  const bool ok = file.open(QIODevice::WriteOnly | QIODevice::Text) &&
                  file.write(yaml) == yaml.size() && file.commit();
  if (!ok) {
    const QString text = tr("Could not save bindings to %1: %2").arg(path, file.errorString());
    log(LogLevel::kError, text);
    report(tr("Could not save bindings"), text);
    return false;
  }
  s.file = path.toStdString();
  s.bindings->source = s.file;
  s.edited = false;
  log(LogLevel::kInfo, tr("Saved %1 bindings '%2' to %3")
                           .arg(device_kind_qname(kind), qstr(s.bindings->name), path));
  apply();
  return true;
}

void InputDock::rebuild_binding_combos() {
  for (const DeviceKind kind : kDeviceKinds) {
    const auto k = static_cast<std::size_t>(kind);
    QComboBox* combo = combos_[k];
    const QSignalBlocker blocker(combo);
    combo->clear();
    combo->addItem(tr("(none)"), kNone);
    const Slot& s = slot(kind);
    int current = 0;
    for (const Shipped& shipped : shipped_) {
      if (shipped.bindings.device != kind) continue;
      combo->addItem(tr("%1 (%2)").arg(qstr(shipped.bindings.name), qstr(shipped.name)),
                     kShippedPrefix + qstr(shipped.name));
      if (s.bindings && !s.edited && s.file == shipped.bindings.source)
        current = combo->count() - 1;
    }
    if (s.bindings && current == 0) {
      combo->addItem(
          s.edited ? tr("%1 (edited)").arg(qstr(s.bindings->name)) : qstr(s.bindings->name),
          kCurrent);
      current = combo->count() - 1;
    }
    combo->setCurrentIndex(current);

    QLabel* file = files_[k];
    if (!s.bindings) {
      file->setText(tr("not bound"));
      file->setToolTip(QString());
    } else {
      QString text = s.file.empty() ? tr("built in") : QFileInfo(qstr(s.file)).fileName();
      if (s.edited) text += tr(" — edited, not saved");
      file->setText(text);
      file->setToolTip(qstr(s.file));
    }
  }
}

void InputDock::on_combo_activated(DeviceKind kind, int index) {
  QComboBox* combo = combos_[static_cast<std::size_t>(kind)];
  if (index < 0) return;
  const QString choice = combo->itemData(index).toString();
  if (choice == kNone) {
    if (bindings(kind) != nullptr) {
      log(LogLevel::kInfo, tr("%1: no bindings").arg(device_kind_label(kind)));
      remove_bindings(kind);
    }
  } else if (choice.startsWith(kShippedPrefix)) {
    select_shipped(choice.mid(kShippedPrefix.size()).toStdString());
  }
}

void InputDock::hideEvent(QHideEvent* event) {
  editor_->cancel_capture();
  QWidget::hideEvent(event);
}

// --- live state ------------------------------------------------------------------------------

void InputDock::update_status(const InputStatus& status) {
  last_status_ = status;
  editor_->update_frame(status.frame);
  update_devices(status.frame);
  update_live(status.frame);
  update_command(status.command);
}

void InputDock::update_devices(const InputFrame& frame) {
  std::string signature;
  for (const DeviceState& d : frame.devices) {
    signature += std::to_string(d.id) + '/' + device_kind_name(d.kind) + '/' + d.name + '\n';
  }
  if (signature == listed_signature_) return;
  listed_signature_ = signature;
  const QTreeWidgetItem* current = devices_->currentItem();
  const int keep = current != nullptr ? current->data(0, Qt::UserRole).toInt() : -1;
  const QSignalBlocker blocker(devices_);
  devices_->clear();
  listed_ids_.clear();
  QTreeWidgetItem* select = nullptr;
  for (const DeviceState& d : frame.devices) {
    auto* item = new QTreeWidgetItem(devices_,
                                     {qstr(d.name), device_kind_qname(d.kind),
                                      d.id == kKeyboardDeviceId ? tr("—") : QString::number(d.id)});
    item->setData(0, Qt::UserRole, d.id);
    item->setToolTip(0, tr("%1, id %2").arg(qstr(d.name)).arg(d.id));
    listed_ids_.push_back(d.id);
    if (d.id == keep || select == nullptr) select = item;
  }
  if (select != nullptr) devices_->setCurrentItem(select);
  devices_note_->setVisible(frame.devices.empty());
}

void InputDock::update_live(const InputFrame& frame) {
  const QTreeWidgetItem* item = devices_->currentItem();
  const DeviceState* d =
      item != nullptr ? frame.find(item->data(0, Qt::UserRole).toInt()) : nullptr;
  const std::size_t n_axes = d != nullptr ? d->axes.size() : 0;
  const int id = d != nullptr ? d->id : -1;
  if (id != axes_device_ || n_axes != axis_bars_.size()) {
    for (QLabel* l : axis_labels_) delete l;
    for (QProgressBar* b : axis_bars_) delete b;
    axis_labels_.clear();
    axis_bars_.clear();
    for (std::size_t i = 0; i < n_axes; ++i) {
      auto* label = new QLabel(qstr(axis_name(*d, static_cast<int>(i))));
      auto* bar = new QProgressBar;
      bar->setObjectName(QStringLiteral("input.axis.%1").arg(i));
      bar->setRange(-1000, 1000);
      bar->setTextVisible(true);
      bar->setMaximumHeight(16);
      axes_layout_->addWidget(label, static_cast<int>(i), 0);
      axes_layout_->addWidget(bar, static_cast<int>(i), 1);
      axis_labels_.push_back(label);
      axis_bars_.push_back(bar);
    }
    axes_device_ = id;
  }
  if (d == nullptr) {
    live_title_->setText(tr("Live: no device selected"));
    pressed_->setText(QString());
    return;
  }
  live_title_->setText(tr("Live: %1").arg(qstr(d->name)));
  for (std::size_t i = 0; i < n_axes; ++i) {
    const double v = std::clamp(static_cast<double>(d->axes[i]), -1.0, 1.0);
    axis_bars_[i]->setValue(static_cast<int>(std::lround(v * 1000.0)));
    axis_bars_[i]->setFormat(
        QStringLiteral("%1%2").arg(v >= 0.0 ? QStringLiteral("+") : QString()).arg(v, 0, 'f', 2));
  }
  QStringList down;
  if (d->kind == DeviceKind::kKeyboard) {
    for (const std::string& k : d->keys) down << qstr(k);
  } else {
    for (std::size_t i = 0; i < d->buttons.size(); ++i) {
      if (d->buttons[i] != 0) down << qstr(button_name(*d, static_cast<int>(i)));
    }
  }
  pressed_->setText(
      tr("Pressed: %1").arg(down.isEmpty() ? tr("none") : down.join(QStringLiteral(", "))));
}

void InputDock::update_command(const InputCommand& command) {
  command_x_->setText(vector_text(command.x));
  command_c_->setText(vector_text(command.c));
  command_rotation_->setText(vector_text(command.rotation));
  QStringList held;
  for (int a = 0; a < kActionCount; ++a) {
    if (command.held[static_cast<std::size_t>(a)])
      held << QString::fromLatin1(action_name(static_cast<Action>(a)));
  }
  for (int a = 0; a < kDiscreteActionCount; ++a) {
    if (command.discrete_held[static_cast<std::size_t>(a)]) {
      held << QString::fromLatin1(discrete_action_name(static_cast<DiscreteAction>(a)));
    }
  }
  command_held_->setText(held.isEmpty() ? tr("none") : held.join(QStringLiteral(", ")));
  QStringList deadmen;
  for (const DeviceKind kind : kDeviceKinds) {
    const Bindings* b = bindings(kind);
    if (b != nullptr && b->deadman) deadmen << qstr(b->deadman->control);
  }
  if (deadmen.isEmpty()) {
    command_deadman_->setText(tr("not bound"));
  } else if (command.deadman_blocked) {
    command_deadman_->setText(
        tr("released (%1): motion blocked").arg(deadmen.join(QStringLiteral(", "))));
  } else {
    command_deadman_->setText(tr("held (%1)").arg(deadmen.join(QStringLiteral(", "))));
  }
}

QString InputDock::device_summary(const InputStatus& status) const {
  QStringList parts;
  for (const DeviceKind kind : kDeviceKinds) {
    const Bindings* b = bindings(kind);
    if (b == nullptr) continue;
    if (const DeviceState* d = status.frame.first(kind)) {
      parts << tr("%1 (%2)").arg(qstr(d->name), qstr(b->name));
    } else {
      parts << tr("no %1").arg(device_kind_qname(kind));
    }
  }
  return parts.isEmpty() ? tr("no bindings") : parts.join(QStringLiteral(" · "));
}

QString InputDock::bindings_summary() const {
  QStringList lines;
  for (const DeviceKind kind : kDeviceKinds) {
    const Slot& s = slot(kind);
    if (!s.bindings) continue;
    QString line = tr("%1: %2 — %3")
                       .arg(device_kind_label(kind), qstr(s.bindings->name),
                            s.file.empty() ? tr("built in") : qstr(s.file));
    if (s.edited) line += tr(" (edited, not saved)");
    lines << line;
  }
  return lines.isEmpty() ? tr("No bindings: input devices do not move the robot")
                         : lines.join(QLatin1Char('\n'));
}

}  // namespace scs::ui
