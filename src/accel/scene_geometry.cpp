#include "accel/scene_geometry.h"

#include <algorithm>
#include <bit>
#include <stdexcept>

#include "core/hash_permute.h"
#include "materials/opacity.h"
#include "scene/instance.h"

namespace tray {

uint32_t SceneGeometry::mesh_by_search(uint32_t local) const {
  return uint32_t(std::upper_bound(m_mesh_offsets.begin(), m_mesh_offsets.end(), local) - m_mesh_offsets.begin()) - 1;
}

SceneGeometry::SceneGeometry(std::span<const Shape> shapes, std::span<const Mesh> meshes, std::span<const Material> materials,
                             std::span<const Texture> textures, std::span<const Instance> instances, std::span<const Object> objects)
    : m_shapes(shapes), m_meshes(meshes), m_instances(instances), m_objects(objects), m_materials(materials), m_textures(textures) {
  uint64_t total = shapes.size();
  for (const Mesh& m : meshes) {
    m_mesh_offsets.push_back(uint32_t(total - shapes.size()));
    total += m.geom.triangle_count();
  }
  const uint64_t instance_begin = total;
  total += instances.size();
  if (total >= (uint64_t(1) << 32) - 1) throw std::length_error("the scene has more than 2^32 - 2 primitives");
  m_count = uint32_t(total);
  m_instance_begin = uint32_t(instance_begin);
  for (const Shape& s : shapes) m_bounds.expand(s.bounds());
  for (const Mesh& m : meshes)
    for (Vec3 p : m.geom.positions) m_bounds.expand(p);
  for (uint32_t i = 0; i < instances.size(); ++i) m_bounds.expand(bounds(m_instance_begin + i));

  // Per-hit tests: cut-outs, and fibres on the tubes of curves.
  auto cut_out = [&](uint32_t material) { return material < materials.size() && materials[material].has_alpha(); };
  auto fibre = [&](uint32_t material) { return material < materials.size() && materials[material].is_fibre(); };
  const bool fibres = std::any_of(materials.begin(), materials.end(), [](const Material& m) { return m.is_fibre(); }) &&
                      std::any_of(meshes.begin(), meshes.end(), [](const Mesh& m) { return m.geom.fibres; });
  if (!fibres && std::none_of(materials.begin(), materials.end(), [](const Material& m) { return m.has_alpha(); })) return;
  auto flags = std::make_shared<std::vector<uint8_t>>(m_count, uint8_t(0));
  for (size_t i = 0; i < shapes.size(); ++i) (*flags)[i] = cut_out(shapes[i].material) ? kCutOut : 0;
  size_t prim = shapes.size();
  for (const Mesh& m : meshes)
    for (uint32_t tri = 0; tri < m.geom.triangle_count(); ++tri) {
      const uint32_t material = m.material_of(tri);
      (*flags)[prim++] = uint8_t((cut_out(material) ? kCutOut : 0) | (m.geom.fibres && fibre(material) ? kFibre : 0));
    }
  m_flags = std::move(flags);
}

bool SceneGeometry::alpha_passes(uint32_t prim, const Ray& ray, float t, Vec2 uv) const {
  uint32_t material;
  Vec2 st;
  Vec3 n;
  if (prim < shape_count()) {
    const Shape& s = m_shapes[prim];
    material = s.material;
    const SurfacePoint sp = s.surface(ray, Hit{t, prim, uv});
    st = sp.uv;
    n = sp.ng;
  } else {
    auto [m, tri] = mesh_triangle(prim);
    const Mesh& mesh = m_meshes[m];
    material = mesh.material_of(tri);
    const uint32_t* i = &mesh.geom.indices[3 * size_t(tri)];
    const Vec3 p0 = mesh.geom.positions[i[0]];
    n = normalize(cross(mesh.geom.positions[i[1]] - p0, mesh.geom.positions[i[2]] - p0));  // the side does not matter to a texture
    if (mesh.geom.uvs.empty())
      st = uv;
    else
      st = mesh.geom.uvs[i[0]] * (1 - uv.x - uv.y) + mesh.geom.uvs[i[1]] * uv.x + mesh.geom.uvs[i[2]] * uv.y;
  }
  const float a = opacity(m_materials[material], m_textures, TexturePoint{st, ray.o + ray.d * t, n});
  if (a >= 1) return true;
  if (!(a > 0)) return false;
  // A uniform number from the ray's origin and direction (pbrt-v4's HashFloat(r.o, r.d)).
  auto bits = [](float f) { return uint64_t(std::bit_cast<uint32_t>(f)); };
  uint64_t h = hash_combine(bits(ray.o.x) | bits(ray.o.y) << 32, bits(ray.o.z) | bits(ray.d.x) << 32);
  h = hash_combine(h, bits(ray.d.y) | bits(ray.d.z) << 32);
  return hash_to_float(h) < a;
}

Bounds3 SceneGeometry::bounds(uint32_t prim) const {
  if (prim < shape_count()) return m_shapes[prim].bounds();
  if (is_instance(prim)) {
    const Instance& in = m_instances[instance_of(prim)];
    return in.world_bounds(m_objects[in.object].geometry.bounds());
  }
  Vec3 a, b, c;
  triangle(prim, a, b, c);
  Bounds3 box;
  box.expand(a);
  box.expand(b);
  box.expand(c);
  return box;
}

bool SceneGeometry::intersect_opaque(uint32_t prim, const Ray& ray, float& t, Vec2& uv) const {
  if (prim < shape_count()) return m_shapes[prim].intersect(ray, t, uv);
  Vec3 a, b, c;
  triangle(prim, a, b, c);
  return intersect_triangle(ray.o, RayShear(ray.d), ray.t_max, a, b, c, t, uv, m_flags && ((*m_flags)[prim] & kFibre));
}

bool SceneGeometry::intersect_instance(uint32_t prim, const Ray& ray, Hit& hit) const {
  const Instance& in = m_instances[instance_of(prim)];
  Hit inner;
  if (!m_objects[in.object].accel.intersect(in.ray_to_object(ray), inner)) return false;
  hit = {inner.t, prim, inner.uv, inner.prim};
  return true;
}

bool SceneGeometry::instance_occludes(uint32_t prim, const Ray& ray) const {
  const Instance& in = m_instances[instance_of(prim)];
  return m_objects[in.object].accel.occluded(in.ray_to_object(ray));
}

bool SceneGeometry::intersect(uint32_t prim, const Ray& ray, Hit& hit) const {
  if (is_instance(prim)) return intersect_instance(prim, ray, hit);
  float t;
  Vec2 uv;
  // Scenes without cut-outs take the geometric test alone.
  if (!intersect_opaque(prim, ray, t, uv)) return false;
  if (has_alpha(prim) && !alpha_passes(prim, ray, t, uv)) return false;
  hit = {t, prim, uv};
  return true;
}

bool SceneGeometry::occludes(uint32_t prim, const Ray& ray) const {
  if (is_instance(prim)) return instance_occludes(prim, ray);
  float t;
  Vec2 uv;
  return intersect_opaque(prim, ray, t, uv) && (!has_alpha(prim) || alpha_passes(prim, ray, t, uv));
}

}  // namespace tray
