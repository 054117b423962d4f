// The strict JSON reader: the bound on the number of values, and numbers that a 32-bit float
// cannot hold.
#include "io/json_reader.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "test_util.h"

namespace tray {
namespace {

const std::string kFile = "t.json";

std::string error_of(const std::string& text, size_t max_values) {
  return test::input_error_of([&] { parse_json(text, kFile, 64, max_values); });
}

TEST(JsonReader, ValuesBeyondTheBoundAreAnError) {
  // Every array, object and value counts: here one array and four numbers.
  EXPECT_EQ(error_of("[1, 2, 3, 4]", 5), "");
  EXPECT_EQ(error_of("[1, 2, 3, 4]", 4), "t.json: error: the JSON holds more than 4 values");
  EXPECT_EQ(error_of(R"({"a": {"b": [true, null, "s"]}})", 6), "");
  EXPECT_EQ(error_of(R"({"a": {"b": [true, null, "s"]}})", 5), "t.json: error: the JSON holds more than 5 values");
}

TEST(JsonReader, NumbersBeyondAFloatAreAnError) {
  Json j = parse_json(R"({"a": 3e38, "b": -1e39, "c": [0, 1e300]})", kFile);
  JsonPath root{&kFile, ""};
  EXPECT_EQ(read_number(j["a"], root.key("a")), 3e38);
  try {
    read_number(j["b"], root.key("b"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "t.json: error: b: -1e+39 is out of range (tray's numbers are 32-bit floats, at most 3.4e38)");
  }
  try {
    read_numbers(j["c"], root.key("c"), 2);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "t.json: error: c[1]: 1e+300 is out of range (tray's numbers are 32-bit floats, at most 3.4e38)");
  }
}

}  // namespace
}  // namespace tray
