#pragma once
// Qt key events -> SDL scancode names ("W", "Left Shift", "Keypad 8", "PageUp"), the key
// names of bindings files and of KeyboardState (core/input/input_frame.h).
//
// SDL names physical keys (scancodes), so a binding means the same key position on every
// layout, as in SDL itself: "W" is the key right of Q on a US keyboard, where an AZERTY
// keyboard has its Z. On the X11 and Wayland platforms the event's native scan code (the
// XKB keycode, evdev code + 8) says which physical key it was, including left and right
// modifiers; elsewhere (the offscreen platform of the tests, synthesized events) the Qt key
// is mapped as a US layout would place it, Shift undone ("!" is "1") and the keypad
// modifier giving "Keypad ..." names.
#include <Qt>
#include <QtGlobal>
#include <string>

class QKeyEvent;

namespace scs::ui {

// The SDL scancode name of the key of `event`; empty for keys SDL or this table does not
// name (media keys, dead keys, ...).
[[nodiscard]] std::string sdl_key_name(const QKeyEvent& event);

// The parts, for tests and for platforms that give no usable scan code.
// `native_virtual_key` is the X keysym where the platform gives one (it tells Shift_L from
// Shift_R); 0 = unknown, the left key then.
[[nodiscard]] std::string sdl_key_name_from_qt_key(int qt_key, Qt::KeyboardModifiers modifiers,
                                                   quint32 native_virtual_key = 0);
// From an XKB keycode (X11, Wayland: evdev code + 8); empty if unknown.
[[nodiscard]] std::string sdl_key_name_from_xkb_keycode(quint32 keycode);
// Whether this platform's native scan codes are XKB keycodes ("xcb", "wayland...").
[[nodiscard]] bool platform_has_xkb_keycodes();

}  // namespace scs::ui
