// Strict reading of JSON documents: every value is read through a JsonObject that knows its
// path ("materials[2].albedo"), checks its type and range, and at the end rejects any key that
// no one asked for. Errors are InputErrors "FILE: error: PATH: what".
#pragma once
#include <nlohmann/json.hpp>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/vec.h"

namespace tray {

using Json = nlohmann::json;

// Parses text as JSON, rejecting duplicate keys, nesting deeper than max_depth and more than
// max_values values (objects, arrays, numbers, strings, ...). Syntax errors are reported as
// "FILE:LINE:COL: error: ...".
Json parse_json(const std::string& text, const std::string& file, int max_depth = 64, size_t max_values = size_t(1) << 27);

// The location of one value: the file and its JSON path.
struct JsonPath {
  const std::string* file;
  std::string path;
  JsonPath key(const std::string& k) const { return {file, path.empty() ? k : path + "." + k}; }
  JsonPath index(size_t i) const { return {file, path + "[" + std::to_string(i) + "]"}; }
  [[noreturn]] void fail(const std::string& what) const;
};

// Readers of single values; each throws an InputError naming `at` when the value is wrong.
double read_number(const Json& j, const JsonPath& at);
double read_number(const Json& j, const JsonPath& at, double lo, double hi);
long long read_integer(const Json& j, const JsonPath& at, long long lo, long long hi);
bool read_bool(const Json& j, const JsonPath& at);
std::string read_string(const Json& j, const JsonPath& at);
Vec3 read_vec3(const Json& j, const JsonPath& at);
// A colour: one number (grey) or 3 numbers, each finite and within [lo, hi].
Rgb read_rgb(const Json& j, const JsonPath& at, float lo, float hi);
std::vector<double> read_numbers(const Json& j, const JsonPath& at, size_t count);

class JsonObject {
 public:
  // Throws unless j is an object.
  JsonObject(const Json& j, JsonPath at);

  const JsonPath& path() const { return m_at; }
  bool has(const std::string& key) const;
  // The value of a required key (marking it used), or a "missing required field" error.
  const Json& required(const std::string& key);
  // The value of an optional key, marking it used.
  const Json* optional(const std::string& key);
  JsonPath at(const std::string& key) const { return m_at.key(key); }

  double number(const std::string& key, double def, double lo, double hi);
  long long integer(const std::string& key, long long def, long long lo, long long hi);
  bool boolean(const std::string& key, bool def);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& def);
  Vec3 vec3(const std::string& key);
  Vec3 vec3(const std::string& key, Vec3 def);
  Rgb rgb(const std::string& key, Rgb def, float lo, float hi);
  Rgb rgb(const std::string& key, float lo, float hi);

  // Rejects every key that was not read (except "comment", which may hold any string).
  void finish() const;

 private:
  const Json& m_j;
  JsonPath m_at;
  std::set<std::string> m_used;
};

}  // namespace tray
