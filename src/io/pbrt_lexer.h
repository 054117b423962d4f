// Tokens of pbrt-v4 scene files: quoted strings, numbers, bare words (directive names, true,
// false), '[' and ']'. '#' starts a comment that runs to the end of the line. Every token keeps
// its file, line and column (1-based, in bytes) so that errors can say where they are.
#pragma once
#include <string>
#include <string_view>

namespace tray {

// A place in a scene file. `file` points at a name owned by the loader, which outlives every
// location it hands out.
struct FileLoc {
  const std::string* file = nullptr;
  int line = 0, col = 0;

  const std::string& name() const;
  // "FILE:LINE:COL" (or less when unknown).
  std::string str() const;
};

// Throws InputError "FILE:LINE:COL: error: message".
[[noreturn]] void pbrt_error(const FileLoc& loc, const std::string& message);

enum class TokenKind { kString, kNumber, kWord, kOpen, kClose, kEnd };

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::string_view text;  // as written (strings without their quotes, escapes not yet resolved)
  double number = 0;      // for kNumber
  FileLoc loc;

  bool is(TokenKind k) const { return kind == k; }
  bool is_word(std::string_view w) const { return kind == TokenKind::kWord && text == w; }
  // A short description for error messages: the token as written, or "the end of the file".
  std::string describe() const;
};

class PbrtLexer {
 public:
  // `text` must outlive the lexer and its tokens; `file` names it in locations.
  PbrtLexer(std::string_view text, const std::string* file);

  Token next();
  const Token& peek();

  // How many values the list just opened by '[' seems to hold: the runs of non-blank
  // characters before the next ']', at most `cap`. A hint for reserving storage, exact for a
  // list of numbers written apart; a comment or a string in the list can make it wrong
  // either way.
  size_t words_before_close(size_t cap) const;

  // The value of a string token with its escapes (\n \t \\ \" and so on) resolved.
  static std::string unescape(const Token& t);

 private:
  Token scan();
  void skip_space_and_comments();
  FileLoc here() const { return {m_file, m_line, int(m_pos - m_line_start) + 1}; }

  std::string_view m_text;
  const std::string* m_file;
  size_t m_pos = 0, m_line_start = 0;
  int m_line = 1;
  Token m_peeked;
  bool m_has_peeked = false;
};

}  // namespace tray
