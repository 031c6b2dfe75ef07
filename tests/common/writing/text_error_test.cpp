// writing::text_error: the one statement of which texts layout_text draws
// (the server validates Write text with it), and the message naming the first
// byte it cannot draw.
#include <gtest/gtest.h>

#include <string>

#include "allocation_counter.h"
#include "interpose/writing/layout.h"

namespace interpose::writing {
namespace {

using interpose::testing::allocations_during;

const std::string kNotInAlphabet = " is not in the alphabet (A-Z, a-z, 0-9, space)";

TEST(WritingTextError, APrintableCharacterOutsideTheAlphabetIsQuotedWithItsIndex) {
  EXPECT_EQ(text_error("Hello! 42"), "character '!' at index 5" + kNotInAlphabet);
  EXPECT_EQ(text_error("AB\\C"), "character '\\' at index 2" + kNotInAlphabet);
  EXPECT_EQ(text_error("'"), "character ''' at index 0" + kNotInAlphabet);
  EXPECT_EQ(text_error("~"), "character '~' at index 0" + kNotInAlphabet);
  // Only the first offender is named.
  EXPECT_EQ(text_error("a-b#c"), "character '-' at index 1" + kNotInAlphabet);
}

TEST(WritingTextError, AnUnprintableByteIsNamedByItsValue) {
  EXPECT_EQ(text_error("a\tb"), "character byte 0x09 at index 1" + kNotInAlphabet);
  EXPECT_EQ(text_error("A\nB"), "character byte 0x0A at index 1" + kNotInAlphabet);
  EXPECT_EQ(text_error("abc\x7f"), "character byte 0x7F at index 3" + kNotInAlphabet);
  EXPECT_EQ(text_error("\x1f"), "character byte 0x1F at index 0" + kNotInAlphabet);
  EXPECT_EQ(text_error("\xff"), "character byte 0xFF at index 0" + kNotInAlphabet);
  EXPECT_EQ(text_error(std::string_view("hi\0x", 4)), "character byte 0x00 at index 2" + kNotInAlphabet);
  // UTF-8 'é' (C3 A9) is named by its first byte.
  EXPECT_EQ(text_error("\xc3\xa9"), "character byte 0xC3 at index 0" + kNotInAlphabet);
}

TEST(WritingTextError, TheIndexIsTheByteIndexSpacesIncluded) {
  // '!' follows 7 glyphs but is byte 11: spaces count.
  EXPECT_EQ(text_error("HI  THERE  !"), "character '!' at index 11" + kNotInAlphabet);
  EXPECT_EQ(text_error("   ?"), "character '?' at index 3" + kNotInAlphabet);
  const std::string long_text = std::string(300, 'a') + "\x80";
  EXPECT_EQ(text_error(long_text), "character byte 0x80 at index 300" + kNotInAlphabet);
}

TEST(WritingTextError, TextWithNothingToDrawIsRejected) {
  EXPECT_EQ(text_error(""), "the text has nothing to write (empty)");
  EXPECT_EQ(text_error(" "), "the text has nothing to write (only spaces)");
  EXPECT_EQ(text_error("      "), "the text has nothing to write (only spaces)");
  // A bad byte among spaces is named, not "nothing to write".
  EXPECT_EQ(text_error("  \t  "), "character byte 0x09 at index 2" + kNotInAlphabet);
}

TEST(WritingTextError, LettersOfEitherCaseDigitsAndSpacesAreAccepted) {
  EXPECT_EQ(text_error("hello world"), "");
  EXPECT_EQ(text_error("ABCDEFGHIJKLMNOPQRSTUVWXYZ abcdefghijklmnopqrstuvwxyz 0123456789"), "");
  EXPECT_EQ(text_error("  x  "), "");
  EXPECT_EQ(text_error("q"), "");
}

// Every single byte, alone and after a glyph: accepted exactly when
// find_glyph draws it (or it is a space next to a glyph), and layout_text
// agrees with text_error on each.
TEST(WritingTextError, EveryByteIsAcceptedExactlyWhenTheAlphabetDrawsItAndLayoutAgrees) {
  for (int value = 0; value < 256; ++value) {
    const char c = static_cast<char>(value);
    SCOPED_TRACE("byte " + std::to_string(value));
    const bool glyph = find_glyph(c) != nullptr;
    const std::string alone(1, c);
    const std::string after = std::string("A") + c;
    EXPECT_EQ(text_error(alone).empty(), glyph);
    EXPECT_EQ(text_error(after).empty(), glyph || c == ' ');
    if (!glyph && c != ' ') {
      const bool printable = value >= 0x20 && value < 0x7f;
      EXPECT_EQ(text_error(after).find(printable ? std::string("character '") + c + "' at index 1"
                                                 : std::string("character byte 0x")),
                0u);
      EXPECT_NE(text_error(after).find(" at index 1 "), std::string::npos);
    }
    for (const std::string& text : {alone, after}) {
      std::string layout_error;
      const bool drawn = layout_text(text, Board{}, LayoutOptions{}, &layout_error).has_value();
      EXPECT_EQ(drawn, text_error(text).empty());
      if (!drawn) {
        EXPECT_EQ(layout_error, "writing: " + text_error(text));
      }
    }
  }
}

TEST(WritingTextError, AcceptingATextDoesNotAllocate) {
  const std::string text = "HELLO world 2026, a longer text than any small-string buffer";
  const std::string_view good = std::string_view(text).substr(0, 16);
  ASSERT_EQ(text_error(good), "");  // warms up the alphabet
  std::size_t total = 0;
  EXPECT_EQ(allocations_during([&] { total += text_error(good).size(); }), 0);
  EXPECT_EQ(total, 0u);
  EXPECT_GT(allocations_during([&] { total += text_error(text).size(); }), 0);  // the ',' is named
  EXPECT_GT(total, 0u);
}

}  // namespace
}  // namespace interpose::writing
