#include "io/pbrt_parser.h"

#include <fmt/core.h>

#include <cctype>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/huge_pages.h"
#include "io/scene_json.h"

namespace fs = std::filesystem;

namespace tray {

namespace {

// What follows a directive's name.
enum class Form {
  kNone,          // AttributeBegin
  kNumbers,       // Translate 1 2 3 (exactly `count` numbers)
  kMatrix,        // Transform [ 16 numbers ]
  kString,        // NamedMaterial "name"
  kWord,          // ActiveTransform StartTime
  kStringParams,  // Shape "sphere" "float radius" 1
  kTexture,       // Texture "name" "spectrum" "imagemap" params
  kMedium,        // MediumInterface "inside" ["outside"]
  kParams,        // Option "bool name" true
};

struct Grammar {
  std::string_view name;
  Form form;
  int count = 0;
};

constexpr Grammar kGrammar[] = {
    {"AttributeBegin", Form::kNone},         {"AttributeEnd", Form::kNone},
    {"TransformBegin", Form::kNone},         {"TransformEnd", Form::kNone},
    {"Identity", Form::kNone},               {"ReverseOrientation", Form::kNone},
    {"WorldBegin", Form::kNone},             {"WorldEnd", Form::kNone},
    {"ObjectEnd", Form::kNone},              {"Translate", Form::kNumbers, 3},
    {"Scale", Form::kNumbers, 3},            {"Rotate", Form::kNumbers, 4},
    {"LookAt", Form::kNumbers, 9},           {"TransformTimes", Form::kNumbers, 2},
    {"Transform", Form::kMatrix},            {"ConcatTransform", Form::kMatrix},
    {"CoordinateSystem", Form::kString},     {"CoordSysTransform", Form::kString},
    {"ObjectBegin", Form::kString},          {"ObjectInstance", Form::kString},
    {"NamedMaterial", Form::kString},        {"ColorSpace", Form::kString},
    {"Include", Form::kString},              {"Import", Form::kString},
    {"ActiveTransform", Form::kWord},        {"Camera", Form::kStringParams},
    {"Sampler", Form::kStringParams},        {"Film", Form::kStringParams},
    {"PixelFilter", Form::kStringParams},    {"Integrator", Form::kStringParams},
    {"Accelerator", Form::kStringParams},    {"Shape", Form::kStringParams},
    {"Material", Form::kStringParams},       {"LightSource", Form::kStringParams},
    {"AreaLightSource", Form::kStringParams}, {"MakeNamedMaterial", Form::kStringParams},
    {"MakeNamedMedium", Form::kStringParams}, {"Attribute", Form::kStringParams},
    {"Texture", Form::kTexture},             {"MediumInterface", Form::kMedium},
    {"Option", Form::kParams},
};

const Grammar* find_grammar(std::string_view name) {
  for (const auto& g : kGrammar)
    if (g.name == name) return &g;
  return nullptr;
}

bool is_bool_word(const Token& t) { return t.is_word("true") || t.is_word("false"); }

std::string expect_string(PbrtLexer& lex, const Directive& d, const char* what) {
  Token t = lex.next();
  if (!t.is(TokenKind::kString))
    pbrt_error(t.loc, fmt::format("{} expects {} in quotes, not {}", d.name, what, t.describe()));
  return PbrtLexer::unescape(t);
}

Param parse_param(PbrtLexer& lex, const Token& decl) {
  Param p;
  p.loc = decl.loc;
  std::string text = PbrtLexer::unescape(decl);
  std::vector<std::string> words;
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    size_t b = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i > b) words.push_back(text.substr(b, i - b));
  }
  if (words.size() != 2)
    pbrt_error(decl.loc, fmt::format("expected a parameter declaration \"type name\", not \"{}\"", text));
  auto type = param_type_from_name(words[0]);
  if (!type) pbrt_error(decl.loc, fmt::format("unknown parameter type \"{}\" in \"{}\"", words[0], text));
  p.type = *type;
  p.name = words[1];

  auto take = [&](const Token& v) {
    if (v.is(TokenKind::kNumber)) {
      p.numbers.push_back(v.number);
    } else if (v.is(TokenKind::kString)) {
      std::string s = PbrtLexer::unescape(v);
      if (p.type == ParamType::kBool && (s == "true" || s == "false"))
        p.bools.push_back(s == "true");
      else
        p.strings.push_back(std::move(s));
    } else if (is_bool_word(v)) {
      p.bools.push_back(v.text == "true");
    } else {
      return false;
    }
    return true;
  };
  Token first = lex.next();
  if (first.is(TokenKind::kOpen)) {
    if (p.type != ParamType::kBool && p.type != ParamType::kString && p.type != ParamType::kTexture) {
      // A mesh's points and indices can be millions of numbers: reserved at once (on huge
      // pages where large), where growing the list by doubling copied it again and again.
      const size_t n = lex.words_before_close(size_t(1) << 26);
      p.numbers.reserve(n);
      advise_huge_pages(p.numbers.data(), n * sizeof(double));
    }
    while (true) {
      Token v = lex.next();
      if (v.is(TokenKind::kClose)) break;
      if (!take(v))
        pbrt_error(v.loc, fmt::format("missing ']': the '[' at {}:{} is not closed before {}", first.loc.line,
                                      first.loc.col, v.describe()));
    }
  } else if (!take(first)) {
    pbrt_error(first.loc, fmt::format("parameter \"{}\" has no value (found {})", text, first.describe()));
  }

  // The values must fit the type.
  const std::string decl_text = p.declaration();
  bool numeric = p.type != ParamType::kBool && p.type != ParamType::kString && p.type != ParamType::kTexture;
  if (p.type == ParamType::kSpectrum) {
    if (!p.bools.empty() || (!p.numbers.empty() && !p.strings.empty()))
      pbrt_error(p.loc, fmt::format("\"{}\" takes wavelength-value pairs or the name of a spectrum", decl_text));
    if (p.strings.size() > 1) pbrt_error(p.loc, fmt::format("\"{}\" takes one spectrum name, not {}", decl_text, p.strings.size()));
    if (p.numbers.size() % 2 != 0)
      pbrt_error(p.loc, fmt::format("\"{}\" takes wavelength-value pairs; {} numbers were given", decl_text, p.numbers.size()));
    if (p.count() == 0) pbrt_error(p.loc, fmt::format("\"{}\" has no values", decl_text));
    return p;
  }
  if (numeric && (!p.strings.empty() || !p.bools.empty()))
    pbrt_error(p.loc, fmt::format("\"{}\" takes numbers", decl_text));
  if (p.type == ParamType::kBool && (!p.numbers.empty() || !p.strings.empty()))
    pbrt_error(p.loc, fmt::format("\"{}\" takes true or false", decl_text));
  if ((p.type == ParamType::kString || p.type == ParamType::kTexture) && (!p.numbers.empty() || !p.bools.empty()))
    pbrt_error(p.loc, fmt::format("\"{}\" takes strings in quotes", decl_text));
  size_t n = p.numbers.size();
  switch (p.type) {
    case ParamType::kInteger:
      for (double v : p.numbers)
        if (v != std::floor(v)) pbrt_error(p.loc, fmt::format("\"{}\": {} is not an integer", decl_text, v));
      break;
    case ParamType::kPoint2:
    case ParamType::kVector2:
      if (n % 2) pbrt_error(p.loc, fmt::format("\"{}\" needs a multiple of 2 numbers, not {}", decl_text, n));
      break;
    case ParamType::kPoint3:
    case ParamType::kVector3:
    case ParamType::kNormal:
      if (n % 3) pbrt_error(p.loc, fmt::format("\"{}\" needs a multiple of 3 numbers, not {}", decl_text, n));
      break;
    case ParamType::kRgb:  // one colour, or a list of them (an rgbgrid medium's voxels)
      if (n == 0 || n % 3) pbrt_error(p.loc, fmt::format("\"{}\" needs 3 numbers (a multiple of 3 for a list of colours), not {}", decl_text, n));
      break;
    case ParamType::kBlackbody:
      if (n != 1) pbrt_error(p.loc, fmt::format("\"{}\" needs one number (the temperature in kelvin), not {}", decl_text, n));
      break;
    default: break;
  }
  return p;
}

void parse_params(PbrtLexer& lex, ParamList& list) {
  while (lex.peek().is(TokenKind::kString)) {
    Token decl = lex.next();
    list.params.push_back(parse_param(lex, decl));
  }
}

}  // namespace

const std::string* PbrtParser::intern(const std::string& name) {
  for (const std::string& n : m_names)
    if (n == name) return &n;
  m_names.push_back(name);
  return &m_names.back();
}

void PbrtParser::parse_file(const std::string& path) { parse_text(read_text_file(path), path); }

void PbrtParser::parse_text(const std::string& text, const std::string& path) {
  m_main_folder = fs::path(path).parent_path().string();
  parse(text, path, FileLoc{});
}

std::string PbrtParser::resolve(const std::string& name, const std::string& including_file) const {
  fs::path p(name);
  if (p.is_absolute()) return p.string();
  fs::path local = (fs::path(including_file).parent_path() / p).lexically_normal();
  if (fs::exists(local)) return local.string();
  fs::path main = (fs::path(m_main_folder) / p).lexically_normal();
  if (fs::exists(main)) return main.string();
  return local.string();
}

void PbrtParser::include(const Directive& d, bool import) {
  std::string path = resolve(d.strings[0], d.loc.name());
  std::error_code ec;
  std::string canonical = fs::weakly_canonical(path, ec).string();
  if (ec) canonical = path;
  for (size_t i = 0; i < m_stack.size(); ++i) {
    if (m_stack[i] != canonical) continue;
    std::string chain;
    for (size_t j = i; j < m_stack.size(); ++j) chain += *m_stack_names[j] + " -> ";
    pbrt_error(d.loc, fmt::format("{} would start an include cycle: {}{}", d.name, chain, path));
  }
  if (int(m_stack.size()) >= kMaxIncludeDepth)
    pbrt_error(d.loc, fmt::format("{} nested more than {} files deep", d.name, kMaxIncludeDepth));
  if (!fs::exists(path)) pbrt_error(d.loc, fmt::format("{}: cannot open \"{}\"", d.name, path));
  // A device or a FIFO would block or never end.
  if (!fs::is_regular_file(path, ec)) pbrt_error(d.loc, fmt::format("{}: \"{}\" is not a regular file", d.name, path));
  // Without cycles, files that include one another several times still multiply: the work and
  // the text kept are bounded by these totals, checked before each file is read.
  if (++m_files > kMaxFiles) pbrt_error(d.loc, fmt::format("{}: the scene reads more than {} files", d.name, kMaxFiles));
  uintmax_t size = fs::file_size(path, ec);
  if (ec || m_all_text.size() + size > kMaxTotalBytes)
    pbrt_error(d.loc, fmt::format("{}: the scene's files add up to more than {} bytes", d.name, kMaxTotalBytes));
  std::string text = read_text_file(path);
  if (import) m_target.begin_import(d.loc);
  parse(text, path, d.loc);
  if (import) m_target.end_import(d.loc);
}

void PbrtParser::parse(const std::string& text, const std::string& path, const FileLoc& /*included_from*/) {
  const std::string* name = intern(path);
  std::error_code ec;
  std::string canonical = fs::weakly_canonical(path, ec).string();
  m_stack.push_back(ec ? path : canonical);
  m_stack_names.push_back(name);
  // The file leaves the stack however its parsing ends.
  struct Pop {
    PbrtParser* p;
    ~Pop() {
      p->m_stack.pop_back();
      p->m_stack_names.pop_back();
    }
  } pop{this};
  m_all_text += text;
  PbrtLexer lex(text, name);
  while (true) {
    Token t = lex.next();
    if (t.is(TokenKind::kEnd)) break;
    if (!t.is(TokenKind::kWord)) pbrt_error(t.loc, fmt::format("expected a directive, not {}", t.describe()));
    const Grammar* g = find_grammar(t.text);
    if (!g) {
      m_diag.warn(t.loc, fmt::format("unknown directive '{}' was skipped", t.text));
      // Skip its arguments: everything up to the next bare word outside brackets.
      int depth = 0;
      while (true) {
        const Token& n = lex.peek();
        if (n.is(TokenKind::kEnd)) break;
        if (depth == 0 && n.is(TokenKind::kWord) && !is_bool_word(n)) break;
        if (n.is(TokenKind::kOpen)) ++depth;
        if (n.is(TokenKind::kClose) && depth > 0) --depth;
        lex.next();
      }
      continue;
    }
    Directive d;
    d.name = std::string(t.text);
    d.loc = t.loc;
    switch (g->form) {
      case Form::kNone: break;
      case Form::kNumbers:
        for (int i = 0; i < g->count; ++i) {
          Token v = lex.next();
          if (!v.is(TokenKind::kNumber))
            pbrt_error(v.loc, fmt::format("{} expects {} numbers; found {}", d.name, g->count, v.describe()));
          d.numbers.push_back(v.number);
        }
        break;
      case Form::kMatrix: {
        Token open = lex.next();
        if (!open.is(TokenKind::kOpen))
          pbrt_error(open.loc, fmt::format("{} expects '[' and 16 numbers; found {}", d.name, open.describe()));
        while (true) {
          Token v = lex.next();
          if (v.is(TokenKind::kClose)) break;
          if (!v.is(TokenKind::kNumber))
            pbrt_error(v.loc, fmt::format("missing ']': the '[' at {}:{} is not closed before {}", open.loc.line,
                                          open.loc.col, v.describe()));
          d.numbers.push_back(v.number);
        }
        if (d.numbers.size() != 16) pbrt_error(open.loc, fmt::format("{} expects 16 numbers, not {}", d.name, d.numbers.size()));
        break;
      }
      case Form::kString: d.strings.push_back(expect_string(lex, d, "a name")); break;
      case Form::kWord: {
        Token w = lex.next();
        if (!w.is(TokenKind::kWord)) pbrt_error(w.loc, fmt::format("{} expects StartTime, EndTime or All, not {}", d.name, w.describe()));
        d.strings.emplace_back(w.text);
        break;
      }
      case Form::kStringParams:
        d.strings.push_back(expect_string(lex, d, "a type"));
        parse_params(lex, d.params);
        break;
      case Form::kTexture:
        d.strings.push_back(expect_string(lex, d, "a name"));
        d.strings.push_back(expect_string(lex, d, "a type (\"float\" or \"spectrum\")"));
        d.strings.push_back(expect_string(lex, d, "a class"));
        parse_params(lex, d.params);
        break;
      case Form::kMedium:
        d.strings.push_back(expect_string(lex, d, "a medium name"));
        if (lex.peek().is(TokenKind::kString)) d.strings.push_back(expect_string(lex, d, "a medium name"));
        break;
      case Form::kParams: {
        Token decl = lex.next();
        if (!decl.is(TokenKind::kString)) pbrt_error(decl.loc, fmt::format("{} expects a parameter, not {}", d.name, decl.describe()));
        d.params.params.push_back(parse_param(lex, decl));
        break;
      }
    }
    if (d.name == "Include" || d.name == "Import")
      include(d, d.name == "Import");
    else
      m_target.directive(d);
  }
}

}  // namespace tray
