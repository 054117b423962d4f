// The emissive triangles of one mesh as a single light, each of its own radiance (times a
// texture at the point's (u, v), when the light has one): a triangle is picked with probability
// proportional to its area, then a point uniformly on it, so the area density is 1 / A_total
// everywhere on the emitter; converted to solid angle as pdf_w = d^2 / (|cos_l| A_total).
#pragma once
#include <optional>
#include <vector>

#include "lights/light_sample.h"
#include "materials/opacity.h"
#include "scene/mesh.h"
#include "textures/texture.h"

namespace tray {

struct MeshLight {
  uint32_t mesh = 0;                  // index in Scene::meshes
  const Mesh* geometry = nullptr;     // set by Scene::prepare
  std::vector<uint32_t> triangles;    // the emissive triangles
  std::vector<Rgb> radiance;          // per entry of `triangles`
  std::vector<int32_t> slot;          // per mesh triangle: its entry in `triangles`, or -1
  std::vector<float> cdf;             // by area, over `triangles`; back() == 1
  std::vector<float> area;            // per entry of `triangles`
  std::vector<Vec3> normal;           // per entry: its triangle's Mesh::winding_normal
  float total_area = 0;
  bool two_sided = false;
  // Emission textures: empty, or per entry a scene texture that multiplies its radiance (-1:
  // none) and that texture's mean, which weighs the entry's choice (once finished, its mean over
  // the entry's own triangle).
  std::vector<int32_t> texture;
  std::vector<Rgb> texture_mean;
  const std::vector<Texture>* textures = nullptr;  // the scene's, set by Scene::prepare
  // The scene's materials, set by Scene::prepare when some are cut-outs: a sample on a
  // triangle of a cut-out material carries its radiance times the opacity there (AreaLight).
  const std::vector<Material>* cut_outs = nullptr;
  const std::vector<float>* mean_opacity = nullptr;  // Scene::mean_opacity, with cut_outs

  // Fills cdf, area, normal and total_area from the mesh (call once the mesh is in world
  // space), and with `textures` set, each textured entry's texture_mean over its triangle.
  void finish(const Mesh& m);

  Rgb emitted(uint32_t tri, Vec3 n, Vec3 w, const TexturePoint& q) const {
    int32_t s = slot_of(tri);
    if (s < 0 || !(two_sided || dot(n, w) > 0)) return Rgb(0.0f);
    return radiance_at(size_t(s), q);
  }
  Rgb radiance_at(size_t s, const TexturePoint& q) const {
    if (texture.empty() || texture[s] < 0) return radiance[s];
    return radiance[s] * textured_radiance(s, q);
  }
  // Entry s's texture at q; out of line, to keep the light's sampling small.
  [[gnu::noinline]] Rgb textured_radiance(size_t s, const TexturePoint& q) const;
  // Entry s's radiance averaged over the surface (with its texture's mean, and of a cut-out
  // its mean opacity), which weighs its choice.
  Rgb mean_radiance(size_t s) const {
    Rgb L = texture.empty() ? radiance[s] : radiance[s] * texture_mean[s];
    if (mean_opacity) L *= (*mean_opacity)[geometry->material_of(triangles[s])];
    return L;
  }

  // The entry of mesh triangle tri in `triangles` (-1 when it does not emit).
  int32_t slot_of(uint32_t tri) const { return slot.empty() ? int32_t(tri) : slot[tri]; }

  // A point of the emitter: a triangle picked by area, then a uniform point on it.
  std::optional<LightSample> sample_li(Vec3 ref, Vec2 u) const;
  // A uniform point on the triangle of entry s alone (its density is 1 / area[s]).
  std::optional<LightSample> sample_triangle_li(uint32_t s, Vec3 ref, Vec2 u) const;
  double power() const;

 private:
  void weigh_textures();
  std::optional<LightSample> sample_point(size_t i, Vec3 ref, Vec2 u, float area_norm) const;
};

}  // namespace tray
