#include <gtest/gtest.h>

#include "graspmap/core/text.hpp"

namespace graspmap {
namespace {

TEST(Text, ValidUtf8IsAccepted) {
  EXPECT_EQ(invalid_utf8_offset(""), std::nullopt);
  EXPECT_EQ(invalid_utf8_offset("plain ascii"), std::nullopt);
  EXPECT_EQ(invalid_utf8_offset("gr\xC3\xBC\xC3\x9F \xE2\x82\xAC \xF0\x9F\x98\x80"), std::nullopt);
}

TEST(Text, BrokenUtf8IsFoundAtItsOffset) {
  EXPECT_EQ(invalid_utf8_offset("ab\xFF"), 2u);            // never a UTF-8 byte
  EXPECT_EQ(invalid_utf8_offset("a\xC3"), 1u);             // cut short
  EXPECT_EQ(invalid_utf8_offset("\xC0\xAF"), 0u);          // overlong '/'
  EXPECT_EQ(invalid_utf8_offset("x\xED\xA0\x80"), 1u);     // a UTF-16 surrogate
  EXPECT_EQ(invalid_utf8_offset("\xF4\x90\x80\x80"), 0u);  // above U+10FFFF
  EXPECT_EQ(invalid_utf8_offset("\xE2\x82x"), 0u);         // bad continuation byte
}

TEST(Text, PrintableKeepsOneAsciiLine) {
  EXPECT_EQ(printable("ok: 1 2"), "ok: 1 2");
  EXPECT_EQ(printable("a\nb\tc\xFF"), "a?b?c?");
  EXPECT_EQ(printable(std::string(10, 'x'), 4), "xxxx...");
}

}  // namespace
}  // namespace graspmap
