#pragma once
// The Input dock: connected devices, the live state of one of them, the command the
// bindings make of it, the active bindings (one per device kind: shipped ones or a file)
// and an editor that remaps a channel to the next control the user moves.
//
// Threads: everything here reads InputPipeline::status() snapshots handed in by the
// window's input timer; the dock never touches a device (no SDL call on the UI thread).
// Changed bindings go to the pipeline with set_bindings(), which the sim thread picks up
// at its next tick.
#include <QString>
#include <QWidget>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/input/bindings.h"
#include "core/input/input_pipeline.h"
#include "ui/binding_editor.h"
#include "ui/log_view.h"

class QComboBox;
class QGridLayout;
class QLabel;
class QProgressBar;
class QTreeWidget;

namespace scs::ui {

class InputDock : public QWidget {
  Q_OBJECT

 public:
  // What the dock needs from its window: the log, the error dialog and the file dialogs
  // (the window's, so tests replace them there).
  struct Hooks {
    std::function<void(LogLevel, const QString&)> log;
    std::function<void(const QString& title, const QString& text)> report_error;
    // (caption, dir or suggested file, filter) -> path; empty = cancelled.
    std::function<QString(const QString&, const QString&, const QString&)> open_file;
    std::function<QString(const QString&, const QString&, const QString&)> save_file;
  };

  static constexpr int kRefreshIntervalMs = 33;  // ~30 Hz, from the window's input timer

  InputDock(std::shared_ptr<InputPipeline> pipeline, Hooks hooks, QWidget* parent = nullptr);
  ~InputDock() override;

  // --- bindings: one per device kind -------------------------------------------------------
  // Replaces the bindings of b.device and applies all of them to the pipeline. `file` is
  // where they came from ("" = built in).
  void set_bindings(Bindings b, const std::string& file);
  void remove_bindings(DeviceKind kind);
  // null if `kind` has none.
  [[nodiscard]] const Bindings* bindings(DeviceKind kind) const;
  // Edited since loaded or saved.
  [[nodiscard]] bool edited(DeviceKind kind) const;
  // A shipped bindings file by name ("keyboard"); on failure the error is reported and
  // logged and the bindings before stay.
  bool select_shipped(const std::string& name);
  // A bindings file. Errors (`file:line:col: ...`) are reported and logged, and the
  // bindings of that device kind before stay active.
  bool load_bindings_file(const QString& path);
  // "Load Bindings File…": asks the window's file chooser, then load_bindings_file().
  void open_bindings_file();
  // "Save As…" for the edited kind: asks for a file (in default_save_dir(), created if
  // missing) and writes bindings_to_yaml(). Failures are reported and logged.
  bool save_bindings_as();
  bool save_bindings_to(DeviceKind kind, const QString& path);
  // $XDG_CONFIG_HOME/scstudio/bindings (~/.config/scstudio/bindings).
  [[nodiscard]] static QString default_save_dir();

  // --- editor (ui/binding_editor.h) --------------------------------------------------------
  [[nodiscard]] BindingEditor& editor() const { return *editor_; }
  [[nodiscard]] DeviceKind edited_kind() const { return editor_->edited_kind(); }
  void set_edited_kind(DeviceKind kind) { editor_->set_edited_kind(kind); }
  [[nodiscard]] const std::vector<BindingRow>& rows() const { return editor_->rows(); }
  bool select_row(const std::string& label) { return editor_->select_row(label); }
  void start_capture() { editor_->start_capture(); }
  void cancel_capture() { editor_->cancel_capture(); }
  [[nodiscard]] bool capturing() const { return editor_->capturing(); }
  void clear_selected() { editor_->clear_selected(); }

  // --- live state --------------------------------------------------------------------------
  // The window's input timer hands in each new status (also feeds the editor's capture).
  void update_status(const InputStatus& status);
  // Status bar text: the bound devices ("Keyboard (Default keyboard) · no gamepad") and a
  // longer tooltip with the bindings' files.
  [[nodiscard]] QString device_summary(const InputStatus& status) const;
  [[nodiscard]] QString bindings_summary() const;

 Q_SIGNALS:
  // After any change of the active bindings (applied to the pipeline already).
  void bindings_changed();
  // A capture bound a control (row label, control name).
  void control_remapped(const QString& row, const QString& control);

 protected:
  // A capture nobody can see (dock closed) would swallow keys: it ends.
  void hideEvent(QHideEvent* event) override;

 private:
  struct Slot {
    std::optional<Bindings> bindings;
    std::string file;     // where they came from (loaded or saved)
    bool edited = false;  // changed since
  };
  struct Shipped {
    std::string name;  // file stem
    Bindings bindings;
  };

  QWidget* build_devices_box();
  QWidget* build_command_box();
  QWidget* build_bindings_box();
  Slot& slot(DeviceKind kind) { return slots_[static_cast<std::size_t>(kind)]; }
  const Slot& slot(DeviceKind kind) const { return slots_[static_cast<std::size_t>(kind)]; }
  // The bindings to the pipeline, the choosers and the editor again; `fallback` is the
  // kind the editor edits if its own has no bindings any more.
  void apply(std::optional<DeviceKind> fallback = std::nullopt);
  // The editor's remapped or cleared copy of a kind's bindings: kept as edited, applied.
  void commit_edit(DeviceKind kind, Bindings b);
  void rebuild_binding_combos();
  void on_combo_activated(DeviceKind kind, int index);
  void update_devices(const InputFrame& frame);
  void update_live(const InputFrame& frame);
  void update_command(const InputCommand& command);
  void log(LogLevel level, const QString& text) const;
  void report(const QString& title, const QString& text) const;

  std::shared_ptr<InputPipeline> pipeline_;
  Hooks hooks_;
  std::array<Slot, 3> slots_;
  std::vector<Shipped> shipped_;
  InputStatus last_status_;

  // Devices and their live state.
  QTreeWidget* devices_ = nullptr;
  QLabel* devices_note_ = nullptr;
  std::vector<int> listed_ids_;  // ids in devices_, in order
  std::string listed_signature_;
  QGridLayout* axes_layout_ = nullptr;
  std::vector<QLabel*> axis_labels_;
  std::vector<QProgressBar*> axis_bars_;
  int axes_device_ = -1;
  QLabel* live_title_ = nullptr;
  QLabel* pressed_ = nullptr;
  // The command.
  QLabel* command_x_ = nullptr;
  QLabel* command_c_ = nullptr;
  QLabel* command_rotation_ = nullptr;
  QLabel* command_held_ = nullptr;
  QLabel* command_deadman_ = nullptr;
  // Bindings.
  std::array<QComboBox*, 3> combos_{};
  std::array<QLabel*, 3> files_{};
  BindingEditor* editor_ = nullptr;
};

}  // namespace scs::ui
