#include "io/json_reader.h"

#include <fmt/core.h>

#include <cctype>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace tray {

namespace {

std::string type_name(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::string: return "a string";
    case Json::value_t::array: return "an array";
    case Json::value_t::object: return "an object";
    case Json::value_t::discarded: return "nothing";
    default: return "a number";
  }
}

void line_col(const std::string& text, size_t byte, long& line, long& col) {
  line = 1;
  col = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
}

}  // namespace

Json parse_json(const std::string& text, const std::string& file, int max_depth, size_t max_values) {
  // The callback sees every key with the depth of its object; a stack of key sets finds
  // duplicates, which nlohmann::json would otherwise resolve silently.
  std::vector<std::set<std::string>> keys;
  std::string problem;
  size_t problem_depth = 0;
  size_t values = 0;
  auto cb = [&](int depth, Json::parse_event_t ev, Json& parsed) {
    // A value takes 16 bytes and more in memory, from 2 bytes of text ("1,"): bounded apart
    // from the file's size.
    if ((ev == Json::parse_event_t::value || ev == Json::parse_event_t::object_start || ev == Json::parse_event_t::array_start) &&
        ++values > max_values)
      throw InputError(located(file, 0, fmt::format("the JSON holds more than {} values", max_values)));
    switch (ev) {
      case Json::parse_event_t::object_start:
        keys.emplace_back();
        [[fallthrough]];
      case Json::parse_event_t::array_start:
        if (depth >= max_depth) throw InputError(located(file, 0, fmt::format("the JSON nests deeper than {} levels", max_depth)));
        break;
      case Json::parse_event_t::object_end:
        if (!keys.empty()) keys.pop_back();
        break;
      case Json::parse_event_t::key:
        if (!keys.empty() && !keys.back().insert(parsed.get<std::string>()).second) {
          problem = fmt::format("duplicate key \"{}\"", parsed.get<std::string>());
          problem_depth = size_t(depth);
          throw InputError(located(file, 0, problem));
        }
        break;
      default:
        break;
    }
    return true;
  };
  try {
    return Json::parse(text, cb, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const Json::parse_error& e) {
    long line, col;
    line_col(text, e.byte > 0 ? e.byte - 1 : 0, line, col);
    std::string what = e.what();
    // nlohmann's message is "[json.exception.parse_error.101] parse error at line L, column C: ..."
    auto pos = what.find(": ");
    if (pos != std::string::npos) what = what.substr(pos + 2);
    auto lc = what.find("at line");
    if (lc != std::string::npos) {
      auto colon = what.find(": ", lc);
      if (colon != std::string::npos) what = what.substr(colon + 2);
    }
    throw InputError(located(file, line, "invalid JSON: " + what, col));
  } catch (const Json::out_of_range& e) {
    // A number too large for a double ("1e999"): nlohmann names the token but not where it is,
    // so the message points at the token's first appearance as a number.
    std::string what = e.what();
    auto q = what.find('\'');
    std::string token = q == std::string::npos ? "" : what.substr(q + 1, what.rfind('\'') - q - 1);
    long line = 0, col = 0;
    for (size_t at = token.empty() ? std::string::npos : text.find(token); at != std::string::npos; at = text.find(token, at + 1)) {
      char before = at > 0 ? text[at - 1] : ' ';
      if (std::isalnum(static_cast<unsigned char>(before)) || before == '.' || before == '"') continue;
      line_col(text, at, line, col);
      break;
    }
    throw InputError(located(file, line, fmt::format("invalid JSON: the number {} is out of range", token), col));
  }
}

void JsonPath::fail(const std::string& what) const {
  throw InputError(fmt::format("{}: error: {}: {}", *file, path.empty() ? "(document)" : path, what));
}

namespace {

// Every number of a scene ends up a 32-bit float, in which one beyond its range is infinite.
void check_float_range(double v, const JsonPath& at) {
  if (!std::isfinite(v)) at.fail("the number is not finite");
  if (std::fabs(v) > std::numeric_limits<float>::max())
    at.fail(fmt::format("{} is out of range (tray's numbers are 32-bit floats, at most 3.4e38)", v));
}

}  // namespace

double read_number(const Json& j, const JsonPath& at) {
  if (!j.is_number()) at.fail("expected a number, found " + type_name(j));
  double v = j.get<double>();
  check_float_range(v, at);
  return v;
}

double read_number(const Json& j, const JsonPath& at, double lo, double hi) {
  double v = read_number(j, at);
  if (v < lo || v > hi) at.fail(fmt::format("{} is out of range [{}, {}]", v, lo, hi));
  return v;
}

long long read_integer(const Json& j, const JsonPath& at, long long lo, long long hi) {
  if (!j.is_number_integer()) {
    if (j.is_number_float()) {
      double d = j.get<double>();
      if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9e15) return read_integer(Json((long long)d), at, lo, hi);
    }
    at.fail("expected an integer, found " + type_name(j));
  }
  long long v;
  if (j.is_number_unsigned()) {
    auto u = j.get<unsigned long long>();
    if (u > (unsigned long long)hi) at.fail(fmt::format("{} is out of range [{}, {}]", u, lo, hi));
    v = (long long)u;
  } else {
    v = j.get<long long>();
  }
  if (v < lo || v > hi) at.fail(fmt::format("{} is out of range [{}, {}]", v, lo, hi));
  return v;
}

bool read_bool(const Json& j, const JsonPath& at) {
  if (!j.is_boolean()) at.fail("expected true or false, found " + type_name(j));
  return j.get<bool>();
}

std::string read_string(const Json& j, const JsonPath& at) {
  if (!j.is_string()) at.fail("expected a string, found " + type_name(j));
  return j.get<std::string>();
}

std::vector<double> read_numbers(const Json& j, const JsonPath& at, size_t count) {
  if (!j.is_array() || j.size() != count) at.fail(fmt::format("expected {} numbers", count));
  std::vector<double> v(count);
  for (size_t i = 0; i < count; ++i) {
    if (!j[i].is_number()) at.fail(fmt::format("expected {} numbers", count));
    v[i] = j[i].get<double>();
    check_float_range(v[i], at.index(i));
  }
  return v;
}

Vec3 read_vec3(const Json& j, const JsonPath& at) {
  auto v = read_numbers(j, at, 3);
  return Vec3(float(v[0]), float(v[1]), float(v[2]));
}

Rgb read_rgb(const Json& j, const JsonPath& at, float lo, float hi) {
  Rgb c;
  if (j.is_number()) {
    float g = float(read_number(j, at));
    c = Rgb(g);
  } else if (j.is_array() && j.size() == 3 && j[0].is_number() && j[1].is_number() && j[2].is_number()) {
    auto v = read_numbers(j, at, 3);
    c = Rgb(float(v[0]), float(v[1]), float(v[2]));
  } else {
    at.fail("expected a number or 3 numbers (RGB)");
  }
  for (int i = 0; i < 3; ++i)
    if (c[i] < lo || c[i] > hi) at.fail(fmt::format("{} is out of range [{}, {}]", c[i], lo, hi));
  return c;
}

JsonObject::JsonObject(const Json& j, JsonPath at) : m_j(j), m_at(std::move(at)) {
  if (!j.is_object()) m_at.fail("expected an object, found " + type_name(j));
}

bool JsonObject::has(const std::string& key) const { return m_j.contains(key); }

const Json& JsonObject::required(const std::string& key) {
  auto it = m_j.find(key);
  if (it == m_j.end()) m_at.fail(fmt::format("missing required field \"{}\"", key));
  m_used.insert(key);
  return *it;
}

const Json* JsonObject::optional(const std::string& key) {
  auto it = m_j.find(key);
  if (it == m_j.end()) return nullptr;
  m_used.insert(key);
  return &*it;
}

double JsonObject::number(const std::string& key, double def, double lo, double hi) {
  const Json* v = optional(key);
  return v ? read_number(*v, at(key), lo, hi) : def;
}

long long JsonObject::integer(const std::string& key, long long def, long long lo, long long hi) {
  const Json* v = optional(key);
  return v ? read_integer(*v, at(key), lo, hi) : def;
}

bool JsonObject::boolean(const std::string& key, bool def) {
  const Json* v = optional(key);
  return v ? read_bool(*v, at(key)) : def;
}

std::string JsonObject::string(const std::string& key) { return read_string(required(key), at(key)); }

std::string JsonObject::string(const std::string& key, const std::string& def) {
  const Json* v = optional(key);
  return v ? read_string(*v, at(key)) : def;
}

Vec3 JsonObject::vec3(const std::string& key) { return read_vec3(required(key), at(key)); }

Vec3 JsonObject::vec3(const std::string& key, Vec3 def) {
  const Json* v = optional(key);
  return v ? read_vec3(*v, at(key)) : def;
}

Rgb JsonObject::rgb(const std::string& key, Rgb def, float lo, float hi) {
  const Json* v = optional(key);
  return v ? read_rgb(*v, at(key), lo, hi) : def;
}

Rgb JsonObject::rgb(const std::string& key, float lo, float hi) { return read_rgb(required(key), at(key), lo, hi); }

void JsonObject::finish() const {
  for (auto it = m_j.begin(); it != m_j.end(); ++it) {
    if (m_used.count(it.key())) continue;
    if (it.key() == "comment" && it.value().is_string()) continue;
    m_at.key(it.key()).fail("unknown key");
  }
}

}  // namespace tray
