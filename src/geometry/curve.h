// Curves (hair, fur, grass): chains of cubic Bézier segments whose width varies linearly along
// the chain, as pbrt-v4's "curve" shape describes them, turned into triangle meshes. Tubes
// stand for round and for camera-facing ("flat") curves; ribbons are strips that turn with
// normals given at the segments' ends.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec.h"
#include "geometry/triangle_mesh.h"

namespace tray {

// Segments of a curve of n control points: (n - 1) / degree for the Bézier basis (which needs
// n = 1 + k degree), n - degree for the uniform B-spline basis; 0 when n does not fit.
size_t curve_segment_count(size_t points, bool bspline, int degree);

// The 3 k + 1 control points of the same curve as k cubic Bézier segments, from points of a
// quadratic or cubic Bézier or uniform B-spline curve (curve_segment_count must be positive).
std::vector<Vec3> cubic_bezier_points(const std::vector<Vec3>& points, bool bspline, int degree);

Vec3 bezier_point(const Vec3 cp[4], float t);
Vec3 bezier_tangent(const Vec3 cp[4], float t);  // d/dt, not normalised

// Side count of the tubes, and the factor on a tube's circumradius that gives its polygon the
// circle's mean projected width (Cauchy: a convex section's mean width is its perimeter / pi):
// k sides of circumradius R have perimeter 2 k R sin(pi / k).
constexpr int kCurveTubeSides = 6;
float curve_tube_radius_scale();

struct CurveDesc {
  std::vector<Vec3> bezier;     // 3 k + 1 control points
  float width0 = 1, width1 = 1;  // at the start and the end of the chain
  bool ribbon = false;
  std::vector<Vec3> normals;    // ribbons: k + 1, at the segments' ends
  int max_depth = 6;            // at most 2^max_depth pieces a segment
};

// Where the tessellation puts its rings: the first at the chain's start, then the ends of
// pieces of each segment, halved (up to max_depth times) while the tangent turns by more than
// kCurveMaxTurn radians along a piece, so that straight stretches cost one piece.
constexpr float kCurveMaxTurn = 3.14159265f / 16;
struct CurveRing {
  uint32_t segment;
  float t;  // in [0, 1] along the segment
};
std::vector<CurveRing> curve_rings(const CurveDesc& c);
size_t curve_triangle_count(const CurveDesc& c, size_t rings);

// The curve as triangles, with smooth normals and (u, v) = (along the chain, around or across):
// a tube of kCurveTubeSides sides, its frames carried along the curve without twisting
// (rotation-minimising frames), or a ribbon. Where the tangent vanishes (coincident control
// points) the segment's chord, or the last tangent, stands in for it.
TriangleMesh tessellate_curve(const CurveDesc& c, const std::vector<CurveRing>& rings);

}  // namespace tray
