#include "io/tensor_file.h"

#include <fmt/format.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace tray {

namespace {

constexpr uint64_t kMaxFileBytes = uint64_t(1) << 31;  // measured BRDFs take a few MiB
constexpr int kMaxDims = 8;

int type_bytes(uint8_t t) {
  switch (t) {
    case TensorField::kUInt8:
    case TensorField::kInt8: return 1;
    case TensorField::kUInt16:
    case TensorField::kInt16:
    case TensorField::kFloat16: return 2;
    case TensorField::kUInt32:
    case TensorField::kInt32:
    case TensorField::kFloat32: return 4;
    case TensorField::kUInt64:
    case TensorField::kInt64:
    case TensorField::kFloat64: return 8;
    default: return 0;
  }
}

}  // namespace

uint64_t TensorField::count() const {
  uint64_t n = 1;
  for (uint64_t s : shape) n *= s;
  return n;
}

std::vector<float> TensorField::floats() const {
  std::vector<float> v(bytes.size() / 4);
  if (type == kFloat32 && !v.empty()) std::memcpy(v.data(), bytes.data(), v.size() * 4);
  return v;
}

const TensorField& TensorFile::field(const std::string& name) const {
  auto it = fields.find(name);
  if (it == fields.end()) throw InputError(fmt::format("{}: error: the tensor file has no field \"{}\"", path, name));
  return it->second;
}

TensorFile parse_tensor_file(const std::vector<uint8_t>& bytes, const std::string& path) {
  auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}: error: {}", path, what)); };
  size_t at = 0;
  auto read = [&](void* out, size_t n, const char* what) {
    if (bytes.size() - at < n) fail(fmt::format("the file ends inside {} (at byte {})", what, at));
    std::memcpy(out, bytes.data() + at, n);
    at += n;
  };
  char header[12];
  if (bytes.size() < 18 || std::memcmp(bytes.data(), "tensor_file", 12) != 0)
    fail("not a tensor file (a measured BRDF, .bsdf): it does not begin with \"tensor_file\"");
  read(header, 12, "the header");
  uint8_t version[2];
  read(version, 2, "the header");
  if (version[0] != 1 || version[1] != 0) fail(fmt::format("tensor file version {}.{}; tray reads version 1.0", version[0], version[1]));
  uint32_t n_fields;
  read(&n_fields, 4, "the header");
  TensorFile file;
  file.path = path;
  uint64_t copied = 0;  // fields do not overlap in a tensor file: their sizes add up to at most its own
  for (uint32_t f = 0; f < n_fields; ++f) {
    uint16_t name_length;
    read(&name_length, 2, "a field's name");
    if (bytes.size() - at < name_length) fail(fmt::format("the file ends inside the name of field {}", f));
    std::string name(reinterpret_cast<const char*>(bytes.data() + at), name_length);
    at += name_length;
    uint16_t dims;
    uint8_t type;
    uint64_t offset;
    read(&dims, 2, fmt::format("field \"{}\"", name).c_str());
    read(&type, 1, fmt::format("field \"{}\"", name).c_str());
    read(&offset, 8, fmt::format("field \"{}\"", name).c_str());
    const int size = type_bytes(type);
    if (size == 0) fail(fmt::format("field \"{}\" has unknown type {}", name, int(type)));
    if (dims > kMaxDims) fail(fmt::format("field \"{}\" has {} dimensions; at most {}", name, dims, kMaxDims));
    TensorField field;
    field.type = TensorField::Type(type);
    uint64_t total = uint64_t(size);
    for (int d = 0; d < dims; ++d) {
      uint64_t extent;
      read(&extent, 8, fmt::format("field \"{}\"", name).c_str());
      if (extent != 0 && total > bytes.size() / extent) fail(fmt::format("field \"{}\" is larger than the file", name));
      total *= extent;
      field.shape.push_back(extent);
    }
    if (offset > bytes.size() || total > bytes.size() - offset)
      fail(fmt::format("the data of field \"{}\" ({} bytes at offset {}) lie beyond the file's end ({} bytes)", name, total, offset,
                       bytes.size()));
    copied += total;
    if (copied > bytes.size()) fail(fmt::format("the fields' data up to \"{}\" add up to more than the file's {} bytes", name, bytes.size()));
    if (file.fields.count(name)) fail(fmt::format("field \"{}\" appears twice", name));
    field.bytes.assign(bytes.begin() + std::ptrdiff_t(offset), bytes.begin() + std::ptrdiff_t(offset + total));
    file.fields.emplace(std::move(name), std::move(field));
  }
  return file;
}

TensorFile read_tensor_file(const std::string& path) {
  auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}: error: {}", path, what)); };
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail("cannot open the file");
  if (!std::filesystem::is_regular_file(path, ec)) fail("not a regular file");
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) fail("cannot read the file's size");
  if (size > kMaxFileBytes) fail(fmt::format("{} bytes; tray reads tensor files of up to 2 GiB", size));
  std::ifstream in(path, std::ios::binary);
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size))) fail("cannot read the file");
  return parse_tensor_file(bytes, path);
}

}  // namespace tray
