// The pbrt tokenizer: every kind of token with its line and column, comments, escapes, and the
// syntax errors it reports with FILE:LINE:COL.
#include <gtest/gtest.h>

#include "core/error.h"
#include "io/pbrt_lexer.h"
#include "test_util.h"

namespace tray {
namespace {

const std::string kFile = "t.pbrt";

std::vector<Token> tokens(std::string_view text) {
  PbrtLexer lex(text, &kFile);
  std::vector<Token> out;
  while (true) {
    Token t = lex.next();
    if (t.is(TokenKind::kEnd)) break;
    out.push_back(t);
  }
  return out;
}

std::string error_of(std::string_view text) {
  return test::input_error_of([&] { tokens(text); });
}

TEST(PbrtLexer, TokensWithTheirPlaces) {
  auto t = tokens("Shape \"sphere\" # a comment \"not a string\"\n  \"float radius\" [ 2.5 -1e-3 +4 .5 ]\n");
  ASSERT_EQ(t.size(), 9u);
  EXPECT_TRUE(t[0].is_word("Shape"));
  EXPECT_EQ(t[0].loc.line, 1);
  EXPECT_EQ(t[0].loc.col, 1);
  EXPECT_TRUE(t[1].is(TokenKind::kString));
  EXPECT_EQ(t[1].text, "sphere");
  EXPECT_EQ(t[1].loc.col, 7);
  EXPECT_EQ(t[2].text, "float radius");
  EXPECT_EQ(t[2].loc.line, 2);
  EXPECT_EQ(t[2].loc.col, 3);
  EXPECT_TRUE(t[3].is(TokenKind::kOpen));
  EXPECT_DOUBLE_EQ(t[4].number, 2.5);
  EXPECT_DOUBLE_EQ(t[5].number, -1e-3);
  EXPECT_DOUBLE_EQ(t[6].number, 4);
  EXPECT_DOUBLE_EQ(t[7].number, 0.5);
  EXPECT_TRUE(t[8].is(TokenKind::kClose));
  EXPECT_EQ(t[8].loc.col, 36);
  EXPECT_EQ(t[8].loc.str(), "t.pbrt:2:36");
}

TEST(PbrtLexer, BracketsNeedNoSpaces) {
  auto t = tokens("[1 2][\"a\"]");
  ASSERT_EQ(t.size(), 7u);
  EXPECT_TRUE(t[0].is(TokenKind::kOpen));
  EXPECT_TRUE(t[3].is(TokenKind::kClose));
  EXPECT_TRUE(t[5].is(TokenKind::kString));
}

TEST(PbrtLexer, ListsCountTheirWordsAhead) {
  // After '[': the values up to the next ']', however they are spaced and lined up; none in
  // an empty list; to the end of the text when the list is not closed; never beyond the cap.
  auto words = [](std::string_view text, size_t cap = 1000) {
    PbrtLexer lex(text, &kFile);
    EXPECT_TRUE(lex.next().is(TokenKind::kWord));
    EXPECT_TRUE(lex.next().is(TokenKind::kOpen));
    return lex.words_before_close(cap);
  };
  EXPECT_EQ(words("P [1 2 3]"), 3u);
  EXPECT_EQ(words("P [\n    0.5  -2e3\t7\r\n  8 ]\nShape [ 9 ]"), 4u);
  EXPECT_EQ(words("P []"), 0u);
  EXPECT_EQ(words("P [ ]"), 0u);
  EXPECT_EQ(words("P [1 2 3 4 5"), 5u);
  EXPECT_EQ(words("P [1 2 3 4 5]", 2), 2u);
  // Only a hint: a comment's words count too.
  EXPECT_EQ(words("P [1 # two words\n 2]"), 5u);
}

TEST(PbrtLexer, EscapesInStrings) {
  auto t = tokens(R"("a\"b\\c\nd\te")");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(PbrtLexer::unescape(t[0]), "a\"b\\c\nd\te");
}

TEST(PbrtLexer, PeekDoesNotConsume) {
  PbrtLexer lex("A B", &kFile);
  EXPECT_TRUE(lex.peek().is_word("A"));
  EXPECT_TRUE(lex.next().is_word("A"));
  EXPECT_TRUE(lex.next().is_word("B"));
  EXPECT_TRUE(lex.next().is(TokenKind::kEnd));
}

TEST(PbrtLexer, UnterminatedStringIsAnErrorAtItsQuote) {
  EXPECT_EQ(error_of("Shape \"sphere\n\"x\""), "t.pbrt:1:7: error: unterminated string (a string must end on the line where it starts)");
  EXPECT_EQ(error_of("\n  \"abc"), "t.pbrt:2:3: error: unterminated string (a string must end on the line where it starts)");
}

TEST(PbrtLexer, BadNumbersAndCharacters) {
  EXPECT_EQ(error_of("Translate 1 2x 3"), "t.pbrt:1:13: error: '2x' is not a number");
  EXPECT_EQ(error_of("Translate 1 - 3"), "t.pbrt:1:13: error: '-' is not a number");
  EXPECT_EQ(error_of("\n\n   {"), "t.pbrt:3:4: error: unexpected character '{'");
}

TEST(PbrtLexer, NonFiniteAndOutOfRangeNumbersAreErrors) {
  // from_chars would read these as infinities and NaNs.
  EXPECT_EQ(error_of("Translate 1 -inf 3"), "t.pbrt:1:13: error: '-inf' is not a finite number");
  EXPECT_EQ(error_of("Translate +nan 2 3"), "t.pbrt:1:11: error: '+nan' is not a finite number");
  EXPECT_EQ(error_of("Translate -nan(1) 2 3"), "t.pbrt:1:11: error: '-nan(1)' is not a finite number");
  // Beyond a 32-bit float, and beyond a double.
  EXPECT_EQ(error_of("Translate 1 2 1e39"), "t.pbrt:1:15: error: '1e39' is out of range (tray's numbers are 32-bit floats, at most 3.4e38)");
  EXPECT_EQ(error_of("Translate 1 2 -1e999"), "t.pbrt:1:15: error: '-1e999' is out of range (tray's numbers are 32-bit floats, at most 3.4e38)");
  // Too small for a double is zero.
  PbrtLexer lex("1e-999 3e38", &kFile);
  EXPECT_EQ(lex.next().number, 0);
  EXPECT_EQ(lex.next().number, 3e38);
}

TEST(PbrtLexer, UnknownEscapeNamesItsColumn) {
  PbrtLexer lex("  \"ab\\qc\"", &kFile);
  Token t = lex.next();
  try {
    PbrtLexer::unescape(t);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "t.pbrt:1:6: error: unknown escape sequence '\\q' in a string");
  }
}

}  // namespace
}  // namespace tray
