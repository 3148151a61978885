// Input benchmarks: one control tick of input with an SDL virtual gamepad (poll SDL, map
// the shipped gamepad + keyboard bindings, merge, publish), and the mapping alone.
// Each pipeline step first moves the virtual stick, then checks that the command of that
// same step shows the new value: device event -> command within one tick.
#include <SDL.h>
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "core/input/bindings.h"
#include "core/input/input_mapper.h"
#include "core/input/input_pipeline.h"
#include "core/input/input_source.h"
#include "core/input/sdl_gamepad.h"

namespace scs {
namespace {

// Well outside the shipped dead-zone and past the discrete actions' half-way threshold.
constexpr Sint16 kStick = 24000;

AxisBinding analog(const std::string& control, bool invert = false) {
  AxisBinding b;
  b.axis = ControlRef{control};
  b.invert = invert;
  return b;
}

// The shipped bindings, or (if they cannot be loaded) equivalent ones built here.
Bindings gamepad_bindings() {
  if (Expected<Bindings> b = load_shipped_bindings("gamepad"); b.ok()) return b.value();
  Bindings b;
  b.name = "Bench gamepad";
  b.device = DeviceKind::kGamepad;
  b.deadzone = 0.12;
  b.curve.kind = ResponseCurve::Kind::kPower;
  b.x = {analog("lefty", true), analog("leftx", true), analog("righty", true)};
  b.actions[static_cast<int>(Action::kGripperOpen)] = ControlRef{"a"};
  return b;
}

Bindings keyboard_bindings() {
  if (Expected<Bindings> b = load_shipped_bindings("keyboard"); b.ok()) return b.value();
  Bindings b;
  b.name = "Bench keyboard";
  b.device = DeviceKind::kKeyboard;
  AxisBinding ws, ad, rf;
  ws.positive = ControlRef{"W"};
  ws.negative = ControlRef{"S"};
  ad.positive = ControlRef{"A"};
  ad.negative = ControlRef{"D"};
  rf.positive = ControlRef{"R"};
  rf.negative = ControlRef{"F"};
  b.x = {ws, ad, rf};
  return b;
}

void BM_InputPipelineStepWithVirtualGamepad(benchmark::State& state) {
  SdlGamepadOptions options;
  options.user_mapping_file = "/nonexistent/scstudio-bench/gamecontrollerdb.txt";
  Expected<std::unique_ptr<SdlGamepadSource>> created = SdlGamepadSource::create(options);
  if (!created.ok()) {
    state.SkipWithError(created.error().str().c_str());
    return;
  }
  const std::shared_ptr<SdlGamepadSource> source = std::move(created.value());
  for (int i = 0; i < SDL_NumJoysticks(); ++i) {
    if (!SDL_JoystickIsVirtual(i)) {
      state.SkipWithError("a real joystick is connected; the bindings would read it");
      return;
    }
  }

  SDL_VirtualJoystickDesc desc;
  SDL_zero(desc);
  desc.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
  desc.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
  desc.naxes = 6;
  desc.nbuttons = 15;
  desc.name = "Bench Pad";
  const int index = SDL_JoystickAttachVirtualEx(&desc);
  const SDL_JoystickID pad_id = index >= 0 ? SDL_JoystickGetDeviceInstanceID(index) : -1;
  SDL_Joystick* pad = index >= 0 ? SDL_JoystickOpen(index) : nullptr;
  if (!pad) {
    state.SkipWithError((std::string("virtual gamepad: ") + SDL_GetError()).c_str());
    return;
  }

  const auto keyboard = std::make_shared<KeyboardState>();
  InputPipeline pipeline;
  pipeline.add_source(source);
  pipeline.add_source(keyboard);
  pipeline.set_bindings({gamepad_bindings(), keyboard_bindings()});

  // What x is with the stick at +kStick and at -kStick (whatever the bindings make of it).
  std::int64_t tick = 0;
  const auto step = [&] {
    const std::int64_t t = tick++;
    return pipeline.step(t, 0.001 * static_cast<double>(t));
  };
  (void)step();  // connects the pad
  SDL_JoystickSetVirtualAxis(pad, SDL_CONTROLLER_AXIS_LEFTX, kStick);
  const Eigen::Vector3d x_plus = step().x;
  SDL_JoystickSetVirtualAxis(pad, SDL_CONTROLLER_AXIS_LEFTX, -kStick);
  const Eigen::Vector3d x_minus = step().x;
  if (x_plus == x_minus) {
    state.SkipWithError("the gamepad bindings do not map leftx to x");
  } else {
    bool plus = true;
    for (auto _ : state) {
      SDL_JoystickSetVirtualAxis(pad, SDL_CONTROLLER_AXIS_LEFTX, plus ? kStick : -kStick);
      const InputCommand command = step();
      if (command.x != (plus ? x_plus : x_minus)) {
        state.SkipWithError("the stick's new value is not in the command of the same step");
        break;
      }
      benchmark::DoNotOptimize(command.x.data());
      plus = !plus;
    }
  }
  SDL_JoystickClose(pad);
  for (int i = 0; i < SDL_NumJoysticks(); ++i) {
    if (SDL_JoystickGetDeviceInstanceID(i) == pad_id) SDL_JoystickDetachVirtual(i);
  }
}
BENCHMARK(BM_InputPipelineStepWithVirtualGamepad)->Unit(benchmark::kMicrosecond);

void BM_InputMapperApply(benchmark::State& state) {
  InputMapper mapper(gamepad_bindings());
  InputFrame frame;
  DeviceState pad;
  pad.id = 1;
  pad.kind = DeviceKind::kGamepad;
  pad.name = "Bench Pad";
  pad.axes.assign(kGamepadAxisCount, 0.0f);
  pad.buttons.assign(kGamepadButtonCount, 0);
  frame.devices.push_back(pad);
  bool plus = true;
  for (auto _ : state) {
    frame.devices[0].axes[0] = plus ? 0.7f : -0.7f;
    frame.devices[0].buttons[0] = plus ? 1 : 0;
    const InputCommand command = mapper.apply(frame);
    benchmark::DoNotOptimize(command.x.data());
    ++frame.tick;
    plus = !plus;
  }
}
BENCHMARK(BM_InputMapperApply)->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace scs
