#include "geometry/curve.h"

#include <algorithm>
#include <cmath>

#include "core/frame.h"
#include "core/math.h"

namespace tray {

size_t curve_segment_count(size_t points, bool bspline, int degree) {
  if (degree != 2 && degree != 3) return 0;
  const size_t d = size_t(degree);
  if (points <= d) return 0;
  if (bspline) return points - d;
  return (points - 1) % d == 0 ? (points - 1) / d : 0;
}

std::vector<Vec3> cubic_bezier_points(const std::vector<Vec3>& p, bool bspline, int degree) {
  const size_t k = curve_segment_count(p.size(), bspline, degree);
  std::vector<Vec3> out;
  out.reserve(3 * k + 1);
  auto elevate = [&](Vec3 q0, Vec3 q1, Vec3 q2) {  // a quadratic as a cubic
    if (out.empty()) out.push_back(q0);
    out.push_back((q0 + q1 * 2.0f) / 3.0f);
    out.push_back((q1 * 2.0f + q2) / 3.0f);
    out.push_back(q2);
  };
  for (size_t s = 0; s < k; ++s) {
    if (!bspline && degree == 3) {
      if (s == 0) out.push_back(p[0]);
      for (size_t i = 1; i <= 3; ++i) out.push_back(p[3 * s + i]);
    } else if (!bspline) {
      elevate(p[2 * s], p[2 * s + 1], p[2 * s + 2]);
    } else if (degree == 2) {
      // A uniform quadratic B-spline segment is the quadratic Bézier between its points' midpoints.
      elevate((p[s] + p[s + 1]) * 0.5f, p[s + 1], (p[s + 1] + p[s + 2]) * 0.5f);
    } else {
      // A uniform cubic B-spline segment in the Bézier basis (the standard change of basis).
      const Vec3 a = p[s], b = p[s + 1], c = p[s + 2], d = p[s + 3];
      if (s == 0) out.push_back((a + b * 4.0f + c) / 6.0f);
      out.push_back((b * 2.0f + c) / 3.0f);
      out.push_back((b + c * 2.0f) / 3.0f);
      out.push_back((b + c * 4.0f + d) / 6.0f);
    }
  }
  return out;
}

Vec3 bezier_point(const Vec3 cp[4], float t) {
  const float s = 1 - t;
  return cp[0] * (s * s * s) + cp[1] * (3 * s * s * t) + cp[2] * (3 * s * t * t) + cp[3] * (t * t * t);
}

Vec3 bezier_tangent(const Vec3 cp[4], float t) {
  const float s = 1 - t;
  return ((cp[1] - cp[0]) * (s * s) + (cp[2] - cp[1]) * (2 * s * t) + (cp[3] - cp[2]) * (t * t)) * 3.0f;
}

float curve_tube_radius_scale() {
  const float a = kPi / float(kCurveTubeSides);
  return a / std::sin(a);
}

namespace {

size_t segments_of(const CurveDesc& c) { return c.bezier.size() < 4 ? 0 : (c.bezier.size() - 1) / 3; }

float width_at(const CurveDesc& c, float u) { return c.width0 + (c.width1 - c.width0) * u; }

// A unit vector, or nothing when v has no length to speak of.
bool unit(Vec3 v, Vec3& out) {
  const float l2 = dot(v, v);
  if (!(l2 > 1e-30f) || !std::isfinite(l2)) return false;
  out = v / std::sqrt(l2);
  return true;
}

// Spherical interpolation between unit vectors a and b (pbrt's ribbons turn this way).
Vec3 slerp(Vec3 a, Vec3 b, float t) {
  const float cos_ab = std::clamp(dot(a, b), -1.0f, 1.0f);
  const float angle = std::acos(cos_ab), sin_ab = std::sin(angle);
  if (sin_ab < 1e-4f) return normalize(a * (1 - t) + b * t);
  return a * (std::sin((1 - t) * angle) / sin_ab) + b * (std::sin(t * angle) / sin_ab);
}

}  // namespace

namespace {

float angle_between(Vec3 a, Vec3 b) {
  Vec3 ua, ub;
  if (!unit(a, ua) || !unit(b, ub)) return 0;
  return std::acos(std::clamp(dot(ua, ub), -1.0f, 1.0f));
}

// Appends the rings of (t0, t1] of segment s: halves the interval while its tangent turns by
// more than kCurveMaxTurn from end to middle to end.
void split_segment(const CurveDesc& c, uint32_t s, float t0, float t1, Vec3 d0, Vec3 d1, int depth, std::vector<CurveRing>& out) {
  const Vec3* b = &c.bezier[3 * size_t(s)];
  const float tm = 0.5f * (t0 + t1);
  const Vec3 dm = bezier_tangent(b, tm);
  if (depth < c.max_depth && angle_between(d0, dm) + angle_between(dm, d1) > kCurveMaxTurn) {
    split_segment(c, s, t0, tm, d0, dm, depth + 1, out);
    split_segment(c, s, tm, t1, dm, d1, depth + 1, out);
    return;
  }
  out.push_back({s, t1});
}

}  // namespace

std::vector<CurveRing> curve_rings(const CurveDesc& c) {
  std::vector<CurveRing> rings;
  const size_t k = segments_of(c);
  if (k == 0) return rings;
  rings.push_back({0, 0.0f});
  for (uint32_t s = 0; s < uint32_t(k); ++s) {
    const Vec3* b = &c.bezier[3 * size_t(s)];
    split_segment(c, s, 0, 1, bezier_tangent(b, 0), bezier_tangent(b, 1), 0, rings);
  }
  return rings;
}

size_t curve_triangle_count(const CurveDesc& c, size_t rings) {
  return rings < 2 ? 0 : (rings - 1) * (c.ribbon ? 2 : 2 * size_t(kCurveTubeSides));
}

TriangleMesh tessellate_curve(const CurveDesc& c, const std::vector<CurveRing>& ring_list) {
  TriangleMesh m;
  const size_t k = segments_of(c);
  if (k == 0) return m;
  const int sides = c.ribbon ? 1 : kCurveTubeSides;
  const float radius_scale = c.ribbon ? 1.0f : curve_tube_radius_scale();
  Vec3 tangent(0.0f), normal(0.0f), last_tangent(0.0f), last_centre(0.0f);
  bool have_tangent = false, have_normal = false;
  uint32_t rings = 0;
  for (const CurveRing& ring : ring_list) {
    if (ring.segment >= k) continue;
    const size_t s = ring.segment;
    const Vec3* b = &c.bezier[3 * s];
    const float t = ring.t, u = (float(s) + t) / float(k);
    const Vec3 centre = bezier_point(b, t);
    // Where the derivative vanishes (coincident control points), the segment's chord, else
    // the last tangent.
    Vec3 d;
    if (unit(bezier_tangent(b, t), d) || unit(b[3] - b[0], d)) {
      tangent = d;
      have_tangent = true;
    }
    if (!have_tangent) tangent = Vec3(0, 0, 1);
    const float r = 0.5f * width_at(c, u) * radius_scale;
    if (c.ribbon) {
      Vec3 n = slerp(c.normals[s], c.normals[s + 1], t), across;
      if (!unit(cross(n, tangent), across)) across = Frame::from_normal(tangent).s;
      n = cross(tangent, across);
      for (float side : {-1.0f, 1.0f}) {
        m.positions.push_back(centre + across * (side * r));
        m.normals.push_back(n);
        m.uvs.emplace_back(u, side < 0 ? 0.0f : 1.0f);
      }
    } else {
      // The last ring's frame carried to this one by the double reflection of Wang et al. 2008,
      // "Computation of rotation minimizing frames" (ACM TOG 27(1)), sec. 4: a reflection in
      // the plane between the two centres, then one that brings the tangents together.
      Vec3 n;
      if (have_normal) {
        const Vec3 v1 = centre - last_centre;
        const float c1 = dot(v1, v1);
        Vec3 rl = normal, tl = last_tangent;
        if (c1 > 0) {
          rl = rl - v1 * (2 * dot(v1, rl) / c1);
          tl = tl - v1 * (2 * dot(v1, tl) / c1);
        }
        const Vec3 v2 = tangent - tl;
        const float c2 = dot(v2, v2);
        if (c2 > 0) rl = rl - v2 * (2 * dot(v2, rl) / c2);
        // Kept exactly perpendicular to the tangent, against rounding.
        if (!unit(rl - tangent * dot(rl, tangent), n)) n = Frame::from_normal(tangent).s;
      } else {
        n = Frame::from_normal(tangent).s;
      }
      normal = n;
      last_tangent = tangent;
      last_centre = centre;
      have_normal = true;
      const Vec3 bi = cross(tangent, n);
      for (int a = 0; a <= sides; ++a) {
        const float phi = 2 * kPi * float(a % sides) / float(sides);
        const Vec3 radial = n * std::cos(phi) + bi * std::sin(phi);
        m.positions.push_back(centre + radial * r);
        m.normals.push_back(radial);
        m.uvs.emplace_back(u, float(a) / float(sides));
      }
    }
    ++rings;
  }
  // Quads between consecutive rings, two triangles each, facing along the vertex normals.
  m.fibres = !c.ribbon;
  const uint32_t per_ring = uint32_t(c.ribbon ? 2 : sides + 1);
  for (uint32_t i = 0; i + 1 < rings; ++i)
    for (uint32_t a = 0; a + 1 < per_ring; ++a) {
      const uint32_t p0 = i * per_ring + a, p1 = p0 + 1, q0 = p0 + per_ring, q1 = q0 + 1;
      if (c.ribbon) {
        for (uint32_t v : {p0, q0, p1, p1, q0, q1}) m.indices.push_back(v);
      } else {
        for (uint32_t v : {p0, p1, q0, p1, q1, q0}) m.indices.push_back(v);
      }
    }
  return m;
}

}  // namespace tray
