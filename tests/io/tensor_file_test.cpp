// Tensor files (io/tensor_file.h): fields read back as written; damaged files are errors that
// name the file and what is wrong, and never read beyond the file.
#include <gtest/gtest.h>

#include <filesystem>

#include <fmt/core.h>

#include "core/error.h"
#include "io/tensor_file.h"
#include "io/tensor_writer.h"

namespace tray {
namespace {

using namespace tensor_test;

std::vector<uint8_t> sample_file() {
  return encode({floats("a", {2, 3}, {1, 2, 3, 4, 5, 6}), bytes("text", "hello"), floats("empty", {0}, {})});
}

std::string error_of(const std::vector<uint8_t>& b) {
  try {
    parse_tensor_file(b, "t.bsdf");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TensorFile, FieldsReadBackAsWritten) {
  const std::string path = (std::filesystem::temp_directory_path() / "tray_tensor_test.bsdf").string();
  write(path, sample_file());
  const TensorFile f = read_tensor_file(path);
  std::filesystem::remove(path);
  ASSERT_EQ(f.fields.size(), 3u);
  const TensorField& a = f.field("a");
  EXPECT_EQ(a.type, TensorField::kFloat32);
  EXPECT_EQ(a.shape, (std::vector<uint64_t>{2, 3}));
  EXPECT_EQ(a.floats(), (std::vector<float>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(std::string(f.field("text").bytes.begin(), f.field("text").bytes.end()), "hello");
  EXPECT_EQ(f.field("empty").count(), 0u);
  EXPECT_THROW(f.field("b"), InputError);
}

TEST(TensorFile, DamagedFilesAreErrors) {
  const std::vector<uint8_t> good = sample_file();
  EXPECT_EQ(error_of(good), "");
  // Every truncation: an error, never a read past the end.
  for (size_t n = 0; n < good.size(); ++n) {
    const std::string e = error_of(std::vector<uint8_t>(good.begin(), good.begin() + std::ptrdiff_t(n)));
    EXPECT_NE(e.find("t.bsdf"), std::string::npos) << "truncated to " << n << " bytes: " << e;
  }
  std::vector<uint8_t> magic = good;
  magic[0] = 'x';
  EXPECT_NE(error_of(magic).find("not a tensor file"), std::string::npos);
  std::vector<uint8_t> version = good;
  version[12] = 2;
  EXPECT_NE(error_of(version).find("version 2.0"), std::string::npos);
  // Field "a": name length at 18, name at 20, dims at 21, type at 23, offset at 24, shape at 32.
  std::vector<uint8_t> type = good;
  type[23] = 12;
  EXPECT_NE(error_of(type).find("unknown type 12"), std::string::npos) << error_of(type);
  std::vector<uint8_t> offset = good;
  offset[24 + 6] = 1;  // far beyond the end
  EXPECT_NE(error_of(offset).find("beyond the file's end"), std::string::npos) << error_of(offset);
  std::vector<uint8_t> huge = good;
  huge[32 + 7] = 0x40;  // a first dimension of 2^62 values
  EXPECT_NE(error_of(huge).find("larger than the file"), std::string::npos) << error_of(huge);
  std::vector<uint8_t> dims = good;
  dims[21] = 200;
  EXPECT_NE(error_of(dims).find("200 dimensions"), std::string::npos) << error_of(dims);
}

TEST(TensorFile, OverlappingFieldsCannotMultiplyTheFile) {
  // Many fields naming the same bytes would copy them over and over: their sizes may add up to
  // the file's at most.
  std::vector<Array> fields;
  for (int i = 0; i < 50; ++i) fields.push_back(floats(fmt::format("f{}", i), {256}, std::vector<float>(256, 1.0f)));
  std::vector<uint8_t> b = encode(fields);
  // Point every field at the first one's data.
  uint64_t first = 0;
  size_t at = 18;
  for (int i = 0; i < 50; ++i) {
    const uint16_t len = uint16_t(b[at] | (b[at + 1] << 8));
    const size_t offset_at = at + 2 + len + 3;
    if (i == 0) std::memcpy(&first, &b[offset_at], 8);
    else std::memcpy(&b[offset_at], &first, 8);
    at = offset_at + 8 + 8;
  }
  b.resize(size_t(first) + 256 * 4 * 2);  // room for two fields' data only
  EXPECT_NE(error_of(b).find("add up to more than"), std::string::npos) << error_of(b);
}

TEST(TensorFile, MissingFilesAreErrors) {
  try {
    read_tensor_file("/nonexistent/file.bsdf");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/file.bsdf"), std::string::npos);
  }
}

}  // namespace
}  // namespace tray
