// What an accelerator sees of the scene: a list of primitives numbered 0..count()-1, first the
// analytic shapes (spheres, discs, quads, single triangles), then every triangle of every mesh,
// then the object instances (scene/instance.h), each one primitive.
// Triangles (from shapes or meshes) can be fetched as three vertices, so that accelerators can
// store and test them in their own layout; other shapes are tested through Shape::intersect.
// Primitives whose material is a cut-out (Material::has_alpha) are tested through intersect
// too, which applies the alpha test: is_triangle is false for them, as for instances. So are
// the triangles of fibre tubes (TriangleMesh::fibres) of a fibre's material
// (Material::is_fibre), which rays meet from outside only, the side their winding faces: light
// that a fibre's model sends across the fibre leaves the tube at once. Accelerators that test
// triangles themselves may take those (is_fibre_triangle) with intersect_triangle's
// front_only.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "geometry/shape.h"
#include "materials/material.h"
#include "scene/mesh.h"
#include "textures/texture.h"

namespace tray {

struct Object;
struct Instance;

class SceneGeometry {
 public:
  SceneGeometry() = default;
  // The materials and textures are needed only when some primitive's material has alpha.
  // The instances' objects must have their accelerators built.
  SceneGeometry(std::span<const Shape> shapes, std::span<const Mesh> meshes, std::span<const Material> materials = {},
                std::span<const Texture> textures = {}, std::span<const Instance> instances = {},
                std::span<const Object> objects = {});

  uint32_t count() const { return m_count; }
  uint32_t shape_count() const { return uint32_t(m_shapes.size()); }
  std::span<const Shape> shapes() const { return m_shapes; }
  std::span<const Mesh> meshes() const { return m_meshes; }

  bool is_triangle(uint32_t prim) const {
    return (prim >= shape_count() || std::holds_alternative<Triangle>(m_shapes[prim].geometry)) && prim < m_instance_begin &&
           !(m_flags && (*m_flags)[prim]);
  }
  // A mesh triangle of a fibre tube, without cut-out: a triangle seen from its front only.
  bool is_fibre_triangle(uint32_t prim) const { return m_flags && (*m_flags)[prim] == kFibre; }
  // Whether the primitive is an instance, and which (an index into the instances).
  bool is_instance(uint32_t prim) const { return prim >= m_instance_begin; }
  uint32_t instance_of(uint32_t prim) const { return prim - m_instance_begin; }
  uint32_t instance_count() const { return uint32_t(m_instances.size()); }
  // Whether the primitive's material is a cut-out.
  bool has_alpha(uint32_t prim) const { return m_flags && ((*m_flags)[prim] & kCutOut); }
  // The vertices of a triangle primitive (is_triangle(prim) must hold).
  void triangle(uint32_t prim, Vec3& a, Vec3& b, Vec3& c) const {
    if (prim < shape_count()) {
      const Triangle& t = std::get<Triangle>(m_shapes[prim].geometry);
      a = t.p[0], b = t.p[1], c = t.p[2];
      return;
    }
    auto [mesh, tri] = mesh_triangle(prim);
    m_meshes[mesh].vertices(tri, a, b, c);
  }
  // Which mesh and triangle a primitive past the shapes (and before the instances) is.
  std::pair<uint32_t, uint32_t> mesh_triangle(uint32_t prim) const {
    uint32_t local = prim - shape_count();
    uint32_t m = 0;
    if (m_mesh_offsets.size() <= 8) {
      // Few meshes in most scenes: a linear scan of the offsets beats a binary search there.
      while (m + 1 < m_mesh_offsets.size() && local >= m_mesh_offsets[m + 1]) ++m;
    } else {
      m = mesh_by_search(local);
    }
    return {m, local - m_mesh_offsets[m]};
  }
  Bounds3 bounds(uint32_t prim) const;
  Bounds3 bounds() const { return m_bounds; }

  // Intersection of one primitive, for t in (0, ray.t_max): on a hit, writes all of `hit`. A
  // hit on a cut-out counts with probability alpha, decided by a hash of the ray (as pbrt-v4
  // does), so that the same ray always gets the same answer, whatever the accelerator or the
  // thread.
  bool intersect(uint32_t prim, const Ray& ray, Hit& hit) const;
  // Whether the primitive blocks the ray anywhere in (0, ray.t_max).
  bool occludes(uint32_t prim, const Ray& ray) const;

 private:
  bool intersect_opaque(uint32_t prim, const Ray& ray, float& t, Vec2& uv) const;
  bool intersect_instance(uint32_t prim, const Ray& ray, Hit& hit) const;
  bool instance_occludes(uint32_t prim, const Ray& ray) const;
  // The mesh of local triangle index `local` by binary search: imported scenes may hold
  // thousands of meshes. Out of line, off the hot path.
  uint32_t mesh_by_search(uint32_t local) const;
  // Whether a hit at (t, uv) on a cut-out primitive counts.
  bool alpha_passes(uint32_t prim, const Ray& ray, float t, Vec2 uv) const;

  std::span<const Shape> m_shapes;
  std::span<const Mesh> m_meshes;
  std::vector<uint32_t> m_mesh_offsets;  // first local triangle index of each mesh
  uint32_t m_count = 0;
  uint32_t m_instance_begin = ~0u;  // the first instance's primitive (count() when there are none)
  std::span<const Instance> m_instances;
  std::span<const Object> m_objects;
  Bounds3 m_bounds;
  std::span<const Material> m_materials;
  std::span<const Texture> m_textures;
  // Flags per primitive when some primitive is a cut-out or a fibre's, else null. Shared by the
  // copies every accelerator keeps.
  static constexpr uint8_t kCutOut = 1, kFibre = 2;
  std::shared_ptr<const std::vector<uint8_t>> m_flags;
};

}  // namespace tray
