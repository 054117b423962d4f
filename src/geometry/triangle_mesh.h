// A triangle mesh as flat arrays, as loaded from OBJ or PLY files.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.h"

namespace tray {

struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;            // empty, or one per position
  std::vector<Vec2> uvs;                // empty, or one per position
  std::vector<uint32_t> indices;        // three per triangle, into positions
  std::vector<int32_t> face_material;   // empty, or one per triangle (index into the file's materials, -1 none)
  // Closed tubes that stand for thin curves (geometry/curve.h), their vertex normals pointing
  // out: rays that leave a fibre's model (Hair) into the tube pass its back faces.
  bool fibres = false;

  size_t triangle_count() const { return indices.size() / 3; }
};

// Why a triangle cannot be rendered. Its normal is found in single precision from the cross
// product of two edges, whose squared length must be a positive float: a triangle with edges
// longer than about 4e9 (whose squared doubled area exceeds 3.4e38) is too large, one of zero
// area (or with non-finite vertices) degenerate.
enum class TriangleFault { kNone, kDegenerate, kTooLarge };
TriangleFault triangle_fault(Vec3 a, Vec3 b, Vec3 c);

// The triangles a loader left out, by reason.
struct DroppedTriangles {
  size_t degenerate = 0, too_large = 0;
  size_t total() const { return degenerate + too_large; }
  void add(TriangleFault f) { (f == TriangleFault::kTooLarge ? too_large : degenerate) += f != TriangleFault::kNone; }
  // "3 degenerate triangles", "1 triangle too large for single precision (edges beyond about
  // 4e9)", or both joined by "and".
  std::string describe() const;
};

// Removes the triangles that cannot be rendered; says how many and why.
DroppedTriangles remove_degenerate_triangles(TriangleMesh& mesh);

}  // namespace tray
