#include "skeletonlab/text/utf8.h"

#include <gtest/gtest.h>

#include <string>

namespace skeletonlab {
namespace {

using namespace std::string_literals;

TEST(Utf8Test, AcceptsWellFormedText) {
  EXPECT_TRUE(IsValidUtf8(""));
  EXPECT_TRUE(IsValidUtf8("octopus arm 3"));
  EXPECT_TRUE(IsValidUtf8("\0inside"s));             // NUL is a character
  EXPECT_TRUE(IsValidUtf8("\xC2\x80"));               // U+0080, smallest 2-byte
  EXPECT_TRUE(IsValidUtf8("caf\xC3\xA9"));            // café
  EXPECT_TRUE(IsValidUtf8("\xE0\xA0\x80"));           // U+0800, smallest 3-byte
  EXPECT_TRUE(IsValidUtf8("\xED\x9F\xBF"));           // U+D7FF, just below the surrogates
  EXPECT_TRUE(IsValidUtf8("\xEE\x80\x80"));           // U+E000, just above them
  EXPECT_TRUE(IsValidUtf8("\xEF\xBF\xBD"));           // U+FFFD
  EXPECT_TRUE(IsValidUtf8("\xF0\x90\x80\x80"));       // U+10000, smallest 4-byte
  EXPECT_TRUE(IsValidUtf8("\xF0\x9F\x90\x99"));       // an octopus
  EXPECT_TRUE(IsValidUtf8("\xF4\x8F\xBF\xBF"));       // U+10FFFF, the largest
  EXPECT_EQ(FindInvalidUtf8("caf\xC3\xA9"), std::string_view::npos);
}

TEST(Utf8Test, RefusesMalformedText) {
  EXPECT_FALSE(IsValidUtf8("\x80"));                // a lone continuation byte
  EXPECT_FALSE(IsValidUtf8("\xBF"));
  EXPECT_FALSE(IsValidUtf8("\xC3"));                // cut short
  EXPECT_FALSE(IsValidUtf8("\xE2\x82"));            // cut short
  EXPECT_FALSE(IsValidUtf8("\xF0\x9F\x90"));        // cut short
  EXPECT_FALSE(IsValidUtf8("\xC3(x"));              // a non-continuation byte inside
  EXPECT_FALSE(IsValidUtf8("\xE2\x28\xA1"));
  EXPECT_FALSE(IsValidUtf8("\xFF"));                // never in UTF-8
  EXPECT_FALSE(IsValidUtf8("\xFE"));
  EXPECT_FALSE(IsValidUtf8("\xF5\x80\x80\x80"));    // would be above U+10FFFF
  EXPECT_FALSE(IsValidUtf8("\xF4\x90\x80\x80"));    // U+110000
  EXPECT_FALSE(IsValidUtf8("name \xE9t\xE9"));      // Latin-1, not UTF-8
}

TEST(Utf8Test, RefusesOverlongForms) {
  EXPECT_FALSE(IsValidUtf8("\xC0\xAF"));              // '/' in two bytes
  EXPECT_FALSE(IsValidUtf8("\xC1\xBF"));
  EXPECT_FALSE(IsValidUtf8("\xC0\x80"));              // "modified UTF-8" NUL
  EXPECT_FALSE(IsValidUtf8("\xE0\x80\xAF"));          // '/' in three bytes
  EXPECT_FALSE(IsValidUtf8("\xE0\x9F\xBF"));          // U+07FF in three bytes
  EXPECT_FALSE(IsValidUtf8("\xF0\x80\x80\xAF"));      // '/' in four bytes
  EXPECT_FALSE(IsValidUtf8("\xF0\x8F\xBF\xBF"));      // U+FFFF in four bytes
}

TEST(Utf8Test, RefusesSurrogates) {
  EXPECT_FALSE(IsValidUtf8("\xED\xA0\x80"));          // U+D800
  EXPECT_FALSE(IsValidUtf8("\xED\xBF\xBF"));          // U+DFFF
  EXPECT_FALSE(IsValidUtf8("\xED\xA0\xBD\xED\xB2\xA9"));  // a CESU-8 pair
}

TEST(Utf8Test, FindsTheFirstBadByte) {
  EXPECT_EQ(FindInvalidUtf8("\xFF"), 0u);
  EXPECT_EQ(FindInvalidUtf8("ab\xC3\xA9\xFF"), 4u);
  EXPECT_EQ(FindInvalidUtf8("abc\xE2\x82"), 3u);
}

TEST(Utf8Test, EscapeKeepsValidTextUnchanged) {
  for (std::string s : {""s, "arm"s, "caf\xC3\xA9"s, "a\\xFFb"s, "\xF0\x9F\x90\x99"s, "\0z"s})
    EXPECT_EQ(EscapeInvalidUtf8(s), s);
}

TEST(Utf8Test, EscapeShowsEachInvalidByte) {
  EXPECT_EQ(EscapeInvalidUtf8("\xFF"), "\\xFF");
  EXPECT_EQ(EscapeInvalidUtf8("name \xE9t\xE9"), "name \\xE9t\\xE9");
  EXPECT_EQ(EscapeInvalidUtf8("caf\xC3\xA9 \xC3"), "caf\xC3\xA9 \\xC3");
  EXPECT_EQ(EscapeInvalidUtf8("\xC0\xAF"), "\\xC0\\xAF");          // overlong: both bytes
  EXPECT_EQ(EscapeInvalidUtf8("\xED\xA0\x80"), "\\xED\\xA0\\x80");  // surrogate: all three
  // A sequence cut short by a valid byte keeps that byte.
  EXPECT_EQ(EscapeInvalidUtf8("\xE2\x82" "a"), "\\xE2\\x82a");
  EXPECT_EQ(EscapeInvalidUtf8("\xE2\x82\xC3\xA9"), "\\xE2\\x82\xC3\xA9");
}

TEST(Utf8Test, EscapedTextIsValid) {
  std::string all;
  for (int b = 0; b < 256; ++b) all.push_back(static_cast<char>(b));
  std::string escaped = EscapeInvalidUtf8(all + all);
  EXPECT_TRUE(IsValidUtf8(escaped));
  // The 128 ASCII bytes stay; each of the other 128 becomes four characters.
  EXPECT_EQ(escaped.size(), 2 * (128 + 128 * 4));
}

}  // namespace
}  // namespace skeletonlab
