#include "media/medium.h"

#include <algorithm>
#include <cmath>

namespace tray {

Rgb VoxelGrid::lookup(Vec3 u) const {
  const float gx = u.x * float(nx) - 0.5f, gy = u.y * float(ny) - 0.5f, gz = u.z * float(nz) - 0.5f;
  const float fx = std::floor(gx), fy = std::floor(gy), fz = std::floor(gz);
  const int x = int(fx), y = int(fy), z = int(fz);
  const float dx = gx - fx, dy = gy - fy, dz = gz - fz;
  if (channels == 1) {  // one float a voxel: interpolate floats
    auto at = [&](int xx, int yy, int zz) {
      if (xx < 0 || yy < 0 || zz < 0 || xx >= nx || yy >= ny || zz >= nz) return 0.0f;
      return data[(size_t(zz) * size_t(ny) + size_t(yy)) * size_t(nx) + size_t(xx)];
    };
    auto row = [&](int yy, int zz) { return at(x, yy, zz) * (1 - dx) + at(x + 1, yy, zz) * dx; };
    auto plane = [&](int zz) { return row(y, zz) * (1 - dy) + row(y + 1, zz) * dy; };
    return Rgb(plane(z) * (1 - dz) + plane(z + 1) * dz);
  }
  auto lerp = [](float t, Rgb a, Rgb b) { return a * (1 - t) + b * t; };
  auto row = [&](int yy, int zz) { return lerp(dx, sample(x, yy, zz), sample(x + 1, yy, zz)); };
  auto plane = [&](int zz) { return lerp(dy, row(y, zz), row(y + 1, zz)); };
  return lerp(dz, plane(z), plane(z + 1));
}

Rgb VoxelGrid::max() const {
  Rgb m(0.0f);
  for (size_t i = 0; i < voxels(); ++i) {
    const Rgb v = value(i);
    m = Rgb(std::max(m.r, v.r), std::max(m.g, v.g), std::max(m.b, v.b));
  }
  return m;
}

namespace {

// The largest value of each channel among the samples that interpolation reads anywhere in
// the box [lo, hi] of the unit cube (1 for a missing grid): from the one at or below lo's
// position on the sample lattice to the one at or above hi's.
Rgb max_in(const VoxelGrid* g, Vec3 lo, Vec3 hi) {
  if (!g) return Rgb(1.0f);
  const int n[3] = {g->nx, g->ny, g->nz};
  int from[3], to[3];
  for (int k = 0; k < 3; ++k) {
    from[k] = std::max(0, int(std::floor(lo[k] * float(n[k]) - 0.5f)));
    // The sample after floor(...) carries weight only beyond it: at hi itself, when hi falls on
    // a sample's centre, the next one is not read.
    to[k] = std::min(n[k] - 1, int(std::ceil(hi[k] * float(n[k]) - 0.5f)));
  }
  Rgb m(0.0f);
  for (int z = from[2]; z <= to[2]; ++z)
    for (int y = from[1]; y <= to[1]; ++y)
      for (int x = from[0]; x <= to[0]; ++x) {
        const Rgb v = g->sample(x, y, z);
        m = Rgb(std::max(m.r, v.r), std::max(m.g, v.g), std::max(m.b, v.b));
      }
  return m;
}

}  // namespace

void Medium::prepare() {
  if (!grid) return;
  const Rgb a = grid->a ? grid->a->max() : Rgb(1.0f), s = grid->s ? grid->s->max() : Rgb(1.0f);
  majorant = sigma_a * a + sigma_s * s;
  const VoxelGrid* any = grid->a ? grid->a.get() : grid->s.get();
  auto mg = std::make_shared<MajorantGrid>();
  const int res[3] = {any ? any->nx : 1, any ? any->ny : 1, any ? any->nz : 1};
  // Half-voxel cells, aligned with the samples, for grids of up to 8 voxels along an axis: each
  // bounds the trilinear interpolation between the 8 samples around it, which keeps cells
  // next to dense voxels tight. Larger grids: 16 cells, each over several voxels (finer grids
  // of majorants cost more in cell crossings than they save in null collisions).
  for (int k = 0; k < 3; ++k) mg->n[k] = std::min(16, 2 * res[k]);
  mg->cells.reserve(size_t(mg->n[0]) * size_t(mg->n[1]) * size_t(mg->n[2]));
  for (int z = 0; z < mg->n[2]; ++z)
    for (int y = 0; y < mg->n[1]; ++y)
      for (int x = 0; x < mg->n[0]; ++x) {
        const Vec3 lo(float(x) / float(mg->n[0]), float(y) / float(mg->n[1]), float(z) / float(mg->n[2]));
        const Vec3 hi(float(x + 1) / float(mg->n[0]), float(y + 1) / float(mg->n[1]), float(z + 1) / float(mg->n[2]));
        mg->cells.push_back(sigma_a * max_in(grid->a.get(), lo, hi) + sigma_s * max_in(grid->s.get(), lo, hi));
      }
  majorants = mg;
}

MajorantWalk::MajorantWalk(const MajorantGrid* grid, Vec3 uo, Vec3 ud, float t0, float t1) : m_grid(grid), m_t(t0), m_t1(t1) {
  const Vec3 p = uo + ud * t0;
  for (int k = 0; k < 3; ++k) {
    const float n = float(grid->n[k]);
    m_cell[k] = std::clamp(int(p[k] * n), 0, grid->n[k] - 1);
    if (ud[k] == 0) {
      m_step[k] = 0;
      m_next[k] = kInfinity;
      continue;
    }
    // Where the ray leaves the cell along this axis, and the parameter's step per cell.
    const float edge = float(m_cell[k] + (ud[k] > 0 ? 1 : 0)) / n;
    m_next[k] = t0 + (edge - p[k]) / ud[k];
    m_delta[k] = 1 / (n * std::fabs(ud[k]));
    m_step[k] = ud[k] > 0 ? 1 : -1;
  }
}

bool MajorantWalk::next(MajorantSegment& s) {
  if (!m_grid || !(m_t < m_t1)) return false;
  const int axis = m_next[0] < m_next[1] ? (m_next[0] < m_next[2] ? 0 : 2) : (m_next[1] < m_next[2] ? 1 : 2);
  s.t0 = m_t;
  s.t1 = std::min(std::max(m_next[axis], m_t), m_t1);
  s.majorant = m_grid->cell(m_cell[0], m_cell[1], m_cell[2]);
  m_t = s.t1;
  m_cell[axis] += m_step[axis];
  m_next[axis] += m_delta[axis];
  if (m_cell[axis] < 0 || m_cell[axis] >= m_grid->n[axis]) m_t = m_t1;  // out of the box
  return true;
}

MajorantWalk Medium::walk(Vec3 o, Vec3 d, float t_max) const {
  float t0, t1;
  if (!clip(o, d, t_max, t0, t1)) return {};
  return MajorantWalk(majorants.get(), grid->to_unit.point(o), grid->to_unit.vector(d), t0, t1);
}

MediumPoint Medium::at(Vec3 p) const {
  const Vec3 u = grid->to_unit.point(p);
  MediumPoint mp{sigma_a, sigma_s, emission};
  if (grid->cloud) {
    const float d = grid->cloud->at_unit(u);
    mp.sigma_a *= d;
    mp.sigma_s *= d;
  }
  if (grid->a) {
    const Rgb da = grid->a->lookup(u);
    mp.sigma_a *= da;
    if (grid->s == grid->a) mp.sigma_s *= da;  // one density grid: one lookup
  }
  if (grid->s && grid->s != grid->a) mp.sigma_s *= grid->s->lookup(u);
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
