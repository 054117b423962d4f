// Reading gzip-compressed files (RFC 1952) through zlib, as pbrt scenes ship their meshes
// (mesh.ply.gz).
#pragma once
#include <string>
#include <string_view>

namespace tray {

// True when the path names a gzip file by its extension (".gz", in any case).
bool has_gzip_extension(const std::string& path);

// The decompressed bytes of a gzip file; concatenated members are read one after another.
// Throws InputError naming the file when it cannot be read, is not gzip data, is damaged or
// truncated, or when it decompresses to more than max_bytes (the buffer grows with the data
// and never beyond that, whatever the file's trailer claims).
std::string read_gzip_file(const std::string& path, size_t max_bytes);

// The same for gzip data in memory; `file` is the name errors give.
std::string gunzip(std::string_view bytes, size_t max_bytes, const std::string& file);

}  // namespace tray
