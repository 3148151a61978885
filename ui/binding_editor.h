#pragma once
// The Input dock's "Binding Editor" box: the channels of one device kind's bindings in a
// table, and the capture that remaps the selected channel to the next control the user
// moves (a key, a button, an axis past half way; Esc cancels).
//
// The editor owns no bindings: it reads them from its host (the Input dock) and hands an
// edited copy back, which the host marks edited and applies to the pipeline. While a
// capture runs, every key press in the application is its answer, not a shortcut and not
// teleoperation (an application-wide event filter).
#include <QGroupBox>
#include <QString>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/input/bindings.h"
#include "core/input/input_pipeline.h"
#include "ui/binding_edit.h"
#include "ui/log_view.h"

class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace scs::ui {

// The device kinds the Input dock binds, in the order it shows them.
inline constexpr std::array<DeviceKind, 3> kDeviceKinds = {
    DeviceKind::kGamepad, DeviceKind::kJoystick, DeviceKind::kKeyboard};

// "Gamepad", "Joystick", "Keyboard" (translated), as the Input dock labels device kinds.
[[nodiscard]] QString device_kind_label(DeviceKind kind);
// "gamepad", "joystick", "keyboard": the untranslated name (object names, file kinds, logs).
[[nodiscard]] QString device_kind_qname(DeviceKind kind);

class BindingEditor : public QGroupBox {
  Q_OBJECT

 public:
  struct Host {
    // The bindings of a kind, or null.
    std::function<const Bindings*(DeviceKind)> bindings;
    // An edited copy of a kind's bindings (remapped or cleared channel) to keep and apply.
    std::function<void(DeviceKind, Bindings)> commit;
    // "Save As…" of the edited kind.
    std::function<void()> save_as;
    std::function<void(LogLevel, const QString&)> log;
  };

  explicit BindingEditor(Host host, QWidget* parent = nullptr);
  ~BindingEditor() override;

  [[nodiscard]] DeviceKind edited_kind() const { return edited_kind_; }
  void set_edited_kind(DeviceKind kind);
  [[nodiscard]] const std::vector<BindingRow>& rows() const { return rows_; }
  // Selects the row with this label ("pause", "x1 +"); false if there is none.
  bool select_row(const std::string& label);

  // Capture mode for the selected row: the next control of a device of the edited kind
  // that goes down (or an axis moved past half way) is bound to it; Esc cancels.
  void start_capture();
  void cancel_capture();
  [[nodiscard]] bool capturing() const { return capture_.active(); }
  // Ends a capture of `kind` (its bindings were replaced under it), saying why.
  void cancel_capture_of(DeviceKind kind, const QString& message);
  // Unbinds the selected row.
  void clear_selected();

  // After the host's bindings changed: the kind chooser and the table again. If the
  // edited kind has no bindings any more, `fallback` (if bound) or the first bound kind
  // is edited instead.
  void refresh(std::optional<DeviceKind> fallback = std::nullopt);
  // Each new input frame (feeds a running capture).
  void update_frame(const InputFrame& frame);

 Q_SIGNALS:
  // A capture bound a control (row label, control name).
  void control_remapped(const QString& row, const QString& control);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
  // A capture nobody can see (dock closed) would swallow keys: it ends.
  void hideEvent(QHideEvent* event) override;

 private:
  void rebuild_kind_combo();
  void rebuild_table();
  void finish_capture(const CapturedControl& control);
  void end_capture(const QString& message);
  [[nodiscard]] int selected_row() const;
  [[nodiscard]] const Bindings* edited() const { return host_.bindings(edited_kind_); }

  Host host_;
  DeviceKind edited_kind_ = DeviceKind::kKeyboard;
  std::vector<BindingRow> rows_;
  ControlCapture capture_;
  int capture_row_ = -1;
  InputFrame last_frame_;

  QComboBox* kind_combo_ = nullptr;
  QTableWidget* table_ = nullptr;
  QPushButton* remap_ = nullptr;
  QPushButton* clear_ = nullptr;
  QPushButton* save_ = nullptr;
  QLabel* capture_label_ = nullptr;
};

}  // namespace scs::ui
