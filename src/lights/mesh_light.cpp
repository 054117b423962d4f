#include "lights/mesh_light.h"

#include <algorithm>

#include "core/warp.h"

namespace tray {

Rgb MeshLight::textured_radiance(size_t s, const TexturePoint& q) const { return eval_texture((*textures)[size_t(texture[s])], q); }

void MeshLight::finish(const Mesh& m) {
  geometry = &m;
  cdf.resize(triangles.size());
  area.resize(triangles.size());
  normal.resize(triangles.size());
  double acc = 0;
  for (size_t i = 0; i < triangles.size(); ++i) {
    Vec3 a, b, c;
    m.vertices(triangles[i], a, b, c);
    area[i] = 0.5f * length(cross(b - a, c - a));
    normal[i] = m.winding_normal(triangles[i]);
    acc += double(area[i]);
    cdf[i] = float(acc);
  }
  total_area = float(acc);
  for (float& v : cdf) v = float(double(v) / acc);
  if (!cdf.empty()) cdf.back() = 1.0f;
  if (textures) weigh_textures();
}

void MeshLight::weigh_textures() {
  // Each textured triangle's mean over its own part of the texture, from a 4x4 grid of points
  // on it, so that the light choice favours the bright parts of an emitter. The floor (a
  // twentieth of the whole texture's mean) keeps a triangle whose points all missed its
  // texture's bright texels choosable: the choice stays unbiased whatever its weights.
  for (size_t i = 0; i < triangles.size() && i < texture.size(); ++i) {
    if (texture[i] < 0) continue;
    const Texture& t = (*textures)[size_t(texture[i])];
    Rgb sum(0.0f);
    for (int k = 0; k < 16; ++k) {
      const Vec2 bc = square_to_triangle(Vec2((float(k % 4) + 0.5f) / 4, (float(k / 4) + 0.5f) / 4));
      const SurfacePoint sp = geometry->surface(triangles[i], bc);
      sum += eval_texture(t, TexturePoint{sp.uv, sp.p, sp.ng});
    }
    const Rgb whole = tray::texture_mean(t), mean = sum * (1.0f / 16);
    texture_mean[i] = Rgb(std::max(mean.r, 0.05f * whole.r), std::max(mean.g, 0.05f * whole.g), std::max(mean.b, 0.05f * whole.b));
  }
}

std::optional<LightSample> MeshLight::sample_li(Vec3 ref, Vec2 u) const {
  if (triangles.empty() || !(total_area > 0)) return std::nullopt;
  // Pick the triangle with u.x, then reuse the remainder of u.x for the point.
  size_t i = size_t(std::upper_bound(cdf.begin(), cdf.end(), u.x) - cdf.begin());
  i = std::min(i, cdf.size() - 1);
  float lo = i == 0 ? 0.0f : cdf[i - 1], width = cdf[i] - lo;
  float ux = width > 0 ? std::min((u.x - lo) / width, kOneMinusEpsilon) : 0.5f;
  return sample_point(i, ref, Vec2(ux, u.y), total_area);
}

std::optional<LightSample> MeshLight::sample_triangle_li(uint32_t s, Vec3 ref, Vec2 u) const {
  if (s >= triangles.size() || !(area[s] > 0)) return std::nullopt;
  return sample_point(s, ref, u, area[s]);
}

// A uniform point on the triangle of entry i, its solid-angle density from ref being that of
// the area density 1 / area_norm.
std::optional<LightSample> MeshLight::sample_point(size_t i, Vec3 ref, Vec2 u, float area_norm) const {
  // What Mesh::surface gives at the point, without what the sample does not read: the
  // winding's normal stored, the shading normal only for the side it turns that normal to, and
  // the texture coordinates only for a texture or a cut-out.
  const uint32_t tri = triangles[i];
  Vec3 a, b, c;
  geometry->vertices(tri, a, b, c);
  Vec2 bc = square_to_triangle(u);
  Vec3 p = a * (1 - bc.x - bc.y) + b * bc.x + c * bc.y;
  Vec3 n = normal[i], ns = n;
  geometry->shade(tri, bc, n, ns);
  Vec3 d = p - ref;
  float r2 = dot(d, d);
  if (r2 == 0) return std::nullopt;
  Vec3 wi = d / std::sqrt(r2);
  float cos_l = std::fabs(dot(n, wi));
  if (cos_l == 0) return std::nullopt;
  if (!two_sided && !(dot(n, -wi) > 0)) return std::nullopt;
  const bool textured = !texture.empty() && texture[i] >= 0;
  const Material* cut_out = cut_outs ? &(*cut_outs)[geometry->material_of(tri)] : nullptr;
  if (cut_out && !cut_out->has_alpha()) cut_out = nullptr;
  Rgb L = radiance[i];
  if (textured || cut_out) {
    const TexturePoint q{geometry->uv(tri, bc), p, n};
    if (textured) L = radiance_at(i, q);
    if (cut_out) L *= opacity(*cut_out, *textures, q);
  }
  if (L.is_black()) return std::nullopt;
  return LightSample{L, wi, p, n, r2 / (cos_l * area_norm), false, false};
}

double MeshLight::power() const {
  double p = 0;
  for (size_t i = 0; i < triangles.size(); ++i) {
    p += double(mean_radiance(i).luminance()) * double(area[i]) * kPiD * (two_sided ? 2 : 1);
  }
  return p;
}

}  // namespace tray
