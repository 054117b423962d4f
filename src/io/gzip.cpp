#include "io/gzip.h"

#include <fmt/core.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>

#include "core/error.h"
#include "core/huge_pages.h"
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
  // A gzip member ends with its size mod 2^32 (RFC 1952, ISIZE). The last one's sizes the
  // output at once, where growing it by doubling copied most of it again, and the buffer asks
  // for huge pages before it is written. Only a hint: it is bounded by max_bytes and by what
  // deflate can make of the input (at most 1032 bytes out per byte in), and the output still
  // grows past it when it is wrong (several members, a damaged or hostile trailer).
  if (bytes.size() >= 18) {
    const auto* t = reinterpret_cast<const unsigned char*>(bytes.data() + bytes.size() - 4);
    const size_t isize = size_t(t[0]) | size_t(t[1]) << 8 | size_t(t[2]) << 16 | size_t(t[3]) << 24;
    const size_t most = bytes.size() > max_bytes / 1032 ? max_bytes : bytes.size() * 1032;
    const size_t hint = std::min(isize, most);
    out.reserve(hint);
    advise_huge_pages(out.data(), hint);
  }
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
    // Output in steps that double from 4 KiB to a chunk, within the buffer's capacity, so that
    // the buffer grows with the data only. When it is full, one byte of room more shows whether
    // the data would go on. A buffer at its capacity (the trailer's size reached, say) first
    // takes what comes into a small spill, so that only more data, not the end of the stream,
    // makes it grow.
    const size_t before = out.size();
    unsigned char probe;
    char spill[4096];
    const bool spilling = before < max_bytes && before > 0 && before == out.capacity();
    if (spilling) {
      z.next_out = reinterpret_cast<unsigned char*>(spill);
      z.avail_out = uInt(std::min(sizeof spill, max_bytes - before));
    } else if (before < max_bytes) {
      size_t room = std::min({std::clamp(before, size_t(4096), kChunk), max_bytes - before, out.capacity() - before});
      out.resize(before + room);
      z.next_out = reinterpret_cast<unsigned char*>(out.data() + before);
      z.avail_out = uInt(room);
    } else {
      z.next_out = &probe;
      z.avail_out = 1;
    }
    const uInt room = z.avail_out;
    int r = inflate(&z, Z_NO_FLUSH);
    if (spilling) {
      out.append(spill, room - z.avail_out);
    } else if (before < max_bytes) {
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
