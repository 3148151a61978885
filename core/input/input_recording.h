#pragma once
// The exact InputFrame stream of a run, saved and replayed (`scstudio run --record F`,
// `scstudio run --input F`). Replaying it through the same bindings on the same robot,
// scene and seed gives the same trajectory bit for bit: the control loop is
// deterministic and a frame is all the input a tick sees.
//
// Format (JSON Lines, docs/input-recording.md):
//   {"format":"scstudio-input","version":1,"dt_s":0.001,"robot":"panda","scene":"table",
//    "seed":1,"bindings":["<yaml>", ...]}
//   {"tick":0,"devices":[...],"events":[...]}      only ticks whose frame changed
//   ...
//   {"end_tick":5000}                              ticks recorded in all
// Axis values are floats, written with round-trip precision.
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/input/input_frame.h"
#include "core/input/input_source.h"

namespace scs {

struct RecordingHeader {
  double dt_s = 0.001;
  std::string robot;
  std::string scene;
  std::int64_t seed = 1;
  std::vector<std::string> bindings_yaml;   // the bindings the run used, as YAML text
  std::vector<std::string> templates_yaml;  // the SCTs it ran, in order, as YAML text
};

class InputRecorder {
 public:
  // Opens (truncates) `path` and writes the header.
  [[nodiscard]] static Expected<std::unique_ptr<InputRecorder>> open(const std::string& path,
                                                                     const RecordingHeader& header);
  ~InputRecorder();  // finish()es
  InputRecorder(const InputRecorder&) = delete;
  InputRecorder& operator=(const InputRecorder&) = delete;

  // Frames in tick order, one per tick. Unchanged frames are not written.
  void write(const InputFrame& frame);
  // Writes the end line and closes. False (with error()) if the disk said no.
  bool finish();
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::int64_t ticks() const { return end_tick_; }

 private:
  InputRecorder() = default;
  std::string path_;
  std::ofstream out_;
  InputFrame last_;
  bool have_last_ = false;
  std::int64_t end_tick_ = 0;
  bool finished_ = false;
  std::string error_;
};

struct InputRecording {
  RecordingHeader header;
  std::vector<InputFrame> frames;  // changed frames, ascending tick
  std::int64_t end_tick = 0;       // ticks in the run
};

// Errors name the file and line ("rec.jsonl:7: bad axis value (devices[0].axes[2])").
[[nodiscard]] Expected<InputRecording> load_input_recording(const std::string& path);

// Replays a recording as the only input source: each tick gets the last recorded frame at
// or before it (events only on their own tick).
class InputPlayback final : public InputSource {
 public:
  explicit InputPlayback(std::shared_ptr<const InputRecording> recording);
  void poll(std::int64_t tick, double t_s, InputFrame& frame) override;
  [[nodiscard]] const InputRecording& recording() const { return *recording_; }

 private:
  std::shared_ptr<const InputRecording> recording_;
  std::size_t next_ = 0;  // first frame not yet reached
};

}  // namespace scs
