#include "media/medium.h"

#include <algorithm>
#include <cmath>

namespace tray {

Rgb VoxelGrid::lookup(Vec3 u) const {
  const float gx = u.x * float(nx) - 0.5f, gy = u.y * float(ny) - 0.5f, gz = u.z * float(nz) - 0.5f;
  const float fx = std::floor(gx), fy = std::floor(gy), fz = std::floor(gz);
  const int x = int(fx), y = int(fy), z = int(fz);
  const float dx = gx - fx, dy = gy - fy, dz = gz - fz;
  auto lerp = [](float t, Rgb a, Rgb b) { return a * (1 - t) + b * t; };
  auto row = [&](int yy, int zz) { return lerp(dx, sample(x, yy, zz), sample(x + 1, yy, zz)); };
  auto plane = [&](int zz) { return lerp(dy, row(y, zz), row(y + 1, zz)); };
  return lerp(dz, plane(z), plane(z + 1));
}

Rgb VoxelGrid::max() const {
  Rgb m(0.0f);
  for (const Rgb& v : values) m = Rgb(std::max(m.r, v.r), std::max(m.g, v.g), std::max(m.b, v.b));
  return m;
}

void Medium::prepare() {
  if (!grid) return;
  const Rgb a = grid->a ? grid->a->max() : Rgb(1.0f), s = grid->s ? grid->s->max() : Rgb(1.0f);
  majorant = sigma_a * a + sigma_s * s;
}

MediumPoint Medium::at(Vec3 p) const {
  const Vec3 u = grid->to_unit.point(p);
  MediumPoint mp{sigma_a, sigma_s, emission};
  if (grid->a) mp.sigma_a *= grid->a->lookup(u);
  if (grid->s) mp.sigma_s *= grid->s->lookup(u);
  if (grid->le && !emission.is_black()) mp.Le *= grid->le->lookup(u);
  return mp;
}

// The slab test in the grid's unit cube: an affine map keeps a line's parameter.
bool Medium::clip(Vec3 o, Vec3 d, float t_max, float& t0, float& t1) const {
  const Vec3 uo = grid->to_unit.point(o), ud = grid->to_unit.vector(d);
  t0 = 0;
  t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    const float inv = 1.0f / ud[k];
    float near = (0.0f - uo[k]) * inv, far = (1.0f - uo[k]) * inv;
    if (near > far) std::swap(near, far);
    if (std::isnan(near) || std::isnan(far)) {  // parallel to the slab and on its plane
      if (uo[k] < 0 || uo[k] > 1) return false;
      continue;
    }
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
  }
  return t0 < t1;
}

}  // namespace tray
