// Writes tensor files (io/tensor_file.h) for tests: named float32 or uint8 arrays.
#pragma once
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace tray::tensor_test {

struct Array {
  std::string name;
  uint8_t type;  // 1 uint8, 10 float32
  std::vector<uint64_t> shape;
  std::vector<uint8_t> bytes;
};

inline Array floats(std::string name, std::vector<uint64_t> shape, const std::vector<float>& v) {
  Array a{std::move(name), 10, std::move(shape), std::vector<uint8_t>(v.size() * 4)};
  if (!v.empty()) std::memcpy(a.bytes.data(), v.data(), v.size() * 4);
  return a;
}
inline Array bytes(std::string name, const std::string& s) {
  return {std::move(name), 1, {uint64_t(s.size())}, std::vector<uint8_t>(s.begin(), s.end())};
}

// The file's bytes: header, field table, then each field's data in order.
inline std::vector<uint8_t> encode(const std::vector<Array>& fields) {
  std::vector<uint8_t> out;
  // resize and memcpy rather than insert, of which GCC 12 warns falsely (-Wstringop-overflow).
  auto put = [&](const void* p, size_t n) {
    const size_t at = out.size();
    out.resize(at + n);
    if (n) std::memcpy(out.data() + at, p, n);
  };
  put("tensor_file", 12);
  const uint8_t version[2] = {1, 0};
  put(version, 2);
  const uint32_t n = uint32_t(fields.size());
  put(&n, 4);
  size_t table = 0;
  for (const Array& a : fields) table += 2 + a.name.size() + 2 + 1 + 8 + 8 * a.shape.size();
  uint64_t offset = out.size() + table;
  for (const Array& a : fields) {
    const uint16_t len = uint16_t(a.name.size()), dims = uint16_t(a.shape.size());
    put(&len, 2);
    put(a.name.data(), a.name.size());
    put(&dims, 2);
    put(&a.type, 1);
    put(&offset, 8);
    for (uint64_t e : a.shape) put(&e, 8);
    offset += a.bytes.size();
  }
  for (const Array& a : fields) put(a.bytes.data(), a.bytes.size());
  return out;
}

inline void write(const std::string& path, const std::vector<uint8_t>& b) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

}  // namespace tray::tensor_test
