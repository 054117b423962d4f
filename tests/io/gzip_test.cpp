// gzip-compressed files: what read_gzip_file returns, and how it refuses what it cannot read.
#include "io/gzip.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/rng.h"
#include "io/ply.h"
#include "test_util.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

// gzip members of `parts`, one after another, as one file's bytes.
std::string gzip(std::initializer_list<std::string> parts) {
  std::string out;
  for (const std::string& text : parts) {
    z_stream z{};
    EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY), Z_OK);
    std::string buf(deflateBound(&z, uLong(text.size())) + 64, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
    z.avail_in = uInt(text.size());
    z.next_out = reinterpret_cast<Bytef*>(buf.data());
    z.avail_out = uInt(buf.size());
    EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
    buf.resize(z.total_out);
    deflateEnd(&z);
    out += buf;
  }
  return out;
}

class GzipFiles : public ::testing::Test {
 protected:
  void TearDown() override { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& bytes) {
    std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  // read_gzip_file refuses the file with a message that names it and says `phrase`.
  void expect_refused(const std::string& bytes, const std::string& phrase, size_t max = size_t(1) << 30) {
    std::string path = write("bad.gz", bytes);
    try {
      read_gzip_file(path, max);
      ADD_FAILURE() << "accepted; expected: " << phrase;
    } catch (const InputError& e) {
      std::string m = e.what();
      EXPECT_EQ(m.rfind(path + ": error: ", 0), 0u) << m;
      EXPECT_NE(m.find(phrase), std::string::npos) << m;
    }
  }
  fs::path dir = test::temp_dir("gzip");
};

// Several megabytes that compress well, with some randomness so that no chunk repeats.
std::string sample_text() {
  Pcg32 rng(3, 4);
  std::string s;
  while (s.size() < 3'500'000) s += "vertex " + std::to_string(rng.next_below(100000)) + " 0.25 0.5\n";
  return s;
}

TEST_F(GzipFiles, MembersDecompressInOrder) {
  const std::string text = sample_text(), tail = "end\n";
  EXPECT_EQ(read_gzip_file(write("a.gz", gzip({text})), size_t(1) << 30), text);
  EXPECT_EQ(read_gzip_file(write("b.gz", gzip({text, tail, ""})), size_t(1) << 30), text + tail);
  EXPECT_EQ(read_gzip_file(write("c.gz", gzip({""})), 0), "");
  // Exactly at the limit is allowed; a byte past it is not.
  EXPECT_EQ(read_gzip_file(write("d.gz", gzip({text})), text.size()), text);
  expect_refused(gzip({text}), "decompresses to more than " + std::to_string(text.size() - 1) + " bytes", text.size() - 1);
  expect_refused(gzip({text, "x"}), "decompresses to more than", text.size());
}

TEST_F(GzipFiles, TheTrailersSizeSizesTheOutputOnlyWithinBounds) {
  // One member: the output is allocated once, at the size its trailer gives.
  const std::string text = sample_text();
  const std::string whole = read_gzip_file(write("a.gz", gzip({text})), size_t(1) << 30);
  EXPECT_EQ(whole, text);
  EXPECT_EQ(whole.capacity(), text.size());
  // A short member before a long one: the last trailer is too small a hint, and the output
  // grows past it.
  EXPECT_EQ(read_gzip_file(write("b.gz", gzip({text, "x"})), size_t(1) << 30), text + "x");
  // A truncated file whose last four bytes claim 4 GiB is refused without trusting them.
  std::string lying = gzip({"abc"}).substr(0, 12) + "\xff\xff\xff\xff\xff\xff\xff\xff";
  expect_refused(lying, "gzip data");
}

TEST_F(GzipFiles, DamagedTruncatedAndForeignFilesAreRefused) {
  const std::string good = gzip({sample_text()});
  expect_refused("", "empty");
  expect_refused("ply\nformat ascii 1.0\n", "not gzip data");
  expect_refused(good.substr(0, good.size() / 2), "truncated");
  expect_refused(good.substr(0, 5), "truncated");
  std::string flipped = good;
  for (size_t i = good.size() / 3; i < good.size() / 3 + 16; ++i) flipped[i] = char(~flipped[i]);
  expect_refused(flipped, "damaged");
  std::string bad_crc = good;
  bad_crc[bad_crc.size() - 6] ^= 1;  // the trailer's CRC-32
  expect_refused(bad_crc, "damaged");
  expect_refused(good + std::string(16, '\0'), "bytes after the end of the gzip data are not gzip data");
  EXPECT_TRUE(has_gzip_extension("a/mesh.ply.GZ"));
  EXPECT_FALSE(has_gzip_extension("a/mesh.ply"));
  EXPECT_FALSE(has_gzip_extension("gz"));
}

TEST_F(GzipFiles, CompressedPlyMeshesLoadAsTheirPlainFiles) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  TriangleMesh plain = load_ply(write("m.ply", ply));
  TriangleMesh packed = load_ply(write("m.ply.gz", gzip({ply})));
  EXPECT_EQ(packed.indices, plain.indices);
  ASSERT_EQ(packed.positions.size(), plain.positions.size());
  for (size_t i = 0; i < plain.positions.size(); ++i) EXPECT_EQ(packed.positions[i].x, plain.positions[i].x);
  // Errors in the decompressed text name the compressed file and the line of the text.
  std::string bad = ply;
  bad.replace(bad.find("1 1 0"), 5, "1 x 0");
  std::string path = write("bad.ply.gz", gzip({bad}));
  try {
    load_ply(path);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":12: error: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace tray
