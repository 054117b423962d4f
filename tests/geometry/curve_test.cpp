// Curves as meshes: the change of basis keeps the curve, tubes keep their width and are carried
// along without twisting, rings follow the bending, ribbons lie across their normals.
#include "geometry/curve.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/math.h"
#include "core/rng.h"

namespace tray {
namespace {

std::vector<Vec3> random_points(size_t n, uint64_t seed) {
  Pcg32 rng(seed, 3);
  std::vector<Vec3> p;
  for (size_t i = 0; i < n; ++i) p.emplace_back(4 * rng.next_float() - 2, 4 * rng.next_float() - 2, 4 * rng.next_float() - 2);
  return p;
}

// The uniform B-splines and the quadratic Bézier curve, evaluated from their own bases.
Vec3 bspline3(const Vec3* p, float t) {
  const float s = 1 - t;
  return (p[0] * (s * s * s) + p[1] * (3 * t * t * t - 6 * t * t + 4) + p[2] * (-3 * t * t * t + 3 * t * t + 3 * t + 1) + p[3] * (t * t * t)) / 6.0f;
}
Vec3 bspline2(const Vec3* p, float t) { return p[0] * (0.5f * (1 - t) * (1 - t)) + p[1] * (0.5f + t - t * t) + p[2] * (0.5f * t * t); }
Vec3 bezier2(const Vec3* p, float t) { return p[0] * ((1 - t) * (1 - t)) + p[1] * (2 * t * (1 - t)) + p[2] * (t * t); }

void expect_near(Vec3 a, Vec3 b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Curve, SegmentCounts) {
  EXPECT_EQ(curve_segment_count(4, false, 3), 1u);
  EXPECT_EQ(curve_segment_count(7, false, 3), 2u);
  EXPECT_EQ(curve_segment_count(5, false, 3), 0u);
  EXPECT_EQ(curve_segment_count(1, false, 3), 0u);
  EXPECT_EQ(curve_segment_count(3, false, 2), 1u);
  EXPECT_EQ(curve_segment_count(4, false, 2), 0u);
  EXPECT_EQ(curve_segment_count(4, true, 3), 1u);
  EXPECT_EQ(curve_segment_count(6, true, 3), 3u);
  EXPECT_EQ(curve_segment_count(3, true, 3), 0u);
  EXPECT_EQ(curve_segment_count(5, true, 2), 3u);
  EXPECT_EQ(curve_segment_count(9, false, 4), 0u);
}

// Each basis, turned into cubic Bézier segments, passes through the same points.
TEST(Curve, CubicBezierPointsTraceTheSameCurve) {
  const std::vector<Vec3> p = random_points(7, 11);
  struct Case {
    bool bspline;
    int degree;
  };
  for (Case c : {Case{false, 3}, Case{false, 2}, Case{true, 3}, Case{true, 2}}) {
    SCOPED_TRACE(testing::Message() << (c.bspline ? "B-spline" : "Bézier") << " of degree " << c.degree);
    const size_t k = curve_segment_count(p.size(), c.bspline, c.degree);
    ASSERT_GT(k, 0u);
    const std::vector<Vec3> b = cubic_bezier_points(p, c.bspline, c.degree);
    ASSERT_EQ(b.size(), 3 * k + 1);
    for (size_t s = 0; s < k; ++s)
      for (float t : {0.0f, 0.3f, 0.5f, 0.8f, 1.0f}) {
        const Vec3* q = c.bspline ? &p[s] : &p[size_t(c.degree) * s];
        const Vec3 want = c.bspline ? (c.degree == 3 ? bspline3(q, t) : bspline2(q, t)) : (c.degree == 3 ? bezier_point(q, t) : bezier2(q, t));
        expect_near(bezier_point(&b[3 * s], t), want, 1e-5f);
      }
  }
}

// The tube's sides: every vertex at the tube's radius from the curve, its normal pointing from
// the curve to it and across the curve's tangent; the section's mean width is the curve's.
TEST(Curve, TubesSurroundTheCurveAtTheirWidth) {
  CurveDesc c;
  // Two segments that meet smoothly (a kink would fold the tube there).
  c.bezier = cubic_bezier_points(random_points(7, 5), false, 3);
  c.bezier[4] = c.bezier[3] * 2.0f - c.bezier[2];
  c.width0 = 0.2f;
  c.width1 = 0.05f;
  const std::vector<CurveRing> rings = curve_rings(c);
  TriangleMesh m = tessellate_curve(c, rings);
  ASSERT_EQ(m.triangle_count(), curve_triangle_count(c, rings.size()));
  ASSERT_EQ(m.positions.size(), m.normals.size());
  const float scale = curve_tube_radius_scale();
  for (size_t i = 0; i < m.positions.size(); ++i) {
    // u runs along the two segments: the segment and its parameter (the ring where they meet
    // is the first one's end).
    const float u = m.uvs[i].x * 2;
    const size_t s = u <= 1 ? 0 : 1;
    const float t = u - float(s);
    const Vec3 centre = bezier_point(&c.bezier[3 * s], t), tangent = normalize(bezier_tangent(&c.bezier[3 * s], t));
    const float r = 0.5f * (c.width0 + (c.width1 - c.width0) * m.uvs[i].x) * scale;
    EXPECT_NEAR(length(m.positions[i] - centre), r, 1e-4f) << "vertex " << i;
    expect_near(m.normals[i], (m.positions[i] - centre) / r, 1e-3f);
    EXPECT_NEAR(dot(m.normals[i], tangent), 0.0f, 1e-4f) << "vertex " << i;
  }
  // Every triangle faces along its vertices' normals (outward).
  for (size_t f = 0; f < m.triangle_count(); ++f) {
    const uint32_t* i = &m.indices[3 * f];
    const Vec3 ng = cross(m.positions[i[1]] - m.positions[i[0]], m.positions[i[2]] - m.positions[i[0]]);
    EXPECT_GT(dot(ng, m.normals[i[0]] + m.normals[i[1]] + m.normals[i[2]]), 0) << "triangle " << f;
  }
  // Cauchy's formula: the hexagon's width, averaged over the directions across it, is 2 r / scale.
  const int k = kCurveTubeSides;
  double mean = 0;
  const int n = 3600;
  for (int a = 0; a < n; ++a) {
    const double th = kPiD * a / n;
    double lo = 1e9, hi = -1e9;
    for (int v = 0; v < k; ++v) {
      const double x = scale * std::cos(2 * kPiD * v / k - th);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    mean += (hi - lo) / n;
  }
  EXPECT_NEAR(mean, 2.0, 1e-4);
}

// Rotation-minimising frames: along a curve in a plane, the frame turns in that plane only, so the
// angle between a ring's first vertex direction and the plane's normal stays as it started.
TEST(Curve, TubeFramesDoNotTwist) {
  CurveDesc c;
  c.bezier = {Vec3(0, 0, 0), Vec3(1, 3, 0), Vec3(3, -3, 0), Vec3(4, 1, 0), Vec3(5, 5, 0), Vec3(1, 6, 0), Vec3(0, 2, 0)};
  c.width0 = c.width1 = 0.1f;
  TriangleMesh m = tessellate_curve(c, curve_rings(c));
  const size_t per_ring = size_t(kCurveTubeSides) + 1, rings = m.positions.size() / per_ring;
  ASSERT_GT(rings, 10u);
  for (size_t r = 1; r < rings; ++r) EXPECT_NEAR(m.normals[r * per_ring].z, m.normals[0].z, 1e-3f) << "ring " << r;
}

// Rings: a straight segment is one piece; elsewhere the tangent turns by at most kCurveMaxTurn
// from one ring to the next (up to max_depth halvings), so consecutive chords by at most twice
// that.
TEST(Curve, RingsFollowTheBending) {
  CurveDesc straight;
  straight.bezier = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)};
  EXPECT_EQ(curve_rings(straight).size(), 2u);
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    CurveDesc c;
    c.bezier = cubic_bezier_points(random_points(4, seed), false, 3);
    const std::vector<CurveRing> rings = curve_rings(c);
    ASSERT_GE(rings.size(), 2u);
    ASSERT_LE(rings.size(), (1u << c.max_depth) + 1);
    EXPECT_EQ(rings.front().t, 0.0f);
    EXPECT_EQ(rings.back().t, 1.0f);
    for (size_t j = 1; j + 1 < rings.size(); ++j) {
      const float t0 = rings[j - 1].t, t1 = rings[j].t, t2 = rings[j + 1].t;
      ASSERT_LT(t0, t1);
      if (t1 - t0 <= 1.0f / float(1 << c.max_depth) || t2 - t1 <= 1.0f / float(1 << c.max_depth)) continue;  // at the depth limit
      const Vec3 a = bezier_point(c.bezier.data(), t0), b = bezier_point(c.bezier.data(), t1), d = bezier_point(c.bezier.data(), t2);
      const float turn = std::acos(std::clamp(dot(normalize(b - a), normalize(d - b)), -1.0f, 1.0f));
      EXPECT_LE(turn, 2 * kCurveMaxTurn + 1e-4f) << "seed " << seed << ", ring " << j;
    }
  }
  // Two hairpin turns (the tangent turns by pi near t = 0.5 and back): halved down to the
  // limit there, and no more than 2^max_depth pieces in all.
  CurveDesc tight;
  tight.bezier = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1e-3f, 0), Vec3(1, 1e-3f, 0)};
  tight.max_depth = 4;
  const std::vector<CurveRing> rings = curve_rings(tight);
  EXPECT_LE(rings.size(), 17u);
  float shortest = 1;
  for (size_t j = 1; j < rings.size(); ++j) shortest = std::min(shortest, rings[j].t - rings[j - 1].t);
  EXPECT_EQ(shortest, 1.0f / 16);
}

// A ribbon in the plane z = 0 facing +z: its two edges half its width to each side, in the
// plane, its normals +z; turning its end normal to +y narrows its image seen from +z.
TEST(Curve, RibbonsLieAcrossTheirNormals) {
  CurveDesc c;
  c.bezier = {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, -1, 0), Vec3(3, 0, 0)};
  c.width0 = c.width1 = 0.3f;
  c.ribbon = true;
  c.normals = {Vec3(0, 0, 1), Vec3(0, 0, 1)};
  const std::vector<CurveRing> rings = curve_rings(c);
  TriangleMesh m = tessellate_curve(c, rings);
  ASSERT_EQ(m.triangle_count(), curve_triangle_count(c, rings.size()));
  for (size_t i = 0; i + 1 < m.positions.size(); i += 2) {
    EXPECT_NEAR(length(m.positions[i + 1] - m.positions[i]), 0.3f, 1e-5f);
    EXPECT_NEAR(m.positions[i].z, 0.0f, 1e-6f);
    expect_near(m.normals[i], Vec3(0, 0, 1), 1e-5f);
  }
  for (size_t f = 0; f < m.triangle_count(); ++f) {
    const uint32_t* i = &m.indices[3 * f];
    EXPECT_GT(cross(m.positions[i[1]] - m.positions[i[0]], m.positions[i[2]] - m.positions[i[0]]).z, 0) << "triangle " << f;
  }
  c.normals[1] = Vec3(0, 1, 0);
  m = tessellate_curve(c, rings);
  const size_t last = m.positions.size() - 2;
  EXPECT_NEAR(std::fabs(m.positions[last + 1].z - m.positions[last].z), 0.3f, 1e-4f) << "edge-on at the end";
}

}  // namespace
}  // namespace tray
