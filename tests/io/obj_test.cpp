#include "io/obj.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "core/error.h"

namespace tray {
namespace {

namespace fs = std::filesystem;

// A folder of its own for each test, removed afterwards.
class ObjFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("tray_obj_" + std::to_string(getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  std::string write(const std::string& name, const std::string& text) {
    std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  // Loads `text` as bad.obj and expects an InputError that starts "FILE:LINE: error: " (or
  // "FILE: error: " for line 0, FILE being `file` in the test folder) and contains `phrase`.
  void expect_error(const std::string& text, long line, const std::string& phrase, const std::string& file = "bad.obj") {
    std::string path = write("bad.obj", text);
    std::string named = (dir / file).string();
    std::string where = line > 0 ? named + ":" + std::to_string(line) + ": error: " : named + ": error: ";
    try {
      load_obj(path);
      ADD_FAILURE() << "no error; expected: " << phrase;
    } catch (const InputError& e) {
      std::string msg = e.what();
      EXPECT_TRUE(msg.starts_with(where)) << msg << "\n  expected to start with: " << where;
      EXPECT_NE(msg.find(phrase), std::string::npos) << msg << "\n  expected to contain: " << phrase;
    }
  }

  fs::path dir;
};

float area(const TriangleMesh& m, size_t t) {
  Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
  return 0.5f * length(cross(b - a, c - a));
}

const char* kThreeVertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST_F(ObjFiles, MaterialsAndFaceMaterialsComeFromTheMtl) {
  write("looks.mtl",
        "# two materials\n"
        "newmtl red\n"
        "Kd 0.8 0.1 0.1\n"
        "Ks 0.2 0.3 0.4\n"
        "Ns 32\n"
        "newmtl lamp\n"
        "Kd 0 0 0\n"
        "Ke 5 4 3\n");
  std::string path = write("scene.obj",
                           "mtllib looks.mtl\n"
                           "v 0 0 0\nv 1 0 0\nv 1 1 0\n"
                           "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                           "usemtl red\n"
                           "f 1 2 3\n"
                           "usemtl lamp\n"
                           "f 4 5 6 7\n");
  ObjMesh o = load_obj(path);
  ASSERT_EQ(o.materials.size(), 2u);
  EXPECT_EQ(o.materials[0].name, "red");
  EXPECT_EQ(o.materials[0].kd, Rgb(0.8f, 0.1f, 0.1f));
  EXPECT_EQ(o.materials[0].ks, Rgb(0.2f, 0.3f, 0.4f));
  EXPECT_EQ(o.materials[0].ns, 32.0f);
  EXPECT_EQ(o.materials[0].ke, Rgb(0));
  EXPECT_EQ(o.materials[1].name, "lamp");
  EXPECT_EQ(o.materials[1].kd, Rgb(0));
  EXPECT_EQ(o.materials[1].ke, Rgb(5, 4, 3));

  const TriangleMesh& m = o.mesh;
  ASSERT_EQ(m.triangle_count(), 3u);
  EXPECT_EQ(m.face_material, (std::vector<int32_t>{0, 1, 1}));
  // The quad is split into two triangles that cover it: its four corners, total area 1.
  std::set<uint32_t> quad(m.indices.begin() + 3, m.indices.end());
  EXPECT_EQ(quad.size(), 4u);
  for (uint32_t i : quad) EXPECT_EQ(m.positions[i].z, 1.0f);
  EXPECT_FLOAT_EQ(area(m, 1) + area(m, 2), 1.0f);
  EXPECT_FLOAT_EQ(area(m, 0), 0.5f);
}

TEST_F(ObjFiles, ASharedPositionWithDifferentUvsMakesSeparateVertices) {
  std::string path = write("uv.obj",
                           "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                           "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                           "f 1/1 2/2 3/3\n"
                           "f 1/5 3/3 4/4\n");
  TriangleMesh m = load_obj(path).mesh;
  ASSERT_EQ(m.positions.size(), 5u);
  ASSERT_EQ(m.uvs.size(), 5u);
  EXPECT_TRUE(m.normals.empty());
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 3, 2, 4}));
  EXPECT_EQ(m.positions[0], m.positions[3]);
  EXPECT_EQ(m.uvs[0].x, 0.0f);
  EXPECT_EQ(m.uvs[3].x, 0.5f);
  EXPECT_EQ(m.uvs[3].y, 0.5f);
  EXPECT_TRUE(m.face_material.empty());
}

TEST_F(ObjFiles, NormalsAndRelativeIndicesAreRead) {
  std::string path = write("n.obj",
                           "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                           "vn 0 0 1\nvn 0 0.6 0.8\n"
                           "f -3//-2 -2//-1 -1//-2\n");
  TriangleMesh m = load_obj(path).mesh;
  ASSERT_EQ(m.positions.size(), 3u);
  ASSERT_EQ(m.normals.size(), 3u);
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(m.normals[0], Vec3(0, 0, 1));
  EXPECT_EQ(m.normals[1], Vec3(0, 0.6f, 0.8f));
  EXPECT_EQ(m.positions[1], Vec3(1, 0, 0));
}

TEST_F(ObjFiles, NormalsOnOnlySomeFacesAreDroppedWithAWarning) {
  std::string path = write("mixed.obj",
                           "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n"
                           "f 1//1 2//1 3//1\n"
                           "f 1 3 4\n");
  ::testing::internal::CaptureStderr();
  TriangleMesh m = load_obj(path).mesh;
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(m.normals.empty());
  EXPECT_EQ(m.positions.size(), 4u);  // without normals, corners at one position are one vertex
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_NE(err.find("3 of 6 face corners have no normal"), std::string::npos) << err;
}

TEST_F(ObjFiles, MissingMtlIsOnlyAWarning) {
  std::string path = write("lonely.obj", std::string("mtllib nowhere.mtl\n") + kThreeVertices + "usemtl gold\nf 1 2 3\n");
  ::testing::internal::CaptureStderr();
  ObjMesh o = load_obj(path);
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(o.mesh.triangle_count(), 1u);
  EXPECT_TRUE(o.materials.empty());
  EXPECT_TRUE(o.mesh.face_material.empty());
  // Both warnings name the line that caused them.
  EXPECT_NE(err.find(path + ":1: warning: cannot open the material library"), std::string::npos) << err;
  EXPECT_NE(err.find("nowhere.mtl"), std::string::npos) << err;
  EXPECT_NE(err.find(path + ":5: warning: material [ 'gold' ] not found in .mtl"), std::string::npos) << err;
}

TEST_F(ObjFiles, DegenerateTrianglesAreSkippedWithAWarning) {
  std::string path = write("flat.obj", std::string(kThreeVertices) + "f 1 2 3\nf 1 2 2\n");
  ::testing::internal::CaptureStderr();
  TriangleMesh m = load_obj(path).mesh;
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(m.triangle_count(), 1u);
  EXPECT_NE(err.find(path + ": warning: 1 degenerate triangle skipped"), std::string::npos) << err;
}

TEST_F(ObjFiles, TrianglesOfPolygonsThatCannotBeTriangulatedCountAsSkipped) {
  // A pentagon with every corner on one line: tinyobjloader's ear clipping gives up on it.
  std::string path = write("line.obj", std::string(kThreeVertices) + "v 2 0 0\nv 3 0 0\nv 4 0 0\nv 5 0 0\nf 1 2 3\nf 1 2 4 5 6\n");
  ::testing::internal::CaptureStderr();
  TriangleMesh m = load_obj(path).mesh;
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(m.triangle_count(), 1u);
  EXPECT_NE(err.find(path + ": warning: 3 degenerate triangles skipped"), std::string::npos) << err;
}

// ---- Malformed files ----

TEST_F(ObjFiles, IndexPastTheEndNamesTheLine) {
  expect_error(std::string(kThreeVertices) + "# a comment\nf 1 2 9\nf 1 2 3\n", 5, "a face refers to vertex 9, but the file has 3");
}

TEST_F(ObjFiles, ZeroIndexIsAnError) {
  expect_error(std::string(kThreeVertices) + "f 1 0 2\n", 4, "index 0 in the face corner '0' (OBJ indices start at 1)");
}

TEST_F(ObjFiles, RelativeIndexBeforeTheFirstVertexIsAnError) {
  expect_error(std::string(kThreeVertices) + "f -1 -2 -5\n", 4, "relative index -5 in the face corner '-5' reaches before the first of the 3 vertices");
}

TEST_F(ObjFiles, TexcoordAndNormalIndicesAreChecked) {
  expect_error(std::string(kThreeVertices) + "vt 0 0\nf 1/1 2/5 3/1\n", 5, "a face refers to texture coordinate 5, but the file has 1");
  expect_error(std::string(kThreeVertices) + "vn 0 0 1\nf 1//1 2//1 3//2\n", 5, "a face refers to normal 2, but the file has 1");
}

TEST_F(ObjFiles, NonFiniteCoordinateIsAnError) {
  expect_error("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", 2, "a vertex position has the non-finite value 'nan'");
  expect_error("v 0 0 0\nv 1 0 0\nv 0 1e999 0\nf 1 2 3\n", 3, "'1e999' in a vertex position is out of range");
  expect_error(std::string(kThreeVertices) + "vn 0 inf 1\n", 4, "a normal has the non-finite value 'inf'");
  // Finite as a double, infinite as the float tinyobjloader stores.
  expect_error("v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n", 2, "'1e39' in a vertex position is out of range");
  expect_error(std::string(kThreeVertices) + "vn 0 -1e300 1\n", 4, "'-1e300' in a normal is out of range");
}

TEST_F(ObjFiles, GarbageNumberIsAnError) {
  expect_error("v 0 0 0\nv 1 abc 0\n", 2, "'abc' in a vertex position is not a number");
  expect_error("v 0 0 0\nv 1 0\n", 2, "a vertex position needs 3 numbers, this line has 2");
  expect_error(std::string(kThreeVertices) + "vt 0.5x 0\n", 4, "'0.5x' in a texture coordinate is not a number");
}

TEST_F(ObjFiles, OverlongLineIsAnError) {
  const std::string line(size_t(1) << 20, '1');
  // Lines end at "\n", "\r\n" and "\r", as the checking pass counts them.
  expect_error("v 0 0 0\r\nv 1 0 0\rv 0 1 0\n# " + line + "\n", 4, "the line is longer than 1048576 bytes");
  write("long.mtl", "newmtl a\nKd 1 1 1\n\n" + line + "1\n");
  expect_error("mtllib long.mtl\n" + std::string(kThreeVertices) + "f 1 2 3\n", 4, "the line is longer than 1048576 bytes", "long.mtl");
}

TEST_F(ObjFiles, TwoGigabyteLineIsRefusedBeforeTheFileIsRead) {
  // A sparse file: a first line of 2.5 GB of zero bytes, refused after its first megabyte.
  std::string path = write("huge.obj", "");
  fs::resize_file(path, (size_t(5) << 30) / 2);
  auto start = std::chrono::steady_clock::now();
  try {
    load_obj(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":1: error: the line is longer than 1048576 bytes");
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST_F(ObjFiles, MalformedFaceIsAnError) {
  expect_error(std::string(kThreeVertices) + "f 1 2\n", 4, "a face needs at least 3 vertices, this one has 2");
  expect_error(std::string(kThreeVertices) + "f 1/1/1/1 2 3\n", 4, "'1/1/1/1' is not a face corner");
  expect_error(std::string(kThreeVertices) + "f 1/ 2/ 3/\n", 4, "'' in the face corner '1/' is not an index");
  expect_error(std::string(kThreeVertices) + "f 1 2 three\n", 4, "'three' in the face corner 'three' is not an index");
}

TEST_F(ObjFiles, WindowsLineEndingsKeepTheLineNumbers) {
  expect_error("v 0 0 0\r\nv 1 0 0\r\n\r\nv 0 1 0\r\nf 1 2 4\r\n", 5, "a face refers to vertex 4, but the file has 3");
}

TEST_F(ObjFiles, TinyobjloaderErrorsKeepTheirLine) {
  expect_error(std::string(kThreeVertices) + "f 1 2 3\nl 1 0\n", 5, "zero value");
}

TEST_F(ObjFiles, BadMtlValueNamesTheMtlFile) {
  write("hot.mtl", "newmtl hot\nKe 1e999 0 0\n");
  expect_error(std::string("mtllib hot.mtl\n") + kThreeVertices + "usemtl hot\nf 1 2 3\n", 2, "material 'hot': Ke (inf, 0, 0) must be finite", "hot.mtl");
  // The line of the material's key, in the second of two materials and after blank lines and
  // comments; a repeated key is named by its last line, the one whose value is used.
  write("two.mtl", "newmtl a\nKd 0.5 0.5 0.5\nPr 0.5\n\n# a comment\nnewmtl b\n  Kd 0.2 0.2 0.2\nPr 0.1\nPr -2\nNi 1.5\n");
  expect_error(std::string("mtllib two.mtl\n") + kThreeVertices + "usemtl b\nf 1 2 3\n", 9, "material 'b': Pr -2 must be finite and not negative", "two.mtl");
  // A value tinyobjloader fills in from another key (d from Tr) is named by that key's line.
  write("tr.mtl", "newmtl glass\nillum 7\nTr 2\n");
  expect_error(std::string("mtllib tr.mtl\n") + kThreeVertices + "usemtl glass\nf 1 2 3\n", 3, "d (or 1 - Tr) -1 must be finite", "tr.mtl");
}

TEST_F(ObjFiles, NoTrianglesIsAnError) {
  expect_error(kThreeVertices, 0, "the mesh has no triangles");
  ::testing::internal::CaptureStderr();
  expect_error(std::string(kThreeVertices) + "f 1 1 2\n", 0, "the mesh has no triangles");
  ::testing::internal::GetCapturedStderr();
}

TEST_F(ObjFiles, MissingFileIsAnError) {
  std::string path = (dir / "absent.obj").string();
  try {
    load_obj(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": error: cannot open the file");
  }
}

// The shared scanned models, when this machine has them (not needed for the suite).
TEST(ObjSharedModels, LoadWhenPresent) {
  const char* path = "/work/shared/scenes/meshes/bunny.obj";
  if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
  TriangleMesh m = load_obj(path).mesh;
  EXPECT_EQ(m.triangle_count(), 69451u);
}

}  // namespace
}  // namespace tray
