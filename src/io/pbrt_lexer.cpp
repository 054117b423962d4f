#include "io/pbrt_lexer.h"

#include <fmt/core.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/error.h"

namespace tray {

namespace {

const std::string kUnknownFile = "<pbrt>";

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
// Characters that end a bare token.
bool is_delimiter(char c) { return is_space(c) || c == '[' || c == ']' || c == '"' || c == '#'; }

}  // namespace

const std::string& FileLoc::name() const { return file ? *file : kUnknownFile; }

std::string FileLoc::str() const {
  if (line <= 0) return name();
  if (col <= 0) return fmt::format("{}:{}", name(), line);
  return fmt::format("{}:{}:{}", name(), line, col);
}

void pbrt_error(const FileLoc& loc, const std::string& message) {
  throw InputError(located(loc.name(), loc.line, message, loc.col));
}

std::string Token::describe() const {
  switch (kind) {
    case TokenKind::kEnd: return "the end of the file";
    case TokenKind::kString: return fmt::format("\"{}\"", text);
    default: return fmt::format("'{}'", text);
  }
}

PbrtLexer::PbrtLexer(std::string_view text, const std::string* file) : m_text(text), m_file(file) {}

const Token& PbrtLexer::peek() {
  if (!m_has_peeked) {
    m_peeked = scan();
    m_has_peeked = true;
  }
  return m_peeked;
}

Token PbrtLexer::next() {
  if (m_has_peeked) {
    m_has_peeked = false;
    return m_peeked;
  }
  return scan();
}

size_t PbrtLexer::words_before_close(size_t cap) const {
  size_t end = m_text.find(']', m_pos);
  if (end == std::string_view::npos) end = m_text.size();
  if (m_pos >= end) return 0;
  // A word starts at a non-blank byte after a blank one (control characters count as blanks):
  // one pass without branches, which the compiler vectorises.
  const unsigned char* t = reinterpret_cast<const unsigned char*>(m_text.data());
  size_t words = t[m_pos] > ' ';
  for (size_t i = m_pos + 1; i < end; ++i) words += size_t((t[i - 1] <= ' ') & (t[i] > ' '));
  return std::min(words, cap);
}

void PbrtLexer::skip_space_and_comments() {
  while (m_pos < m_text.size()) {
    char c = m_text[m_pos];
    if (c == '\n') {
      ++m_pos;
      ++m_line;
      m_line_start = m_pos;
    } else if (is_space(c)) {
      ++m_pos;
    } else if (c == '#') {
      while (m_pos < m_text.size() && m_text[m_pos] != '\n') ++m_pos;
    } else {
      return;
    }
  }
}

Token PbrtLexer::scan() {
  skip_space_and_comments();
  Token t;
  t.loc = here();
  if (m_pos >= m_text.size()) return t;  // kEnd
  char c = m_text[m_pos];
  if (c == '[' || c == ']') {
    t.kind = c == '[' ? TokenKind::kOpen : TokenKind::kClose;
    t.text = m_text.substr(m_pos, 1);
    ++m_pos;
    return t;
  }
  if (c == '"') {
    size_t begin = ++m_pos;
    while (true) {
      if (m_pos >= m_text.size() || m_text[m_pos] == '\n')
        pbrt_error(t.loc, "unterminated string (a string must end on the line where it starts)");
      char d = m_text[m_pos];
      if (d == '"') break;
      if (d == '\\') {
        ++m_pos;  // the escaped character is checked by unescape()
        if (m_pos >= m_text.size() || m_text[m_pos] == '\n') pbrt_error(t.loc, "unterminated string");
      }
      ++m_pos;
    }
    t.kind = TokenKind::kString;
    t.text = m_text.substr(begin, m_pos - begin);
    ++m_pos;
    return t;
  }
  size_t begin = m_pos;
  while (m_pos < m_text.size() && !is_delimiter(m_text[m_pos])) ++m_pos;
  t.text = m_text.substr(begin, m_pos - begin);
  if ((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.') {
    const char* first = t.text.data();
    const char* last = first + t.text.size();
    if (*first == '+') ++first;
    auto [end, ec] = std::from_chars(first, last, t.number);
    bool overflow = false;
    if (ec == std::errc::result_out_of_range && end == last) {
      // Too small for a double reads as zero, too large is refused below.
      overflow = !(std::fabs(std::strtod(std::string(first, last).c_str(), nullptr)) < 1);
      t.number = 0;
    } else if (ec != std::errc() || end != last || first == last) {
      pbrt_error(t.loc, fmt::format("'{}' is not a number", t.text));
    }
    // from_chars accepts "-inf" and "-nan"; and every number becomes a 32-bit float, in which
    // one beyond its range would be infinite.
    if (!std::isfinite(t.number)) pbrt_error(t.loc, fmt::format("'{}' is not a finite number", t.text));
    if (overflow || std::fabs(t.number) > std::numeric_limits<float>::max())
      pbrt_error(t.loc, fmt::format("'{}' is out of range (tray's numbers are 32-bit floats, at most 3.4e38)", t.text));
    t.kind = TokenKind::kNumber;
    return t;
  }
  if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_') {
    t.kind = TokenKind::kWord;
    return t;
  }
  pbrt_error(t.loc, fmt::format("unexpected character '{}'", t.text.substr(0, 1)));
}

std::string PbrtLexer::unescape(const Token& t) {
  std::string s;
  s.reserve(t.text.size());
  for (size_t i = 0; i < t.text.size(); ++i) {
    char c = t.text[i];
    if (c != '\\') {
      s += c;
      continue;
    }
    char e = t.text[++i];
    switch (e) {
      case 'b': s += '\b'; break;
      case 'f': s += '\f'; break;
      case 'n': s += '\n'; break;
      case 'r': s += '\r'; break;
      case 't': s += '\t'; break;
      case '\\': s += '\\'; break;
      case '\'': s += '\''; break;
      case '"': s += '"'; break;
      default: {
        FileLoc at = t.loc;
        at.col += int(i);  // the column of the backslash (the opening quote is one before the text)
        pbrt_error(at, fmt::format("unknown escape sequence '\\{}' in a string", e));
      }
    }
  }
  return s;
}

}  // namespace tray
