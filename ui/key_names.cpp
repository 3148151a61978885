#include "ui/key_names.h"

#include <QGuiApplication>
#include <QKeyEvent>
#include <utility>

namespace scs::ui {

namespace {

// X keysyms of the right-hand modifiers (X11/keysymdef.h), for Qt keys that do not say.
constexpr quint32 kXkShiftR = 0xffe2;
constexpr quint32 kXkControlR = 0xffe4;
constexpr quint32 kXkMetaR = 0xffe8;
constexpr quint32 kXkAltR = 0xffea;
constexpr quint32 kXkSuperR = 0xffec;

// Linux evdev key codes (linux/input-event-codes.h) -> SDL scancode names, as SDL's own
// Linux table (src/events/scancodes_linux.h) pairs them. XKB keycodes are these + 8.
constexpr std::pair<quint32, const char*> kEvdevNames[] = {
    {1, "Escape"},
    {2, "1"},
    {3, "2"},
    {4, "3"},
    {5, "4"},
    {6, "5"},
    {7, "6"},
    {8, "7"},
    {9, "8"},
    {10, "9"},
    {11, "0"},
    {12, "-"},
    {13, "="},
    {14, "Backspace"},
    {15, "Tab"},
    {16, "Q"},
    {17, "W"},
    {18, "E"},
    {19, "R"},
    {20, "T"},
    {21, "Y"},
    {22, "U"},
    {23, "I"},
    {24, "O"},
    {25, "P"},
    {26, "["},
    {27, "]"},
    {28, "Return"},
    {29, "Left Ctrl"},
    {30, "A"},
    {31, "S"},
    {32, "D"},
    {33, "F"},
    {34, "G"},
    {35, "H"},
    {36, "J"},
    {37, "K"},
    {38, "L"},
    {39, ";"},
    {40, "'"},
    {41, "`"},
    {42, "Left Shift"},
    {43, "\\"},
    {44, "Z"},
    {45, "X"},
    {46, "C"},
    {47, "V"},
    {48, "B"},
    {49, "N"},
    {50, "M"},
    {51, ","},
    {52, "."},
    {53, "/"},
    {54, "Right Shift"},
    {55, "Keypad *"},
    {56, "Left Alt"},
    {57, "Space"},
    {58, "CapsLock"},
    {59, "F1"},
    {60, "F2"},
    {61, "F3"},
    {62, "F4"},
    {63, "F5"},
    {64, "F6"},
    {65, "F7"},
    {66, "F8"},
    {67, "F9"},
    {68, "F10"},
    {69, "Numlock"},
    {70, "ScrollLock"},
    {71, "Keypad 7"},
    {72, "Keypad 8"},
    {73, "Keypad 9"},
    {74, "Keypad -"},
    {75, "Keypad 4"},
    {76, "Keypad 5"},
    {77, "Keypad 6"},
    {78, "Keypad +"},
    {79, "Keypad 1"},
    {80, "Keypad 2"},
    {81, "Keypad 3"},
    {82, "Keypad 0"},
    {83, "Keypad ."},
    {87, "F11"},
    {88, "F12"},
    {96, "Keypad Enter"},
    {97, "Right Ctrl"},
    {98, "Keypad /"},
    {99, "PrintScreen"},
    {100, "Right Alt"},
    {102, "Home"},
    {103, "Up"},
    {104, "PageUp"},
    {105, "Left"},
    {106, "Right"},
    {107, "End"},
    {108, "Down"},
    {109, "PageDown"},
    {110, "Insert"},
    {111, "Delete"},
    {113, "Mute"},
    {114, "VolumeDown"},
    {115, "VolumeUp"},
    {117, "Keypad ="},
    {119, "Pause"},
    {121, "Keypad ,"},
    {125, "Left GUI"},
    {126, "Right GUI"},
    {127, "Application"},
    {183, "F13"},
    {184, "F14"},
    {185, "F15"},
    {186, "F16"},
    {187, "F17"},
    {188, "F18"},
    {189, "F19"},
    {190, "F20"},
    {191, "F21"},
    {192, "F22"},
    {193, "F23"},
    {194, "F24"},
};

constexpr quint32 kXkbOffset = 8;  // XKB keycode = evdev code + 8

// Keys the numeric keypad sends with NumLock off, as the keypad digit SDL names.
const char* keypad_name(int key) {
  switch (key) {
    case Qt::Key_0:
    case Qt::Key_Insert:
      return "Keypad 0";
    case Qt::Key_1:
    case Qt::Key_End:
      return "Keypad 1";
    case Qt::Key_2:
    case Qt::Key_Down:
      return "Keypad 2";
    case Qt::Key_3:
    case Qt::Key_PageDown:
      return "Keypad 3";
    case Qt::Key_4:
    case Qt::Key_Left:
      return "Keypad 4";
    case Qt::Key_5:
    case Qt::Key_Clear:
      return "Keypad 5";
    case Qt::Key_6:
    case Qt::Key_Right:
      return "Keypad 6";
    case Qt::Key_7:
    case Qt::Key_Home:
      return "Keypad 7";
    case Qt::Key_8:
    case Qt::Key_Up:
      return "Keypad 8";
    case Qt::Key_9:
    case Qt::Key_PageUp:
      return "Keypad 9";
    case Qt::Key_Period:
    case Qt::Key_Delete:
      return "Keypad .";
    case Qt::Key_Comma:
      return "Keypad ,";
    case Qt::Key_Plus:
      return "Keypad +";
    case Qt::Key_Minus:
      return "Keypad -";
    case Qt::Key_Asterisk:
      return "Keypad *";
    case Qt::Key_Slash:
      return "Keypad /";
    case Qt::Key_Equal:
      return "Keypad =";
    case Qt::Key_Enter:
    case Qt::Key_Return:
      return "Keypad Enter";
    default:
      return nullptr;
  }
}

// Everything but letters and digits, on a US layout (shifted symbols on their key).
const char* main_block_name(int key, quint32 keysym) {
  switch (key) {
    case Qt::Key_Space:
      return "Space";
    case Qt::Key_Return:
      return "Return";
    case Qt::Key_Enter:
      return "Keypad Enter";
    case Qt::Key_Escape:
      return "Escape";
    case Qt::Key_Tab:
    case Qt::Key_Backtab:
      return "Tab";
    case Qt::Key_Backspace:
      return "Backspace";
    case Qt::Key_Up:
      return "Up";
    case Qt::Key_Down:
      return "Down";
    case Qt::Key_Left:
      return "Left";
    case Qt::Key_Right:
      return "Right";
    case Qt::Key_PageUp:
      return "PageUp";
    case Qt::Key_PageDown:
      return "PageDown";
    case Qt::Key_Home:
      return "Home";
    case Qt::Key_End:
      return "End";
    case Qt::Key_Insert:
      return "Insert";
    case Qt::Key_Delete:
      return "Delete";
    case Qt::Key_Shift:
      return keysym == kXkShiftR ? "Right Shift" : "Left Shift";
    case Qt::Key_Control:
      return keysym == kXkControlR ? "Right Ctrl" : "Left Ctrl";
    case Qt::Key_Alt:
      return keysym == kXkAltR ? "Right Alt" : "Left Alt";
    case Qt::Key_AltGr:
      return "Right Alt";
    case Qt::Key_Meta:
    case Qt::Key_Super_L:
    case Qt::Key_Super_R:
      return key == Qt::Key_Super_R || keysym == kXkSuperR || keysym == kXkMetaR ? "Right GUI"
                                                                                 : "Left GUI";
    case Qt::Key_Menu:
      return "Application";
    case Qt::Key_CapsLock:
      return "CapsLock";
    case Qt::Key_NumLock:
      return "Numlock";
    case Qt::Key_ScrollLock:
      return "ScrollLock";
    case Qt::Key_Pause:
      return "Pause";
    case Qt::Key_Print:
      return "PrintScreen";
    case Qt::Key_Comma:
    case Qt::Key_Less:
      return ",";
    case Qt::Key_Period:
    case Qt::Key_Greater:
      return ".";
    case Qt::Key_Minus:
    case Qt::Key_Underscore:
      return "-";
    case Qt::Key_Equal:
    case Qt::Key_Plus:
      return "=";
    case Qt::Key_BracketLeft:
    case Qt::Key_BraceLeft:
      return "[";
    case Qt::Key_BracketRight:
    case Qt::Key_BraceRight:
      return "]";
    case Qt::Key_Semicolon:
    case Qt::Key_Colon:
      return ";";
    case Qt::Key_Apostrophe:
    case Qt::Key_QuoteDbl:
      return "'";
    case Qt::Key_Slash:
    case Qt::Key_Question:
      return "/";
    case Qt::Key_Backslash:
    case Qt::Key_Bar:
      return "\\";
    case Qt::Key_QuoteLeft:
    case Qt::Key_AsciiTilde:
      return "`";
    // Shift + digit on a US layout.
    case Qt::Key_Exclam:
      return "1";
    case Qt::Key_At:
      return "2";
    case Qt::Key_NumberSign:
      return "3";
    case Qt::Key_Dollar:
      return "4";
    case Qt::Key_Percent:
      return "5";
    case Qt::Key_AsciiCircum:
      return "6";
    case Qt::Key_Ampersand:
      return "7";
    case Qt::Key_Asterisk:
      return "8";
    case Qt::Key_ParenLeft:
      return "9";
    case Qt::Key_ParenRight:
      return "0";
    default:
      return nullptr;
  }
}

}  // namespace

std::string sdl_key_name_from_xkb_keycode(quint32 keycode) {
  if (keycode < kXkbOffset) return {};
  const quint32 evdev = keycode - kXkbOffset;
  for (const auto& [code, name] : kEvdevNames) {
    if (code == evdev) return name;
  }
  return {};
}

std::string sdl_key_name_from_qt_key(int qt_key, Qt::KeyboardModifiers modifiers,
                                     quint32 native_virtual_key) {
  if (modifiers.testFlag(Qt::KeypadModifier)) {
    if (const char* name = keypad_name(qt_key)) return name;
  }
  if (qt_key >= Qt::Key_A && qt_key <= Qt::Key_Z) {
    return std::string(1, static_cast<char>('A' + (qt_key - Qt::Key_A)));
  }
  if (qt_key >= Qt::Key_0 && qt_key <= Qt::Key_9) {
    return std::string(1, static_cast<char>('0' + (qt_key - Qt::Key_0)));
  }
  if (qt_key >= Qt::Key_F1 && qt_key <= Qt::Key_F24) {
    return "F" + std::to_string(qt_key - Qt::Key_F1 + 1);
  }
  if (const char* name = main_block_name(qt_key, native_virtual_key)) return name;
  return {};
}

bool platform_has_xkb_keycodes() {
  const QString platform = QGuiApplication::platformName();
  return platform == QLatin1String("xcb") || platform.startsWith(QLatin1String("wayland"));
}

std::string sdl_key_name(const QKeyEvent& event) {
  // The physical key where the platform says which one it was; synthesized events (tests,
  // accessibility tools) carry no scan code and fall back to the Qt key.
  if (event.nativeScanCode() != 0 && platform_has_xkb_keycodes()) {
    std::string name = sdl_key_name_from_xkb_keycode(event.nativeScanCode());
    if (!name.empty()) return name;
  }
  const quint32 keysym = platform_has_xkb_keycodes() ? event.nativeVirtualKey() : 0;
  return sdl_key_name_from_qt_key(event.key(), event.modifiers(), keysym);
}

}  // namespace scs::ui
