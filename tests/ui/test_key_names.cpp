// Qt key events -> SDL scancode names (ui/key_names.h): every name is one SDL itself
// knows, so KeyboardState and bindings files accept it.
#include <QKeyEvent>
#include <string>

#include "core/input/input_frame.h"
#include "support/ui_fixture.h"
#include "ui/key_names.h"

namespace scs::test {
namespace {

using ui::sdl_key_name;
using ui::sdl_key_name_from_qt_key;
using ui::sdl_key_name_from_xkb_keycode;

std::string name_of(int key, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
  const QKeyEvent event(QEvent::KeyPress, key, modifiers);
  return sdl_key_name(event);
}

class KeyNames : public UiTest {};

TEST_F(KeyNames, LettersDigitsAndFunctionKeys) {
  for (int k = Qt::Key_A; k <= Qt::Key_Z; ++k) {
    EXPECT_EQ(name_of(k), std::string(1, static_cast<char>('A' + (k - Qt::Key_A))));
  }
  for (int k = Qt::Key_0; k <= Qt::Key_9; ++k) {
    EXPECT_EQ(name_of(k), std::string(1, static_cast<char>('0' + (k - Qt::Key_0))));
  }
  EXPECT_EQ(name_of(Qt::Key_F1), "F1");
  EXPECT_EQ(name_of(Qt::Key_F5), "F5");
  EXPECT_EQ(name_of(Qt::Key_F12), "F12");
  // Shift does not change the key: W with Shift is still W.
  EXPECT_EQ(name_of(Qt::Key_W, Qt::ShiftModifier), "W");
}

TEST_F(KeyNames, NamedKeysAreSpelledAsSdlSpellsThem) {
  const std::pair<int, const char*> expected[] = {
      {Qt::Key_Space, "Space"},   {Qt::Key_Return, "Return"},     {Qt::Key_Escape, "Escape"},
      {Qt::Key_Tab, "Tab"},       {Qt::Key_Backtab, "Tab"},       {Qt::Key_Backspace, "Backspace"},
      {Qt::Key_Up, "Up"},         {Qt::Key_Down, "Down"},         {Qt::Key_Left, "Left"},
      {Qt::Key_Right, "Right"},   {Qt::Key_PageUp, "PageUp"},     {Qt::Key_PageDown, "PageDown"},
      {Qt::Key_Home, "Home"},     {Qt::Key_End, "End"},           {Qt::Key_Insert, "Insert"},
      {Qt::Key_Delete, "Delete"}, {Qt::Key_Shift, "Left Shift"},  {Qt::Key_Control, "Left Ctrl"},
      {Qt::Key_Alt, "Left Alt"},  {Qt::Key_AltGr, "Right Alt"},   {Qt::Key_Comma, ","},
      {Qt::Key_Period, "."},      {Qt::Key_Minus, "-"},           {Qt::Key_Equal, "="},
      {Qt::Key_BracketLeft, "["}, {Qt::Key_BracketRight, "]"},    {Qt::Key_Semicolon, ";"},
      {Qt::Key_Apostrophe, "'"},  {Qt::Key_Slash, "/"},           {Qt::Key_Backslash, "\\"},
      {Qt::Key_QuoteLeft, "`"},   {Qt::Key_CapsLock, "CapsLock"}, {Qt::Key_Pause, "Pause"},
  };
  for (const auto& [key, name] : expected) {
    SCOPED_TRACE(name);
    const std::string got = name_of(key);
    EXPECT_EQ(got, name);
    // SDL agrees: the name is its canonical spelling.
    EXPECT_EQ(canonical_key_name(got), got);
  }
}

TEST_F(KeyNames, ShiftedSymbolsNameTheirKey) {
  // What Qt reports for Shift+key on a US layout: the key below the symbol.
  EXPECT_EQ(name_of(Qt::Key_Exclam, Qt::ShiftModifier), "1");
  EXPECT_EQ(name_of(Qt::Key_ParenRight, Qt::ShiftModifier), "0");
  EXPECT_EQ(name_of(Qt::Key_Plus, Qt::ShiftModifier), "=");
  EXPECT_EQ(name_of(Qt::Key_Underscore, Qt::ShiftModifier), "-");
  EXPECT_EQ(name_of(Qt::Key_Question, Qt::ShiftModifier), "/");
  EXPECT_EQ(name_of(Qt::Key_Colon, Qt::ShiftModifier), ";");
  EXPECT_EQ(name_of(Qt::Key_Less, Qt::ShiftModifier), ",");
}

TEST_F(KeyNames, KeypadKeysAreKeypadNames) {
  EXPECT_EQ(name_of(Qt::Key_8, Qt::KeypadModifier), "Keypad 8");
  EXPECT_EQ(name_of(Qt::Key_0, Qt::KeypadModifier), "Keypad 0");
  EXPECT_EQ(name_of(Qt::Key_Plus, Qt::KeypadModifier), "Keypad +");
  EXPECT_EQ(name_of(Qt::Key_Minus, Qt::KeypadModifier), "Keypad -");
  EXPECT_EQ(name_of(Qt::Key_Asterisk, Qt::KeypadModifier), "Keypad *");
  EXPECT_EQ(name_of(Qt::Key_Slash, Qt::KeypadModifier), "Keypad /");
  EXPECT_EQ(name_of(Qt::Key_Period, Qt::KeypadModifier), "Keypad .");
  EXPECT_EQ(name_of(Qt::Key_Enter, Qt::KeypadModifier), "Keypad Enter");
  // NumLock off: the keypad's arrows are still the keypad's digits, as SDL names them.
  EXPECT_EQ(name_of(Qt::Key_Up, Qt::KeypadModifier), "Keypad 8");
  EXPECT_EQ(name_of(Qt::Key_Home, Qt::KeypadModifier), "Keypad 7");
  for (const char* name : {"Keypad 8", "Keypad +", "Keypad Enter", "Keypad ."}) {
    EXPECT_EQ(canonical_key_name(name), name);
  }
}

TEST_F(KeyNames, LeftAndRightModifiersFromTheKeysym) {
  // X keysyms Shift_R, Control_R, Alt_R: the right-hand keys.
  EXPECT_EQ(sdl_key_name_from_qt_key(Qt::Key_Shift, Qt::ShiftModifier, 0xffe2), "Right Shift");
  EXPECT_EQ(sdl_key_name_from_qt_key(Qt::Key_Shift, Qt::ShiftModifier, 0xffe1), "Left Shift");
  EXPECT_EQ(sdl_key_name_from_qt_key(Qt::Key_Control, Qt::ControlModifier, 0xffe4), "Right Ctrl");
  EXPECT_EQ(sdl_key_name_from_qt_key(Qt::Key_Alt, Qt::AltModifier, 0xffea), "Right Alt");
  EXPECT_EQ(sdl_key_name_from_qt_key(Qt::Key_Alt, Qt::AltModifier, 0), "Left Alt");
}

TEST_F(KeyNames, XkbKeycodesNameThePhysicalKey) {
  // evdev KEY_W = 17, + 8 = XKB keycode 25, whatever the layout prints on it.
  EXPECT_EQ(sdl_key_name_from_xkb_keycode(25), "W");
  EXPECT_EQ(sdl_key_name_from_xkb_keycode(9), "Escape");
  EXPECT_EQ(sdl_key_name_from_xkb_keycode(50), "Left Shift");
  EXPECT_EQ(sdl_key_name_from_xkb_keycode(62), "Right Shift");
  EXPECT_EQ(sdl_key_name_from_xkb_keycode(105), "Right Ctrl");
  EXPECT_EQ(sdl_key_name_from_xkb_keycode(108), "Right Alt");
  EXPECT_EQ(sdl_key_name_from_xkb_keycode(80), "Keypad 8");
  EXPECT_EQ(sdl_key_name_from_xkb_keycode(111), "Up");
  EXPECT_EQ(sdl_key_name_from_xkb_keycode(112), "PageUp");
  EXPECT_EQ(sdl_key_name_from_xkb_keycode(65), "Space");
  EXPECT_EQ(sdl_key_name_from_xkb_keycode(0), "");
  EXPECT_EQ(sdl_key_name_from_xkb_keycode(7), "");
  EXPECT_EQ(sdl_key_name_from_xkb_keycode(100000), "");
  // Every name in the table is one SDL knows.
  for (quint32 code = 8; code < 300; ++code) {
    const std::string name = sdl_key_name_from_xkb_keycode(code);
    if (!name.empty()) {
      EXPECT_EQ(canonical_key_name(name), name) << "keycode " << code;
    }
  }
}

TEST_F(KeyNames, OffscreenEventsUseTheQtKeyEvenWithAScanCode) {
  ASSERT_FALSE(ui::platform_has_xkb_keycodes()) << "the ui tests run offscreen";
  // A scan code that would say "Q" (24) is not trusted on a platform without XKB codes.
  const QKeyEvent event(QEvent::KeyPress, Qt::Key_W, Qt::NoModifier, 24, 0, 0);
  EXPECT_EQ(sdl_key_name(event), "W");
}

TEST_F(KeyNames, UnmappedKeysGiveNothing) {
  EXPECT_EQ(name_of(Qt::Key_VolumeUp), "");
  EXPECT_EQ(name_of(Qt::Key_unknown), "");
  EXPECT_EQ(name_of(Qt::Key_Dead_Acute), "");
  EXPECT_EQ(name_of(0x0416), "") << "a Cyrillic letter without a scan code";
}

}  // namespace
}  // namespace scs::test
