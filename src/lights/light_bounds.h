// Conservative bounds on what a light, or a cluster of lights, can send toward a point: where
// it is, the cone of its surface normals and how far from a normal it emits, and its largest
// radiant intensity. The light BVH (lights/light_bvh.h) picks lights in proportion to the
// importance these bounds give a shading point, after Conty Estevez and Kulla 2018,
// "Importance Sampling of Many Lights with Adaptive Tree Splitting" (eq. 3), as in pbrt-v4
// sec. 12.6.3.
#pragma once
#include <cstdint>

#include "core/bounds.h"
#include "core/vec.h"

namespace tray {

struct LightBounds {
  Bounds3 box;        // every emitting point lies in it
  Vec3 w{0, 0, 1};    // axis of the cone of normals (unit)
  double phi = 0;     // the largest radiant intensity of any direction (W/sr, largest channel)
  float cos_o = -1;   // normals lie within theta_o of w (-1: any direction)
  float cos_e = 0;    // light leaves within theta_e of its normal (0: a hemisphere)
  bool two_sided = false;

  // A bound on the light that reaches p, whose surface normal is n (zero: no surface), up to a
  // common factor: phi cos(theta') / d^2 times the bound of the cosine at p. Zero only where no
  // emitting point within the bounds can send light toward p (or light arrives along p's
  // tangent plane). In double precision, so that scenes as wide as the coordinate limit work.
  double importance(Vec3 p, Vec3 n) const;
};

// The constants of LightBounds::importance, precomputed and compact for the nodes of a light
// BVH, where it is evaluated at every level of every pick: the box's bounding sphere (its
// radius rounded up, so that it still holds the box), the cone and the power.
struct ImportanceBounds {
  float cx = 0, cy = 0, cz = 0, r = 0;
  float wx = 0, wy = 0, wz = 1, cos_o = -1;
  float sin_o = 0, cos_e = 0;
  bool two_sided = false;
  double phi = 0;

  ImportanceBounds() = default;
  explicit ImportanceBounds(const LightBounds& b);
  // LightBounds::importance, for a unit normal n (or zero).
  double eval(Vec3 p, Vec3 n) const;
};

// Four ImportanceBounds side by side, lane by lane (a light BVH node's children), evaluated
// together: in AVX2 lanes of doubles where tray is built for x86-64-v3, otherwise one lane
// after another. Both give each lane ImportanceBounds::eval's bits: the lanes repeat its
// operations in its order, with selects where it branches. An empty lane has importance 0.
struct alignas(32) ImportanceBounds4 {
  double phi[4] = {0, 0, 0, 0};
  float cx[4] = {}, cy[4] = {}, cz[4] = {}, r[4] = {};
  float wx[4] = {}, wy[4] = {}, wz[4] = {}, cos_o[4] = {};
  float sin_o[4] = {}, cos_e[4] = {};
  uint32_t two_sided = 0;  // bit k: lane k

  void set(int lane, const ImportanceBounds& b);
  ImportanceBounds lane(int k) const;
  // The four importances at p, for a unit normal n (or zero). simd false: lane by lane.
  void eval(Vec3 p, Vec3 n, double* out, bool simd = true) const;
  static bool simd_available();
};

// cos(x + y) for angles x, y in [0, pi] given by their cosines and sines, or -1 when x + y is
// past pi: the cosine of a cone widened by another angle, without inverse cosines.
inline double cos_of_sum(double cx, double sx, double cy, double sy) {
  return sx * cy + cx * sy < 0 ? -1.0 : cx * cy - sx * sy;
}

// Bounds of the union of two lights' bounds.
LightBounds merge(const LightBounds& a, const LightBounds& b);

// The solid-angle measure of the directions a cluster emits into (Conty Estevez and Kulla 2018,
// eq. 1): what the tree's construction minimises, with the power and the box's area.
double orientation_measure(float cos_o, float cos_e);

}  // namespace tray
