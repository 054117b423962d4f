#include "io/gzip.h"

#include <fmt/core.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>

#include "core/error.h"
#include "io/scene_json.h"

namespace tray {

bool has_gzip_extension(const std::string& path) {
  if (path.size() < 3) return false;
  std::string ext = path.substr(path.size() - 3);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".gz";
}

std::string gunzip(std::string_view bytes, size_t max_bytes, const std::string& file) {
  auto fail = [&](const std::string& what) { throw InputError(located(file, 0, what)); };
  if (bytes.empty()) fail("the file is empty: no gzip data");
  z_stream z{};
  // 15 + 16: a gzip wrapper (not zlib's or raw deflate), with the largest window.
  if (inflateInit2(&z, 15 + 16) != Z_OK) fail("cannot start decompressing (zlib)");
  struct End {
    z_stream& z;
    ~End() { inflateEnd(&z); }
  } end{z};

  // The input in pieces that fit zlib's 32-bit counts.
  constexpr size_t kChunk = size_t(1) << 20;
  size_t consumed = 0;
  std::string out;
  int members = 0;          // complete members read
  bool in_member = false;   // inside a member: started and not yet ended
  size_t member_begin = 0;  // where the current member's output begins
  auto zlib_says = [&] { return std::string(z.msg ? z.msg : "zlib error"); };
  for (;;) {
    if (z.avail_in == 0) {
      if (consumed == bytes.size()) break;
      size_t n = std::min(kChunk, bytes.size() - consumed);
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + consumed));
      z.avail_in = uInt(n);
      consumed += n;
    }
    if (!in_member) {
      // Bytes after a complete member: another member follows (as `cat a.gz b.gz` makes one).
      if (members > 0 && inflateReset(&z) != Z_OK) fail("cannot restart decompressing (zlib)");
      in_member = true;
      member_begin = out.size();
    }
    // Output in steps that double from 4 KiB to a chunk, so that the buffer grows with the data
    // only. When it is full, one byte of room more shows whether the data would go on.
    const size_t before = out.size();
    unsigned char probe;
    if (before < max_bytes) {
      size_t room = std::min({std::clamp(before, size_t(4096), kChunk), max_bytes - before});
      out.resize(before + room);
      z.next_out = reinterpret_cast<unsigned char*>(out.data() + before);
      z.avail_out = uInt(room);
    } else {
      z.next_out = &probe;
      z.avail_out = 1;
    }
    const uInt room = z.avail_out;
    int r = inflate(&z, Z_NO_FLUSH);
    if (before < max_bytes) {
      out.resize(before + (room - z.avail_out));
    } else if (z.avail_out == 0) {
      fail(fmt::format("the file decompresses to more than {} bytes", max_bytes));
    }
    if (r == Z_STREAM_END) {
      in_member = false;
      ++members;
    } else if (r != Z_OK && r != Z_BUF_ERROR) {
      if (members == 0 && out.empty()) fail(fmt::format("not gzip data, or a damaged gzip header ({})", zlib_says()));
      if (out.size() == member_begin)
        fail(fmt::format("the bytes after the end of the gzip data are not gzip data ({})", zlib_says()));
      fail(fmt::format("the gzip data is damaged ({})", zlib_says()));
    }
  }
  if (in_member) fail("the gzip data ends early: the file is truncated");
  return out;
}

std::string read_gzip_file(const std::string& path, size_t max_bytes) {
  constexpr size_t kMaxCompressedBytes = size_t(4) << 30;  // as for the files tray reads as they are
  return gunzip(read_text_file(path, kMaxCompressedBytes), max_bytes, path);
}

}  // namespace tray
