// Object instancing: a group of shapes and meshes kept once, in its own space (an Object), and
// placed in the scene any number of times, each placement with its own transform (an
// Instance). The scene's accelerator sees an instance as one primitive whose test carries the
// ray into the object's space and through the object's own accelerator; a forest of a thousand
// copies of one tree holds the tree's triangles once.
//
// The ray is transformed, not normalised: o' = M^-1 o, d' = M^-1 d, so a hit's parameter t is
// the same in both spaces and the instance's hits compare with the scene's other hits as they
// are. Objects hold no instances (one level, as pbrt-v4's) and do not emit.
#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "accel/accelerator.h"
#include "core/transform.h"
#include "geometry/shape.h"
#include "scene/mesh.h"

namespace tray {

// An affine map in single precision, the top three rows of a 4x4 matrix: what a ray needs per
// instance test, in the precision of the ray itself (Transform keeps doubles, for loading).
struct Affine3 {
  float m[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};

  static Affine3 from(const Matrix4& a) {
    Affine3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j) r.m[i][j] = float(a(i, j));
    return r;
  }
  Vec3 vector(Vec3 v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  Vec3 point(Vec3 p) const { return vector(p) + Vec3(m[0][3], m[1][3], m[2][3]); }
  // The transpose of the 3x3 part applied to v: with the inverse's matrix, a normal's map.
  Vec3 transposed(Vec3 v) const {
    return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z, m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
            m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z};
  }
};

struct Object {
  std::string name;
  std::vector<Shape> shapes;  // in the object's space; none of them emits
  std::vector<Mesh> meshes;
  SceneGeometry geometry;     // over shapes and meshes, built by Scene::prepare
  Accelerator accel;

  // The box around the shapes and meshes, in the object's space.
  Bounds3 bounds() const {
    Bounds3 b;
    for (const Shape& s : shapes) b.expand(s.bounds());
    for (const Mesh& m : meshes)
      for (Vec3 p : m.geom.positions) b.expand(p);
    return b;
  }
  uint64_t primitive_count() const {
    uint64_t n = shapes.size();
    for (const Mesh& m : meshes) n += m.geom.triangle_count();
    return n;
  }
};

struct Instance {
  uint32_t object = 0;
  Affine3 to_world, to_object;  // to_object is to_world's inverse

  Instance() = default;
  Instance(uint32_t obj, const Transform& world_from_object)
      : object(obj), to_world(Affine3::from(world_from_object.matrix())), to_object(Affine3::from(world_from_object.inverse().matrix())) {}

  // Whether both matrices are finite in single precision (a scale of 1e-30 is not: its
  // inverse overflows).
  bool finite() const {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j)
        if (!std::isfinite(to_world.m[i][j]) || !std::isfinite(to_object.m[i][j])) return false;
    return true;
  }
  Ray ray_to_object(const Ray& r) const { return Ray{to_object.point(r.o), to_object.vector(r.d), r.t_max}; }
  // A normal's world direction (by the inverse transpose), not normalised.
  Vec3 normal_to_world(Vec3 n) const { return to_object.transposed(n); }
  // The world box around the object's box `b`: its eight corners transformed.
  Bounds3 world_bounds(const Bounds3& b) const {
    Bounds3 out;
    if (b.empty()) return out;
    for (int k = 0; k < 8; ++k)
      out.expand(to_world.point(Vec3(k & 1 ? b.hi.x : b.lo.x, k & 2 ? b.hi.y : b.lo.y, k & 4 ? b.hi.z : b.lo.z)));
    // Widened by a few ulps of its size, for the rounding of the corners' products.
    const float pad = 4e-7f * (max_component(abs(out.lo)) + max_component(abs(out.hi)));
    out.lo = out.lo - Vec3(pad);
    out.hi = out.hi + Vec3(pad);
    return out;
  }
};

}  // namespace tray
