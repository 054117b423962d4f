#include "lights/light_bounds.h"

#include <algorithm>
#include <cmath>

#include "core/math.h"

#if defined(TRAY_SIMD_AVX2) && defined(__AVX2__)
#include <immintrin.h>
#define TRAY_LIGHT_AVX2 1
#endif

namespace tray {

namespace {

struct D3 {
  double x, y, z;
};
D3 d3(Vec3 v) { return {double(v.x), double(v.y), double(v.z)}; }
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 sub(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double sqrt0(double v) { return std::sqrt(std::max(v, 0.0)); }

// cos and sin of max(0, a - b) for angles a, b in [0, pi] given by their cosines and sines.
void sub_clamped(double cos_a, double sin_a, double cos_b, double sin_b, double& cos_out, double& sin_out) {
  if (cos_a >= cos_b) {  // a <= b
    cos_out = 1;
    sin_out = 0;
    return;
  }
  cos_out = cos_a * cos_b + sin_a * sin_b;
  sin_out = sin_a * cos_b - cos_a * sin_b;
}

double angle_of(float c) { return std::acos(std::clamp(double(c), -1.0, 1.0)); }

}  // namespace

ImportanceBounds::ImportanceBounds(const LightBounds& b) {
  if (!(b.phi > 0) || b.box.empty()) return;  // phi 0: no importance anywhere
  const Vec3 c = b.box.center();
  cx = c.x, cy = c.y, cz = c.z;
  // The farthest corner from the (rounded) centre, in double, then rounded up.
  double r2 = 0;
  for (int k = 0; k < 8; ++k) {
    const D3 q{double(k & 1 ? b.box.hi.x : b.box.lo.x), double(k & 2 ? b.box.hi.y : b.box.lo.y), double(k & 4 ? b.box.hi.z : b.box.lo.z)};
    const D3 d = sub(q, d3(c));
    r2 = std::max(r2, dot(d, d));
  }
  const double rd = std::sqrt(r2);
  r = float(rd);
  if (double(r) < rd) r = std::nextafter(r, INFINITY);
  phi = b.phi;
  wx = b.w.x, wy = b.w.y, wz = b.w.z;
  cos_o = b.cos_o;
  const double so = sqrt0(1 - double(cos_o) * double(cos_o));
  sin_o = float(so);
  if (double(sin_o) < so) sin_o = std::nextafter(sin_o, 2.0f);  // up: a wider cone
  cos_e = b.cos_e;
  two_sided = b.two_sided;
}

double ImportanceBounds::eval(Vec3 p, Vec3 n) const {
  if (!(phi > 0)) return 0;
  const D3 to_p{double(p.x) - double(cx), double(p.y) - double(cy), double(p.z) - double(cz)};
  const double d2c = dot(to_p, to_p), rr = double(r), r2 = rr * rr;
  // Inside the box's bounding sphere every direction is possible and the distance is clamped
  // to its radius, so that points inside a cluster do not get unbounded weight.
  if (!(d2c > r2)) return phi / std::max(r2, 1e-300);
  const double inv_d = 1 / std::sqrt(d2c);
  const D3 wi{to_p.x * inv_d, to_p.y * inv_d, to_p.z * inv_d};  // from the cluster toward p
  // theta_b: the half-angle of the cone from p that holds the bounding sphere.
  const double sin_b = rr * inv_d, cos_b = sqrt0(1 - sin_b * sin_b);
  // theta' = max(0, theta_w - theta_o - theta_b): the smallest angle between a normal in the
  // cone and a direction from a point of the cluster toward p.
  double cos_w = double(wx) * wi.x + double(wy) * wi.y + double(wz) * wi.z;
  if (two_sided) cos_w = std::fabs(cos_w);
  const double sin_w = sqrt0(1 - cos_w * cos_w);
  double cos_x, sin_x, cos_p, sin_p;
  sub_clamped(cos_w, sin_w, double(cos_o), double(sin_o), cos_x, sin_x);
  sub_clamped(cos_x, sin_x, cos_b, sin_b, cos_p, sin_p);
  if (cos_p <= double(cos_e)) return 0;
  double imp = phi * cos_p / d2c;
  // The cosine at p, bounded over the directions toward the cluster.
  if (n.x != 0 || n.y != 0 || n.z != 0) {
    const double cos_i = std::fabs(wi.x * double(n.x) + wi.y * double(n.y) + wi.z * double(n.z));
    const double sin_i = sqrt0(1 - cos_i * cos_i);
    double cos_q, sin_q;
    sub_clamped(cos_i, sin_i, cos_b, sin_b, cos_q, sin_q);
    imp *= std::max(cos_q, 0.0);
  }
  return std::isfinite(imp) && imp > 0 ? imp : 0;
}

void ImportanceBounds4::set(int k, const ImportanceBounds& b) {
  phi[k] = b.phi;
  cx[k] = b.cx, cy[k] = b.cy, cz[k] = b.cz, r[k] = b.r;
  wx[k] = b.wx, wy[k] = b.wy, wz[k] = b.wz, cos_o[k] = b.cos_o;
  sin_o[k] = b.sin_o, cos_e[k] = b.cos_e;
  two_sided = (two_sided & ~(1u << k)) | (uint32_t(b.two_sided) << k);
}

ImportanceBounds ImportanceBounds4::lane(int k) const {
  ImportanceBounds b;
  b.phi = phi[k];
  b.cx = cx[k], b.cy = cy[k], b.cz = cz[k], b.r = r[k];
  b.wx = wx[k], b.wy = wy[k], b.wz = wz[k], b.cos_o = cos_o[k];
  b.sin_o = sin_o[k], b.cos_e = cos_e[k];
  b.two_sided = (two_sided >> k) & 1;
  return b;
}

bool ImportanceBounds4::simd_available() {
#ifdef TRAY_LIGHT_AVX2
  return true;
#else
  return false;
#endif
}

#ifdef TRAY_LIGHT_AVX2
namespace {

// ImportanceBounds::eval in four lanes. std::max(v, c) is maxpd(c, v), which returns v when v
// is NaN as std::max does; its branches become selects, the early returns last.
void eval_avx2(const ImportanceBounds4& b, Vec3 p, Vec3 n, double* out) {
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
  auto wide = [](const float* v) { return _mm256_cvtps_pd(_mm_load_ps(v)); };
  auto sqrt0 = [&](__m256d v) { return _mm256_sqrt_pd(_mm256_max_pd(zero, v)); };
  // sub_clamped: (1, 0) where a <= b (cos_a >= cos_b), else the difference's cosine and sine.
  auto sub_clamped = [&](__m256d ca, __m256d sa, __m256d cb, __m256d sb, __m256d& c_out, __m256d& s_out) {
    const __m256d le = _mm256_cmp_pd(ca, cb, _CMP_GE_OQ);
    const __m256d c = _mm256_add_pd(_mm256_mul_pd(ca, cb), _mm256_mul_pd(sa, sb));
    const __m256d s = _mm256_sub_pd(_mm256_mul_pd(sa, cb), _mm256_mul_pd(ca, sb));
    c_out = _mm256_blendv_pd(c, one, le);
    s_out = _mm256_blendv_pd(s, zero, le);
  };
  const __m256d phi = _mm256_load_pd(b.phi);
  const __m256d tx = _mm256_sub_pd(_mm256_set1_pd(double(p.x)), wide(b.cx));
  const __m256d ty = _mm256_sub_pd(_mm256_set1_pd(double(p.y)), wide(b.cy));
  const __m256d tz = _mm256_sub_pd(_mm256_set1_pd(double(p.z)), wide(b.cz));
  const __m256d d2c = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(tx, tx), _mm256_mul_pd(ty, ty)), _mm256_mul_pd(tz, tz));
  const __m256d rr = wide(b.r), r2 = _mm256_mul_pd(rr, rr);
  const __m256d inside = _mm256_cmp_pd(d2c, r2, _CMP_NGT_UQ);
  const __m256d inside_imp = _mm256_div_pd(phi, _mm256_max_pd(_mm256_set1_pd(1e-300), r2));
  const __m256d inv_d = _mm256_div_pd(one, _mm256_sqrt_pd(d2c));
  const __m256d wix = _mm256_mul_pd(tx, inv_d), wiy = _mm256_mul_pd(ty, inv_d), wiz = _mm256_mul_pd(tz, inv_d);
  const __m256d sin_b = _mm256_mul_pd(rr, inv_d), cos_b = sqrt0(_mm256_sub_pd(one, _mm256_mul_pd(sin_b, sin_b)));
  __m256d cos_w = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(wide(b.wx), wix), _mm256_mul_pd(wide(b.wy), wiy)),
                                _mm256_mul_pd(wide(b.wz), wiz));
  const __m256i bits = _mm256_set_epi64x(8, 4, 2, 1);
  const __m256d two_sided =
      _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(_mm256_set1_epi64x(b.two_sided), bits), bits));
  cos_w = _mm256_blendv_pd(cos_w, _mm256_and_pd(cos_w, abs_mask), two_sided);
  const __m256d sin_w = sqrt0(_mm256_sub_pd(one, _mm256_mul_pd(cos_w, cos_w)));
  __m256d cos_x, sin_x, cos_p, sin_p;
  sub_clamped(cos_w, sin_w, wide(b.cos_o), wide(b.sin_o), cos_x, sin_x);
  sub_clamped(cos_x, sin_x, cos_b, sin_b, cos_p, sin_p);
  const __m256d culled = _mm256_cmp_pd(cos_p, wide(b.cos_e), _CMP_LE_OQ);
  __m256d imp = _mm256_div_pd(_mm256_mul_pd(phi, cos_p), d2c);
  if (n.x != 0 || n.y != 0 || n.z != 0) {
    const __m256d cos_i = _mm256_and_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(wix, _mm256_set1_pd(double(n.x))), _mm256_mul_pd(wiy, _mm256_set1_pd(double(n.y)))),
                      _mm256_mul_pd(wiz, _mm256_set1_pd(double(n.z)))),
        abs_mask);
    const __m256d sin_i = sqrt0(_mm256_sub_pd(one, _mm256_mul_pd(cos_i, cos_i)));
    __m256d cos_q, sin_q;
    sub_clamped(cos_i, sin_i, cos_b, sin_b, cos_q, sin_q);
    imp = _mm256_mul_pd(imp, _mm256_max_pd(zero, cos_q));
  }
  // Finite and positive, else 0 (NaN fails both comparisons).
  const __m256d valid = _mm256_and_pd(_mm256_cmp_pd(imp, zero, _CMP_GT_OQ), _mm256_cmp_pd(imp, _mm256_set1_pd(INFINITY), _CMP_LT_OQ));
  __m256d res = _mm256_and_pd(imp, valid);
  res = _mm256_andnot_pd(culled, res);
  res = _mm256_blendv_pd(res, inside_imp, inside);
  res = _mm256_and_pd(res, _mm256_cmp_pd(phi, zero, _CMP_GT_OQ));
  _mm256_storeu_pd(out, res);
}

}  // namespace
#endif

void ImportanceBounds4::eval(Vec3 p, Vec3 n, double* out, bool simd) const {
#ifdef TRAY_LIGHT_AVX2
  if (simd) return eval_avx2(*this, p, n, out);
#endif
  (void)simd;
  for (int k = 0; k < 4; ++k) out[k] = lane(k).eval(p, n);
}

double LightBounds::importance(Vec3 p, Vec3 n) const {
  const float l = length(n);
  return ImportanceBounds(*this).eval(p, l > 0 ? n / l : Vec3(0.0f));
}

LightBounds merge(const LightBounds& a, const LightBounds& b) {
  if (!(a.phi > 0)) return b;
  if (!(b.phi > 0)) return a;
  LightBounds m;
  m.box = merge(a.box, b.box);
  m.phi = a.phi + b.phi;
  m.cos_e = std::min(a.cos_e, b.cos_e);
  m.two_sided = a.two_sided || b.two_sided;
  // The smallest cone holding both cones of normals (Conty Estevez and Kulla 2018, alg. 1).
  // Containment is decided on cosines (cos(td + tb) >= cos ta), without inverse cosines: the
  // common case when many triangles of one mesh face alike.
  const D3 wa = d3(a.w), wb = d3(b.w);
  const double cd = std::clamp(dot(wa, wb), -1.0, 1.0), sd = sqrt0(1 - cd * cd);
  const double ca = double(a.cos_o), sa = sqrt0(1 - ca * ca), cb = double(b.cos_o), sb = sqrt0(1 - cb * cb);
  if (cos_of_sum(cd, sd, cb, sb) >= ca) {
    m.w = a.w, m.cos_o = a.cos_o;
    return m;
  }
  if (cos_of_sum(cd, sd, ca, sa) >= cb) {
    m.w = b.w, m.cos_o = b.cos_o;
    return m;
  }
  const double ta = angle_of(a.cos_o), tb = angle_of(b.cos_o), td = std::acos(cd);
  // A margin keeps the cone conservative against the rounding of the rotation below.
  const double to = 0.5 * (ta + td + tb) + 1e-6;
  const D3 axis = cross(wa, wb);
  const double axis_len = std::sqrt(dot(axis, axis));
  if (to >= kPiD || !(axis_len > 1e-12)) {
    m.w = a.w, m.cos_o = -1;
    return m;
  }
  // Rotate wa toward wb by to - ta about their common normal: wa cos + (k x wa) sin.
  const D3 k{axis.x / axis_len, axis.y / axis_len, axis.z / axis_len};
  const D3 kw = cross(k, wa);
  const double tr = to - ta, c = std::cos(tr), s = std::sin(tr);
  D3 w{wa.x * c + kw.x * s, wa.y * c + kw.y * s, wa.z * c + kw.z * s};
  const double wl = std::sqrt(dot(w, w));
  m.w = Vec3(float(w.x / wl), float(w.y / wl), float(w.z / wl));
  // Rounded down, so that the float cone is never narrower than the exact one.
  m.cos_o = std::nextafter(float(std::cos(to)), -1.0f);
  return m;
}

double orientation_measure(float cos_o, float cos_e) {
  if (cos_e == 0 && cos_o >= 0) {
    // Diffuse emitters (theta_e = pi / 2) with theta_o <= pi / 2: theta_w = theta_o + pi / 2,
    // and the formula below reduces to one without inverse cosines.
    const double c = double(cos_o), s = sqrt0(1 - c * c);
    return 2 * kPiD * (1 - c) + kPiD / 2 * (kPiD * s + 2 * c);
  }
  const double to = angle_of(cos_o), te = angle_of(cos_e);
  const double tw = std::min(to + te, kPiD);
  const double so = std::sin(to);
  return 2 * kPiD * (1 - std::cos(to)) + kPiD / 2 * (2 * tw * so - std::cos(to - 2 * tw) - 2 * to * so + std::cos(to));
}

}  // namespace tray
