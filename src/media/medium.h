// Participating media: absorption sigma_a and scattering sigma_s per unit length (scene
// units), in RGB, the Henyey-Greenstein phase function of asymmetry g, and emission. A medium
// is homogeneous, or its coefficients are scaled by voxel grids over a box (MediumGrid), as
// pbrt-v4's "uniformgrid" and "rgbgrid" media are.
//
// A shape bounds media through its MediumInterface: the medium on the side its geometric
// normal points to (outside) and on the other side (inside). Only a shape whose two sides
// differ is a transition; crossing any other surface leaves a ray in the medium it was in, as
// pbrt-v4 does. Shapes with the "interface" material are such boundaries and nothing else:
// rays pass through them (integrators/volpath.h).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/frame.h"
#include "core/math.h"
#include "core/transform.h"
#include "core/warp.h"
#include "core/vec.h"
#include "media/cloud.h"

namespace tray {

struct MediumInterface {
  int32_t inside = -1, outside = -1;  // indices into Scene::media, -1 for vacuum
  bool transition() const { return inside != outside; }
  // The medium that a ray leaving the surface in direction w enters, for a surface of
  // geometric normal ng.
  int32_t medium_toward(Vec3 w, Vec3 ng, int32_t current) const {
    if (!transition()) return current;
    return dot(w, ng) > 0 ? outside : inside;
  }
};

// The Henyey-Greenstein phase function (Henyey and Greenstein 1941). Directions follow
// tray's convention: wo points back along the path (toward the camera), wi onward, so the
// scattering angle's cosine is dot(-wo, wi) and g > 0 scatters forward.
struct HenyeyGreenstein {
  float g = 0;

  // p(mu) = (1 - g^2) / (4 pi (1 + g^2 - 2 g mu)^(3/2)), per unit solid angle.
  float eval(Vec3 wo, Vec3 wi) const { return density(-dot(wo, wi)); }
  float density(float mu) const {
    float d = 1 + g * g - 2 * g * mu;
    return (1 - g * g) / (4 * kPi * d * std::sqrt(std::max(d, 1e-12f)));
  }
  // Inverts the CDF of mu, F(mu) = (1 - g^2) / (2 g) ((1 + g^2 - 2 g mu)^(-1/2) - 1 / (1 + g)):
  // mu = (1 + g^2 - ((1 - g^2) / (1 - g + 2 g u))^2) / (2 g); uniform for |g| < 1e-3. The
  // density of the returned direction is eval(wo, wi), which is also the phase function's value.
  Vec3 sample(Vec3 wo, Vec2 u) const {
    float mu;
    if (std::fabs(g) < 1e-3f) {
      mu = 1 - 2 * u.x;
    } else {
      float s = (1 - g * g) / (1 - g + 2 * g * u.x);
      mu = (1 + g * g - s * s) / (2 * g);
    }
    mu = std::clamp(mu, -1.0f, 1.0f);
    float sin_t = std::sqrt(std::max(0.0f, 1 - mu * mu));
    float sin_phi, cos_phi;
    sincos_2pi(u.y, sin_phi, cos_phi);
    Frame f = Frame::from_normal(-wo);
    return normalize(f.to_world(Vec3(sin_t * cos_phi, sin_t * sin_phi, mu)));
  }
};

// Samples over the unit cube, interpolated trilinearly. Sample (i, j, k) sits at
// ((i + 0.5) / nx, (j + 0.5) / ny, (k + 0.5) / nz) and samples beyond the grid count as zero,
// so values fall to zero over the half voxel next to the cube's faces (pbrt-v4's SampledGrid).
struct VoxelGrid {
  int nx = 0, ny = 0, nz = 0;
  int channels = 1;         // 1: one value a voxel (grey), 3: a colour
  std::vector<float> data;  // `channels` floats a voxel, x varying fastest, then y, then z

  // A grid of zeros.
  static VoxelGrid zeros(int nx, int ny, int nz, int channels) {
    VoxelGrid g;
    g.nx = nx, g.ny = ny, g.nz = nz, g.channels = channels;
    g.data.assign(g.voxels() * size_t(channels), 0.0f);
    return g;
  }
  size_t voxels() const { return size_t(nx) * size_t(ny) * size_t(nz); }
  Rgb value(size_t i) const {
    const float* v = &data[i * size_t(channels)];
    return channels == 3 ? Rgb(v[0], v[1], v[2]) : Rgb(v[0]);
  }
  void set(size_t i, Rgb c) {
    float* v = &data[i * size_t(channels)];
    v[0] = c.r;
    if (channels == 3) v[1] = c.g, v[2] = c.b;
  }
  Rgb sample(int x, int y, int z) const {
    if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) return Rgb(0.0f);
    return value((size_t(z) * size_t(ny) + size_t(y)) * size_t(nx) + size_t(x));
  }
  Rgb lookup(Vec3 u) const;
  // The largest value of each channel: no interpolated value exceeds it.
  Rgb max() const;
};

// What makes a medium heterogeneous: grids over a box (the unit cube of `to_unit`) that scale
// its sigma_a, sigma_s and emission point by point. A missing grid scales by 1 inside the box;
// outside the box the medium is vacuum.
struct MediumGrid {
  Transform to_unit;                      // world space to the grid's unit cube
  std::shared_ptr<const VoxelGrid> a, s;  // scale sigma_a and sigma_s (may be the same grid)
  std::shared_ptr<const VoxelGrid> le;    // scales the emission
  // Instead of grids: pbrt's procedural cloud (media/cloud.h), evaluated at every point, its
  // density in [0, 1] scaling both coefficients (the majorants are the coefficients').
  std::shared_ptr<const CloudDensity> cloud;
};

// Bounds of a grid medium's sigma_t over the cells of a coarse grid over its box, so that
// tracking takes large steps where the medium is thin and none where it is empty (as pbrt-v4's
// majorant grid; 16 cells along an axis, two per voxel for grids of fewer voxels).
struct MajorantGrid {
  int n[3] = {0, 0, 0};
  std::vector<Rgb> cells;  // x fastest
  Rgb cell(int x, int y, int z) const { return cells[(size_t(z) * size_t(n[1]) + size_t(y)) * size_t(n[0]) + size_t(x)]; }
};

// A piece [t0, t1) of a ray inside one cell of a majorant grid, with the cell's majorant.
struct MajorantSegment {
  float t0, t1;
  Rgb majorant;
};

// The cells of a majorant grid that a ray o + t d crosses, in order (3D DDA, Amanatides and
// Woo 1987, "A Fast Voxel Traversal Algorithm for Ray Tracing").
class MajorantWalk {
 public:
  MajorantWalk() = default;
  // Walks [t0, t1), a part of the ray inside the grid's box; uo and ud are the ray in the box's
  // unit cube.
  MajorantWalk(const MajorantGrid* grid, Vec3 uo, Vec3 ud, float t0, float t1);
  bool next(MajorantSegment& s);

 private:
  const MajorantGrid* m_grid = nullptr;
  float m_t = 0, m_t1 = 0;
  int m_cell[3] = {0, 0, 0}, m_step[3] = {0, 0, 0};
  float m_next[3] = {0, 0, 0}, m_delta[3] = {0, 0, 0};
};

// The coefficients of a medium at one point.
struct MediumPoint {
  Rgb sigma_a, sigma_s, Le;
};

struct Medium {
  Rgb sigma_a, sigma_s;  // per scene unit
  HenyeyGreenstein phase;
  Rgb emission{0.0f};  // radiance Le of the medium's emission; it emits sigma_a Le per unit length
  std::shared_ptr<const MediumGrid> grid;  // null: homogeneous
  Rgb majorant{0.0f};  // of a grid medium, per channel at least sigma_t anywhere (set by prepare)
  std::shared_ptr<const MajorantGrid> majorants;  // of a grid medium, per cell (set by prepare)

  bool homogeneous() const { return !grid; }
  // Computes the majorants of a grid medium from its grids.
  void prepare();
  // The coefficients at the point p (world space) of a grid medium, inside its box.
  MediumPoint at(Vec3 p) const;
  // The part [t0, t1) of the ray o + t d, t in [0, t_max), inside a grid medium's box; false
  // when the ray misses it.
  bool clip(Vec3 o, Vec3 d, float t_max, float& t0, float& t1) const;
  // The majorant grid's cells along the ray's part in the box (an empty walk when it misses).
  MajorantWalk walk(Vec3 o, Vec3 d, float t_max) const;

  // The light the medium emits toward a ray's origin along the first d units of the ray:
  // the integral of e^(-sigma_t t) sigma_a Le over [0, d), in closed form,
  // sigma_a Le (1 - e^(-sigma_t d)) / sigma_t (a channel that emits has sigma_t >= sigma_a > 0).
  Rgb emitted(float d) const {
    const Rgb st = sigma_t(), tr = transmittance(d);
    auto channel = [&](int c) {
      const float e = sigma_a[c] * emission[c];
      return e == 0 ? 0.0f : e * (1 - tr[c]) / st[c];
    };
    return {channel(0), channel(1), channel(2)};
  }

  Rgb sigma_t() const { return sigma_a + sigma_s; }
  // exp(-sigma_t d) in each channel: the transmittance over distance d.
  // A channel that does not attenuate transmits everything, even over an infinite distance.
  Rgb transmittance(float d) const {
    Rgb st = sigma_t();
    auto tr = [d](float s) { return s > 0 ? std::exp(-s * d) : 1.0f; };
    return {tr(st.r), tr(st.g), tr(st.b)};
  }
};

}  // namespace tray
