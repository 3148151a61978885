#pragma once
// Gamepads and joysticks through SDL2's GameController API: hot-plug, the community
// mapping database format (a bundled default file and an optional user file, added line by
// line so a bad line is reported as FILE:LINE and the rest still loads), and raw
// axes/buttons for joysticks SDL has no mapping for.
//
// All SDL calls happen in create(), poll() and the destructor; poll() must not run on two
// threads at once (the pipeline calls it from the ticking thread only). Hot-plug shows on
// the first poll after it happens. SDL is initialised without its signal handlers, so
// Ctrl-C still ends a headless run.
#include <memory>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/input/input_source.h"

namespace scs {

struct SdlGamepadOptions {
  // Mapping files in SDL_GameControllerDB format, loaded in order (later ones win).
  // A missing file is skipped silently only if it is optional (the user file).
  std::string default_mapping_file;  // "" = default_mapping_path()
  std::string user_mapping_file;     // "" = user_mapping_path(); missing is fine
};

class SdlGamepadSource final : public InputSource {
 public:
  // Initialises SDL's joystick and game-controller subsystems. Fails (with SDL's reason)
  // only if SDL cannot start; a bad mapping file is a message, not a failure.
  [[nodiscard]] static Expected<std::unique_ptr<SdlGamepadSource>> create(
      const SdlGamepadOptions& options = {});
  ~SdlGamepadSource() override;
  SdlGamepadSource(const SdlGamepadSource&) = delete;
  SdlGamepadSource& operator=(const SdlGamepadSource&) = delete;

  void poll(std::int64_t tick, double t_s, InputFrame& frame) override;

  // Informational and warning lines since the last call, oldest first; thread-safe
  // ("mappings: 12 from FILE", with "; 2 of them name elements SDL 2.26.5 does not know,
  // which it ignores: misc2 (2)" when newer SDLs' elements are in it,
  // "FILE:3: not a mapping (expected GUID,name,mappings),
  // skipped", "connected 'Pad' (gamepad, id 2)", "disconnected 'Pad' (gamepad, id 2)").
  // A joystick without a mapping is announced with the GUID to write one for.
  [[nodiscard]] std::vector<std::string> take_messages();
  [[nodiscard]] int mappings_loaded() const { return mappings_loaded_; }

  // assets/input/gamecontrollerdb.txt
  [[nodiscard]] static std::string default_mapping_path();
  // $XDG_CONFIG_HOME/scstudio/gamecontrollerdb.txt (or ~/.config/...)
  [[nodiscard]] static std::string user_mapping_path();

 private:
  struct Impl;
  SdlGamepadSource();
  std::unique_ptr<Impl> impl_;
  int mappings_loaded_ = 0;
};

}  // namespace scs
