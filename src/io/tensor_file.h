// The tensor files of the RGL material database (Dupuy and Jakob 2018), which pbrt-v4 and
// Mitsuba read for measured BRDFs (".bsdf"): named arrays of numbers in one little-endian file.
//
//   "tensor_file\0"  12 bytes
//   version          2 bytes, 1 and 0
//   field count      uint32
//   each field       uint16 name length, the name, uint16 dimension count, uint8 type,
//                    uint64 offset of its data from the file's start, uint64 size of each
//                    dimension (C order: the last contiguous)
//
// Types: 1 uint8, 2 int8, 3 uint16, 4 int16, 5 uint32, 6 int32, 7 uint64, 8 int64, 9 float16,
// 10 float32, 11 float64.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace tray {

struct TensorField {
  enum Type : uint8_t { kUInt8 = 1, kInt8, kUInt16, kInt16, kUInt32, kInt32, kUInt64, kInt64, kFloat16, kFloat32, kFloat64 };
  Type type = kUInt8;
  std::vector<uint64_t> shape;
  std::vector<uint8_t> bytes;
  uint64_t count() const;
  // The values as floats (float32 fields only).
  std::vector<float> floats() const;
};

struct TensorFile {
  std::string path;
  std::map<std::string, TensorField> fields;
  // The field, or an InputError naming the file and the missing field.
  const TensorField& field(const std::string& name) const;
};

// Reads a tensor file. Throws InputError naming the file and what is wrong with it: not a
// tensor file, another version, a field whose data lies beyond the file's end, and so on.
TensorFile read_tensor_file(const std::string& path);
// The same from the bytes of a file (`path` names it in messages).
TensorFile parse_tensor_file(const std::vector<uint8_t>& bytes, const std::string& path);

}  // namespace tray
