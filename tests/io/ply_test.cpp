#include "io/ply.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

// A folder of its own for each test, removed afterwards.
class PlyFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("tray_ply_" + std::to_string(getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  std::string write(const std::string& name, const std::string& bytes) {
    std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  // Loads `bytes` as a file and expects an InputError that starts "FILE:LINE: error: " (or
  // "FILE: error: " for line 0) and contains `phrase`.
  void expect_error(const std::string& bytes, long line, const std::string& phrase) {
    std::string path = write("bad.ply", bytes);
    std::string where = line > 0 ? path + ":" + std::to_string(line) + ": error: " : path + ": error: ";
    try {
      load_ply(path);
      ADD_FAILURE() << "no error; expected: " << phrase;
    } catch (const InputError& e) {
      std::string msg = e.what();
      EXPECT_TRUE(msg.starts_with(where)) << msg << "\n  expected to start with: " << where;
      EXPECT_NE(msg.find(phrase), std::string::npos) << msg << "\n  expected to contain: " << phrase;
    }
  }

  fs::path dir;
};

// Builds binary data in either byte order.
struct Bytes {
  bool big = false;
  std::string s;
  template <class T>
  Bytes& put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof v);
    if (big) std::reverse(b, b + sizeof b);
    s.append(b, sizeof b);
    return *this;
  }
};

const char* kTwoTriangles =
    "ply\n"
    "format ascii 1.0\n"
    "comment two triangles of a unit square\n"
    "obj_info made by hand\n"
    "element vertex 4\n"
    "property float x\n"
    "property float y\n"
    "property float z\n"
    "element face 2\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "0 0 0\n"         // line 12
    "1 0 0.5\n"
    "1 1 -2.25\n"
    "0 1 1e-3\n"
    "3 0 1 2\n"       // line 16
    "3 0 2 3\n";

TEST_F(PlyFiles, AsciiPositionsAndIndicesAreExact) {
  TriangleMesh m = load_ply(write("square.ply", kTwoTriangles));
  ASSERT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.positions[1], Vec3(1, 0, 0.5f));
  EXPECT_EQ(m.positions[2], Vec3(1, 1, -2.25f));
  EXPECT_EQ(m.positions[3], Vec3(0, 1, 1e-3f));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_TRUE(m.normals.empty());
  EXPECT_TRUE(m.uvs.empty());
  EXPECT_TRUE(m.face_material.empty());
}

TEST_F(PlyFiles, AsciiQuadIsAFanWithNormalsAndUvs) {
  std::string text =
      "ply\r\n"
      "format ascii 1.0\r\n"
      "element vertex 4\r\n"
      "property float x\r\nproperty float y\r\nproperty float z\r\n"
      "property float nx\r\nproperty float ny\r\nproperty float nz\r\n"
      "property float s\r\nproperty float t\r\n"
      "element face 1\r\n"
      "property list uchar uint vertex_index\r\n"
      "end_header\r\n"
      "0 0 0  0 0 1  0 0\r\n"
      "1 0 0  0 0 1  1 0\r\n"
      "1 1 0  0 0 1  1 1\r\n"
      "0 1 0  0 0 -1  0.25 0.75\r\n"
      "4 0 1 2 3\r\n";
  TriangleMesh m = load_ply(write("quad.ply", text));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  ASSERT_EQ(m.normals.size(), 4u);
  ASSERT_EQ(m.uvs.size(), 4u);
  EXPECT_EQ(m.normals[0], Vec3(0, 0, 1));
  EXPECT_EQ(m.normals[3], Vec3(0, 0, -1));
  EXPECT_EQ(m.uvs[3].x, 0.25f);
  EXPECT_EQ(m.uvs[3].y, 0.75f);
}

TEST_F(PlyFiles, AsciiSkipsOtherElementsAndProperties) {
  std::string text =
      "ply\n"
      "format ascii 1.0\n"
      "element camera 1\n"
      "property float fov\n"
      "property list uchar float path\n"
      "element vertex 3\n"
      "property uchar red\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property list int int neighbours\n"
      "element face 1\n"
      "property int flags\n"
      "property list uchar int vertex_indices\n"
      "property list uchar float weights\n"
      "element edge 2\n"
      "property int vertex1\nproperty int vertex2\n"
      "end_header\n"
      "45 3 1.5 2.5 3.5\n"
      "255 0 0 0 2 1 2\n"
      "7 2 0 0 0\n"
      "0 0 3 0 0\n"
      "9 3 2 1 0 2 0.5 0.5\n"
      "0 1\n"
      "1 2\n";
  TriangleMesh m = load_ply(write("extras.ply", text));
  ASSERT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(m.positions[1], Vec3(2, 0, 0));
  EXPECT_EQ(m.positions[2], Vec3(0, 3, 0));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{2, 1, 0}));
}

// Writes one binary mesh (a quad with normals and uvs, an extra vertex property, an extra
// element with a list before the faces) in the chosen byte order.
std::string binary_quad(bool big) {
  std::string header = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") + " 1.0\n" +
                       "element vertex 4\n"
                       "property float x\nproperty float y\nproperty float z\n"
                       "property uchar alpha\n"
                       "property double nx\nproperty double ny\nproperty double nz\n"
                       "property float texture_u\nproperty float texture_v\n"
                       "element material 1\n"
                       "property list ushort short ids\n"
                       "element face 1\n"
                       "property list uchar int vertex_indices\n"
                       "property short tag\n"
                       "end_header\n";
  Bytes b{big, header};
  const float p[4][3] = {{0, 0, 0}, {2, 0, 0}, {2, 3, 0}, {0, 3, 0.125f}};
  for (int i = 0; i < 4; ++i) {
    b.put(p[i][0]).put(p[i][1]).put(p[i][2]).put(uint8_t(200));
    b.put(0.0).put(-1.0).put(double(i));
    b.put(float(i) / 4).put(1.0f - float(i) / 4);
  }
  b.put(uint16_t(3)).put(int16_t(-1)).put(int16_t(5)).put(int16_t(7));
  b.put(uint8_t(4)).put(int32_t(3)).put(int32_t(2)).put(int32_t(1)).put(int32_t(0)).put(int16_t(42));
  return b.s;
}

void expect_binary_quad(const TriangleMesh& m) {
  ASSERT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.positions[2], Vec3(2, 3, 0));
  EXPECT_EQ(m.positions[3], Vec3(0, 3, 0.125f));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{3, 2, 1, 3, 1, 0}));
  ASSERT_EQ(m.normals.size(), 4u);
  EXPECT_EQ(m.normals[2], Vec3(0, -1, 2));
  ASSERT_EQ(m.uvs.size(), 4u);
  EXPECT_EQ(m.uvs[1].x, 0.25f);
  EXPECT_EQ(m.uvs[1].y, 0.75f);
}

TEST_F(PlyFiles, BinaryLittleEndianRoundTrip) { expect_binary_quad(load_ply(write("le.ply", binary_quad(false)))); }

TEST_F(PlyFiles, BinaryBigEndianRoundTrip) { expect_binary_quad(load_ply(write("be.ply", binary_quad(true)))); }

TEST_F(PlyFiles, BinaryAcceptsEveryScalarType) {
  Bytes b{false,
          "ply\nformat binary_little_endian 1.0\n"
          "element vertex 3\n"
          "property int16 x\nproperty uint8 y\nproperty float64 z\n"
          "property char c\nproperty ushort us\nproperty uint u\nproperty int32 i\nproperty float32 f\nproperty int8 i8\n"
          "property uint16 u16\nproperty uint32 u32\nproperty short s\nproperty int in\nproperty double d\n"
          "element face 1\n"
          "property list int32 uint16 vertex_indices\n"
          "end_header\n"};
  const int xy[3][2] = {{-1, 0}, {300, 0}, {-1, 255}};
  for (int i = 0; i < 3; ++i) {
    b.put(int16_t(xy[i][0])).put(uint8_t(xy[i][1])).put(double(i) * 0.5);
    b.put(int8_t(-3)).put(uint16_t(1)).put(uint32_t(2)).put(int32_t(3)).put(4.0f).put(int8_t(5));
    b.put(uint16_t(6)).put(uint32_t(7)).put(int16_t(8)).put(int32_t(9)).put(10.0);
  }
  b.put(int32_t(3)).put(uint16_t(0)).put(uint16_t(1)).put(uint16_t(2));
  TriangleMesh m = load_ply(write("types.ply", b.s));
  ASSERT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(m.positions[0], Vec3(-1, 0, 0));
  EXPECT_EQ(m.positions[1], Vec3(300, 0, 0.5f));
  EXPECT_EQ(m.positions[2], Vec3(-1, 255, 1));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST_F(PlyFiles, DegenerateTrianglesAreSkippedWithAWarning) {
  std::string text = kTwoTriangles;
  text.replace(text.find("3 0 2 3\n"), 8, "3 0 2 2\n");
  ::testing::internal::CaptureStderr();
  TriangleMesh m = load_ply(write("degenerate.ply", text));
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_NE(err.find("1 degenerate triangle skipped"), std::string::npos) << err;
}

// ---- Malformed files ----

TEST_F(PlyFiles, MissingMagicIsAnError) { expect_error("plx\nformat ascii 1.0\n", 1, "not a PLY file"); }

TEST_F(PlyFiles, UnknownFormatIsAnError) { expect_error("ply\nformat binary_middle_endian 1.0\nend_header\n", 2, "unknown format 'binary_middle_endian'"); }

TEST_F(PlyFiles, MissingEndHeaderIsAnError) {
  std::string text = kTwoTriangles;
  text.erase(text.find("end_header\n"), 11);
  expect_error(text, 11, "'0' is not a header keyword (is 'end_header' missing?)");
  expect_error("ply\nformat ascii 1.0\nelement vertex 3\n", 3, "the file ends before 'end_header'");
}

TEST_F(PlyFiles, MissingCoordinateIsAnError) {
  std::string text = kTwoTriangles;
  text.erase(text.find("property float y\n"), 17);
  expect_error(text, 5, "element 'vertex' has no property 'y'");
}

TEST_F(PlyFiles, NegativeOrNonNumericCountIsAnError) {
  expect_error("ply\nformat ascii 1.0\ncomment\nelement vertex -4\nend_header\n", 4, "negative count -4");
  expect_error("ply\nformat ascii 1.0\nelement vertex four\nend_header\n", 3, "'four' is not an element count");
}

TEST_F(PlyFiles, UnknownPropertyTypeIsAnError) {
  std::string text = kTwoTriangles;
  text.replace(text.find("property float y"), 16, "property half y");
  expect_error(text, 7, "unknown property type");
}

TEST_F(PlyFiles, AsciiIndexOutOfRangeNamesTheLine) {
  std::string text = kTwoTriangles;
  text.replace(text.find("3 0 2 3\n"), 8, "3 0 2 4\n");
  expect_error(text, 17, "face 1 refers to vertex 4, but there are 4 vertices");
  text.replace(text.find("3 0 2 4\n"), 8, "3 0 -1 2\n");
  expect_error(text, 17, "refers to vertex -1");
}

TEST_F(PlyFiles, FaceWithTooFewVerticesIsAnError) {
  std::string text = kTwoTriangles;
  text.replace(text.find("3 0 1 2\n"), 8, "2 0 1\n");
  expect_error(text, 16, "face 0 has 2 vertices; a face needs at least 3");
}

TEST_F(PlyFiles, NonFiniteCoordinateIsAnError) {
  std::string text = kTwoTriangles;
  text.replace(text.find("1 1 -2.25\n"), 10, "1 nan -2.25\n");
  expect_error(text, 14, "vertex 2 has a non-finite position");
  text.replace(text.find("1 nan -2.25\n"), 12, "1 1e39 -2.25\n");  // finite as a double, not as a float
  expect_error(text, 14, "vertex 2 has a non-finite position");
}

TEST_F(PlyFiles, GarbageTokenIsAnError) {
  std::string text = kTwoTriangles;
  text.replace(text.find("1 0 0.5\n"), 8, "1 0x2 0.5\n");
  expect_error(text, 13, "'0x2' is not a number");
  text = kTwoTriangles;
  text.replace(text.find("3 0 2 3\n"), 8, "3 0 2.5 3\n");
  expect_error(text, 17, "'2.5' is not an integer");
  text = kTwoTriangles;
  text.replace(text.find("3 0 2 3\n"), 8, "300 0 2 3\n");
  expect_error(text, 17, "300 does not fit the type 'uchar'");
}

TEST_F(PlyFiles, WrongNumberOfValuesOnALineIsAnError) {
  std::string text = kTwoTriangles;
  text.replace(text.find("1 0 0.5\n"), 8, "1 0 0.5 7\n");
  expect_error(text, 13, "unexpected '7' after the last property of element 'vertex'");
  text = kTwoTriangles;
  text.replace(text.find("1 0 0.5\n"), 8, "1 0\n");
  expect_error(text, 13, "the line ends before item 2 of element 'vertex' is complete");
}

TEST_F(PlyFiles, TruncatedAsciiDataIsAnError) {
  std::string text = kTwoTriangles;
  text.erase(text.find("3 0 2 3\n"));
  expect_error(text, 16, "the file ends inside element 'face' (item 2 of 2)");
}

TEST_F(PlyFiles, HeaderClaimingMoreThanTheFileHoldsIsAnError) {
  std::string text = kTwoTriangles;
  text.replace(text.find("element face 2"), 14, "element face 20");
  expect_error(text, 9, "element 'face' declares 20 items, more than the");
}

TEST_F(PlyFiles, OverlongHeaderLineIsAnError) {
  // Header lines are split into words: a long one would cost 16 bytes a word first.
  std::string words;
  for (int i = 0; i < 600000; ++i) words += " w";
  expect_error("ply\nformat ascii 1.0\ncomment" + words + "\nend_header\n", 3, "the header line is longer than 1048576 bytes");
}

TEST_F(PlyFiles, TrillionFaceHeaderFailsAtOnce) {
  const std::string header =
      " 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1000000000000\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string ascii = "ply\nformat ascii" + header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string binary = "ply\nformat binary_little_endian" + header + std::string(36 + 13, '\0');
  for (const std::string& text : {ascii, binary}) {
    auto start = std::chrono::steady_clock::now();
    expect_error(text, 7, "1000000000000 faces are more than the 715827882 supported");
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  }
  EXPECT_THROW(load_ply(write("huge.ply", binary)), InputError);
  // Fewer faces than the cap, still far more than the file holds.
  std::string big = "ply\nformat binary_big_endian" + header + std::string(36 + 13, '\0');
  big.replace(big.find("1000000000000"), 13, "100000000");
  expect_error(big, 7, "element 'face' declares 100000000 items, more than the 49 bytes after the header can hold");
}

TEST_F(PlyFiles, BinaryErrorsGiveTheByteOffset) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const size_t h = header.size();
  auto vertices = [&](float bad) {
    Bytes b{false, header};
    b.put(0.0f).put(0.0f).put(0.0f).put(1.0f).put(bad).put(0.0f).put(0.0f).put(1.0f).put(0.0f);
    return b;
  };
  // An index past the vertices: the offset is that of the index.
  Bytes b = vertices(0.0f);
  b.put(uint8_t(3)).put(int32_t(0)).put(int32_t(9)).put(int32_t(2));
  expect_error(b.s, 0, "at byte " + std::to_string(h + 36 + 1 + 4) + ": face 0 refers to vertex 9, but there are 3 vertices");
  // A NaN coordinate: the offset is that of the vertex.
  b = vertices(std::nanf(""));
  b.put(uint8_t(3)).put(int32_t(0)).put(int32_t(1)).put(int32_t(2));
  expect_error(b.s, 0, "at byte " + std::to_string(h + 12) + ": vertex 1 has a non-finite position");
  // A list that claims more items than the file holds.
  b = vertices(0.0f);
  b.put(uint8_t(200)).put(int32_t(0)).put(int32_t(1)).put(int32_t(2));
  expect_error(b.s, 0, "at byte " + std::to_string(h + 36 + 1 + 12) + ": the file ends inside element 'face' (item 1 of 1)");
}

TEST_F(PlyFiles, BinaryAbsurdListCountsAreErrors) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list int int vertex_indices\nend_header\n";
  Bytes b{false, header};
  for (int i = 0; i < 9; ++i) b.put(float(i == 3 || i == 7));
  b.put(int32_t(2000000));
  for (int i = 0; i < 3; ++i) b.put(int32_t(i));
  expect_error(b.s, 0, "at byte " + std::to_string(header.size() + 36) + ": face 0 has 2000000 vertices, more than the 1000000 allowed");

  std::string other = header;
  other.insert(other.find("element face"), "element blob 1\nproperty list char float data\n");
  Bytes c{false, other};
  for (int i = 0; i < 9; ++i) c.put(float(i == 3 || i == 7));
  c.put(int8_t(-1)).put(int32_t(3)).put(int32_t(0)).put(int32_t(1)).put(int32_t(2));
  expect_error(c.s, 0, "at byte " + std::to_string(other.size() + 36) + ": a list has a negative count -1");
}

TEST_F(PlyFiles, MissingFacesOrTrianglesAreErrors) {
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n", 7,
               "no 'face' element");
  std::string text = kTwoTriangles;
  text.replace(text.find("3 0 1 2\n"), 8, "3 0 0 1\n");
  text.replace(text.find("3 0 2 3\n"), 8, "3 3 3 3\n");
  ::testing::internal::CaptureStderr();
  expect_error(text, 0, "the mesh has no triangles");
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("2 degenerate triangles skipped"), std::string::npos);
}

TEST_F(PlyFiles, MissingFileIsAnError) {
  std::string path = (dir / "absent.ply").string();
  try {
    load_ply(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": error: cannot open the file");
  }
}

// The large scanned models, when this machine has them (not needed for the suite).
TEST(PlySharedModels, LoadWhenPresent) {
  const char* path = "/work/shared/scenes/meshes/bunny.ply";
  if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
  TriangleMesh m = load_ply(path);
  EXPECT_EQ(m.positions.size(), 35947u);
  EXPECT_EQ(m.triangle_count(), 69451u);
}

}  // namespace
}  // namespace tray
