#include "geometry/triangle_mesh.h"

#include <fmt/core.h>

#include <cmath>

namespace tray {

TriangleFault triangle_fault(Vec3 a, Vec3 b, Vec3 c) {
  if (!is_finite(a) || !is_finite(b) || !is_finite(c)) return TriangleFault::kDegenerate;
  Vec3 cr = cross(b - a, c - a);
  float l2 = length_squared(cr);
  if (l2 > 0 && std::isfinite(l2)) return TriangleFault::kNone;
  // Not a number or infinite: an edge or the cross product overflowed.
  return l2 == 0 ? TriangleFault::kDegenerate : TriangleFault::kTooLarge;
}

std::string DroppedTriangles::describe() const {
  auto count = [](size_t n, const char* what) { return fmt::format("{} {}{}", n, n == 1 ? "triangle" : "triangles", what); };
  std::string s;
  if (degenerate) s = fmt::format("{} degenerate {}", degenerate, degenerate == 1 ? "triangle" : "triangles");
  if (degenerate && too_large) s += " and ";
  if (too_large) s += count(too_large, " too large for single precision (edges beyond about 4e9)");
  return s;
}

DroppedTriangles remove_degenerate_triangles(TriangleMesh& m) {
  DroppedTriangles dropped;
  size_t kept = 0, n = m.triangle_count();
  bool per_face = !m.face_material.empty();
  for (size_t t = 0; t < n; ++t) {
    Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
    TriangleFault fault = triangle_fault(a, b, c);
    dropped.add(fault);
    if (fault != TriangleFault::kNone) continue;
    for (int k = 0; k < 3; ++k) m.indices[3 * kept + k] = m.indices[3 * t + k];
    if (per_face) m.face_material[kept] = m.face_material[t];
    ++kept;
  }
  m.indices.resize(3 * kept);
  if (per_face) m.face_material.resize(kept);
  return dropped;
}

}  // namespace tray
