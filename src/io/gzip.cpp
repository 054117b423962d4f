#include "io/gzip.h"

#include <fmt/core.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/error.h"

namespace tray {

bool has_gzip_extension(const std::string& path) {
  if (path.size() < 3) return false;
  std::string ext = path.substr(path.size() - 3);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".gz";
}

std::string read_gzip_file(const std::string& path, size_t max_bytes) {
  auto fail = [&](const std::string& what) { throw InputError(located(path, 0, what)); };
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) fail("not a regular file");
  std::ifstream f(path, std::ios::binary);
  if (!f) fail("cannot open the file");

  z_stream z{};
  // 15 + 16: a gzip wrapper (not zlib's or raw deflate), with the largest window.
  if (inflateInit2(&z, 15 + 16) != Z_OK) fail("cannot start decompressing (zlib)");
  struct End {
    z_stream& z;
    ~End() { inflateEnd(&z); }
  } end{z};

  constexpr size_t kChunk = size_t(1) << 20;
  std::vector<unsigned char> in(kChunk);
  std::string out;
  int members = 0;         // complete members read
  bool in_member = false;  // inside a member: started and not yet ended
  size_t member_begin = 0;  // where the current member's output begins
  auto zlib_says = [&] { return std::string(z.msg ? z.msg : "zlib error"); };
  for (;;) {
    if (z.avail_in == 0) {
      f.read(reinterpret_cast<char*>(in.data()), std::streamsize(in.size()));
      std::streamsize got = f.gcount();
      if (got <= 0) {
        if (f.bad()) fail("cannot read the file");
        break;  // the end of the file
      }
      z.next_in = in.data();
      z.avail_in = uInt(got);
    }
    if (!in_member) {
      // Bytes after a complete member: another member follows (as `cat a.gz b.gz` makes one).
      if (members > 0 && inflateReset(&z) != Z_OK) fail("cannot restart decompressing (zlib)");
      in_member = true;
      member_begin = out.size();
    }
    // Output in steps of at most a chunk, so that the buffer grows with the data only. When it
    // is full, one byte of room more shows whether the data would go on.
    const size_t before = out.size();
    unsigned char probe;
    if (before < max_bytes) {
      size_t room = std::min(kChunk, max_bytes - before);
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
  if (members == 0 && !in_member) fail("the file is empty: no gzip data");
  if (in_member) fail("the gzip data ends early: the file is truncated");
  return out;
}

}  // namespace tray
