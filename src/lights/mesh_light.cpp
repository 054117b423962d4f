#include "lights/mesh_light.h"

#include <algorithm>

#include "core/warp.h"

namespace tray {

void MeshLight::finish(const Mesh& m) {
  geometry = &m;
  cdf.resize(triangles.size());
  area.resize(triangles.size());
  double acc = 0;
  for (size_t i = 0; i < triangles.size(); ++i) {
    Vec3 a, b, c;
    m.vertices(triangles[i], a, b, c);
    area[i] = 0.5f * length(cross(b - a, c - a));
    acc += double(area[i]);
    cdf[i] = float(acc);
  }
  total_area = float(acc);
  for (float& v : cdf) v = float(double(v) / acc);
  if (!cdf.empty()) cdf.back() = 1.0f;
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
  Vec3 a, b, c;
  geometry->vertices(triangles[i], a, b, c);
  Vec2 bc = square_to_triangle(u);
  Vec3 p = a * (1 - bc.x - bc.y) + b * bc.x + c * bc.y;
  const SurfacePoint sp = geometry->surface(triangles[i], bc);
  const Vec3 n = sp.ng;
  Vec3 d = p - ref;
  float r2 = dot(d, d);
  if (r2 == 0) return std::nullopt;
  Vec3 wi = d / std::sqrt(r2);
  float cos_l = std::fabs(dot(n, wi));
  if (cos_l == 0) return std::nullopt;
  Rgb L = (two_sided || dot(n, -wi) > 0) ? radiance_at(i, sp.uv) : Rgb(0.0f);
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
