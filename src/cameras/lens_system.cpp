#include "cameras/lens_system.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tray {

namespace {

struct DVec {
  double x, y, z;
  DVec operator+(DVec b) const { return {x + b.x, y + b.y, z + b.z}; }
  DVec operator-(DVec b) const { return {x - b.x, y - b.y, z - b.z}; }
  DVec operator*(double s) const { return {x * s, y * s, z * s}; }
  double dot(DVec b) const { return x * b.x + y * b.y + z * b.z; }
  DVec normalized() const { return *this * (1.0 / std::sqrt(dot(*this))); }
};

// A ray in lens space (z toward the film), in double precision: lens surfaces are steep near
// their rims and the focus depends on small differences of large distances.
struct DRay {
  DVec o, d;
};

// Directions in lens space are unit vectors: refraction keeps them so, and the surface tests
// rely on it.
DRay to_lens(const LensRay& r) { return {{r.o.x, r.o.y, -double(r.o.z)}, DVec{r.d.x, r.d.y, -double(r.d.z)}.normalized()}; }
LensRay to_camera(const DRay& r) {
  return {Vec3(float(r.o.x), float(r.o.y), float(-r.o.z)), Vec3(float(r.d.x), float(r.d.y), float(-r.d.z))};
}

// Where a ray meets the sphere of a lens surface (radius r, centre on the axis at z_centre):
// of the sphere's two points, the one on the surface's cap, which faces the ray's origin when
// the ray runs toward the centre's side (pbrt-v4 sec. 5.4.2). n faces the ray's origin.
bool hit_surface(double r, double z_centre, const DRay& ray, double& t, DVec& n) {
  // t^2 + 2 b t + c = 0 for the unit direction.
  const DVec oc = ray.o - DVec{0, 0, z_centre};
  const double b = ray.d.dot(oc), c = oc.dot(oc) - r * r;
  const double disc = b * b - c;
  if (!(disc >= 0)) return false;
  // The two roots without cancellation (Numerical Recipes, sec. 5.6).
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  double t0 = q, t1 = q != 0 ? c / q : t0;
  if (t0 > t1) std::swap(t0, t1);
  const bool closer = (ray.d.z > 0) != (r < 0);
  t = closer ? t0 : t1;
  if (!(t >= 0)) return false;
  n = (oc + ray.d * t) * (1 / std::fabs(r));  // the sphere's radius is the point's distance from its centre
  if (n.dot(ray.d) > 0) n = n * -1.0;
  return true;
}

// Snell's law for the unit direction wi pointing back along the ray, n on wi's side, from index
// eta_i into eta_t: the refracted direction (a unit vector), or false under total internal
// reflection.
bool refract(DVec wi, DVec n, double eta_i, double eta_t, DVec& wt) {
  const double eta = eta_i / eta_t;
  const double cos_i = n.dot(wi);
  const double sin2_t = eta * eta * std::max(0.0, 1 - cos_i * cos_i);
  if (sin2_t >= 1) return false;
  const double cos_t = std::sqrt(1 - sin2_t);
  wt = wi * -eta + n * (eta * cos_i - cos_t);
  return true;
}

double radical_inverse(uint32_t base, uint32_t i) {
  double inv = 1.0 / base, f = inv, v = 0;
  for (; i > 0; i /= base, f *= inv) v += f * (i % base);
  return v;
}

// Moves r to where it meets surface e (its vertex at z), heading toward the film or away from
// it; n is the normal there (left as it is at the stop). False when the ray misses the surface
// or the circle of `radius` around the axis, or runs the wrong way to reach the stop.
bool reach(const LensInterface& e, double z, bool toward_film, double radius, DRay& r, DVec& n) {
  double t;
  if (e.curvature_radius == 0) {
    // A ray turned back by an earlier surface never reaches the stop.
    if (toward_film ? !(r.d.z > 0) : !(r.d.z < 0)) return false;
    t = (z - r.o.z) / r.d.z;
  } else if (!hit_surface(e.curvature_radius, z + e.curvature_radius, r, t, n)) {
    return false;
  }
  const DVec p = r.o + r.d * t;
  if (!(p.x * p.x + p.y * p.y <= radius * radius)) return false;
  r.o = p;
  return true;
}

// Traces r (lens space) from the film out through every surface of `lens`; false when it is
// blocked. A shaped stop (`aperture`) sets w to its transmission where r crosses it; when
// `bounding`, the stop is the circle that holds the shape instead.
bool trace_out(const std::vector<LensInterface>& lens, const Aperture* aperture, bool bounding, DRay& r, float& w) {
  double z = 0;
  for (size_t k = lens.size(); k-- > 0;) {
    const LensInterface& e = lens[k];
    z -= e.thickness;
    DVec n{0, 0, 0};
    const bool shaped = e.curvature_radius == 0 && aperture;
    // A shaped stop's map covers the square around its circle (pbrt-v4's extent).
    const double radius = shaped ? e.aperture_radius * aperture->support_radius() : e.aperture_radius;
    if (!reach(e, z, false, radius, r, n)) return false;
    if (shaped && !bounding) {
      w = aperture->weight(r.o.x / e.aperture_radius, r.o.y / e.aperture_radius);
      if (!(w > 0)) return false;
    }
    if (e.curvature_radius != 0) {
      // From the glass behind the surface into what lies in front of it (air past the stop).
      const double eta_t = k > 0 && lens[k - 1].eta != 0 ? lens[k - 1].eta : 1;
      if (!refract(r.d * -1.0, n, e.eta, eta_t, r.d)) return false;
    }
  }
  return true;
}

constexpr int kPupilIntervals = 64;   // film radii at which the exit pupil is bounded (pbrt's 64)
constexpr int kPupilSamples = 1 << 14;  // rays traced per interval (pbrt traces 2^20)

}  // namespace

LensSystem::LensSystem(std::vector<LensInterface> interfaces, double focus_distance, double film_diagonal,
                       std::optional<Aperture> aperture)
    : m_interfaces(std::move(interfaces)),
      m_diagonal(film_diagonal),
      m_intervals_per_metre(2 * kPupilIntervals / film_diagonal),
      m_aperture(std::move(aperture)) {
  if (m_interfaces.empty()) throw std::invalid_argument("the lens has no surfaces");
  m_interfaces.back().thickness = focus_thick_lens(focus_distance);
  if (!(m_interfaces.back().thickness > 0))
    throw std::invalid_argument("the lens cannot focus at this distance: its rear surface would reach the film");
  m_pupils.resize(kPupilIntervals);
  tbb::parallel_for(0, kPupilIntervals, [&](int i) {
    const double half = 0.5 * m_diagonal;
    m_pupils[size_t(i)] = bound_exit_pupil(half * i / kPupilIntervals, half * (i + 1) / kPupilIntervals);
  });
}

double LensSystem::front_z() const {
  double z = 0;
  for (const LensInterface& e : m_interfaces) z += e.thickness;
  return z;
}

std::optional<LensRay> LensSystem::trace_from_film(const LensRay& camera_ray, float* weight) const {
  return trace_film(camera_ray, false, weight);
}

std::optional<LensRay> LensSystem::trace_film(const LensRay& camera_ray, bool bounding, float* weight) const {
  DRay r = to_lens(camera_ray);
  float w = 1;
  if (!trace_out(m_interfaces, m_aperture ? &*m_aperture : nullptr, bounding, r, w)) return std::nullopt;
  if (weight) *weight = w;
  return to_camera(r);
}

std::optional<LensRay> LensSystem::trace_from_scene(const LensRay& camera_ray) const {
  DRay r = to_lens(camera_ray);
  double z = -front_z();
  for (size_t k = 0; k < m_interfaces.size(); ++k) {
    const LensInterface& e = m_interfaces[k];
    DVec n{0, 0, 0};
    // The round stop, shaped or not: this traces rays near the axis for focusing.
    if (!reach(e, z, true, e.aperture_radius, r, n)) return std::nullopt;
    if (e.curvature_radius != 0) {
      const double eta_i = k > 0 && m_interfaces[k - 1].eta != 0 ? m_interfaces[k - 1].eta : 1;
      const double eta_t = e.eta != 0 ? e.eta : 1;
      if (!refract(r.d * -1.0, n, eta_i, eta_t, r.d)) return std::nullopt;
    }
    z += e.thickness;
  }
  return to_camera(r);
}

// The rear surface's distance to the film that focuses the plane at focus_distance, from the
// lens's thick-lens approximation (pbrt-v4 sec. 5.4.3): its principal planes and focal points
// found by tracing one ray parallel to the axis from each side, then the thick lens equation
// solved for the shift of the whole lens.
double LensSystem::focus_thick_lens(double focus_distance) const {
  // Where the ray that left (in) parallel to the axis crosses the axis (the focal point fz) and
  // where its extension meets the incoming ray's height (the principal plane pz), in lens space.
  auto cardinal = [](const LensRay& in, const LensRay& out, double& pz, double& fz) {
    const double tf = -double(out.o.x) / double(out.d.x);
    fz = -(double(out.o.z) + tf * double(out.d.z));
    const double tp = (double(in.o.x) - double(out.o.x)) / double(out.d.x);
    pz = -(double(out.o.z) + tp * double(out.d.z));
  };
  const float x = float(0.001 * m_diagonal);
  double pz[2], fz[2];
  const LensRay from_scene{Vec3(x, 0, float(front_z() + 1)), Vec3(0, 0, -1)};
  auto to_film = trace_from_scene(from_scene);
  const LensRay from_film{Vec3(x, 0, float(rear_z() - 1)), Vec3(0, 0, 1)};
  // The stop as a circle, which a paraxial ray passes whatever its shape.
  auto to_scene = trace_film(from_film, true, nullptr);
  if (!to_film || !to_scene) throw std::invalid_argument("no light passes through the lens along its axis (is the aperture stop closed?)");
  cardinal(from_scene, *to_film, pz[0], fz[0]);
  cardinal(from_film, *to_scene, pz[1], fz[1]);
  const double f = fz[0] - pz[0];
  const double z = -focus_distance;
  const double c = (pz[1] - z - pz[0]) * (pz[1] - z - 4 * f - pz[0]);
  if (!(c > 0) || !std::isfinite(c) || !(f > 0))
    throw std::invalid_argument("the lens cannot focus at this distance (too close, or the lens does not converge light)");
  const double delta = 0.5 * (pz[1] - z + pz[0] - std::sqrt(c));
  return m_interfaces.back().thickness + delta;
}

// The bound on the rear surface's plane of the rays from film points (r, 0), r in [r0, r1],
// that pass the lens (pbrt-v4 sec. 5.4.5): rays toward points of a box, the points that pass
// collected, their box grown by twice the spacing of the points. The first box is the square
// 1.5 times the rear surface's radius; a second round samples the first round's bound, so that
// the growth, which a narrow stop would otherwise find larger than itself, follows the pupil.
LensSystem::Bounds LensSystem::bound_exit_pupil(double r0, double r1) const {
  const double ext = 1.5 * m_interfaces.back().aperture_radius;
  Bounds search{-ext, -ext, ext, ext};
  for (int round = 0; round < 2; ++round) {
    Bounds b{1e300, 1e300, -1e300, -1e300};
    bool any = false;
    for (int i = 0; i < kPupilSamples; ++i) {
      const double fx = r0 + (r1 - r0) * (i + 0.5) / kPupilSamples;
      const double px = search.x0 + (search.x1 - search.x0) * radical_inverse(2, uint32_t(i));
      const double py = search.y0 + (search.y1 - search.y0) * radical_inverse(3, uint32_t(i));
      if (any && px >= b.x0 && px <= b.x1 && py >= b.y0 && py <= b.y1) continue;
      DRay ray{{fx, 0, 0}, DVec{px - fx, py, -rear_z()}.normalized()};
      float w;
      if (!trace_out(m_interfaces, m_aperture ? &*m_aperture : nullptr, true, ray, w)) continue;
      any = true;
      b.x0 = std::min(b.x0, px), b.x1 = std::max(b.x1, px);
      b.y0 = std::min(b.y0, py), b.y1 = std::max(b.y1, py);
    }
    if (!any) return round == 0 ? Bounds{} : search;
    const double w = search.x1 - search.x0, h = search.y1 - search.y0;
    const double grow = 2 * std::sqrt(w * w + h * h) / std::sqrt(double(kPupilSamples));
    search = Bounds{b.x0 - grow, b.y0 - grow, b.x1 + grow, b.y1 + grow};
  }
  return search;
}

const LensSystem::Bounds& LensSystem::pupil_bounds(double r) const {
  const int k = int(r * m_intervals_per_metre);
  return m_pupils[size_t(std::clamp(k, 0, kPupilIntervals - 1))];
}

LensSystem::Sample LensSystem::sample(double x, double y, Vec2 u) const {
  const double r = std::sqrt(x * x + y * y);
  const Bounds& b = pupil_bounds(r);
  Sample s;
  if (b.empty()) return s;
  // A point of the bound for film points on +x, turned to the film point's angle (the lens is
  // round).
  const double px = b.x0 + (b.x1 - b.x0) * double(u.x), py = b.y0 + (b.y1 - b.y0) * double(u.y);
  const double inv_r = r != 0 ? 1 / r : 0;
  const double sin_t = y * inv_r, cos_t = r != 0 ? x * inv_r : 1;
  // Lens space: toward the rear surface's plane at z = -rear_z.
  DRay ray{{x, y, 0}, DVec{cos_t * px - sin_t * py - x, sin_t * px + cos_t * py - y, -rear_z()}.normalized()};
  // The camera's measurement (pbrt-v4 eq. 5.9): cos^4 of the ray's angle to the axis times
  // the sampled area over the squared distance to the rear surface, times the stop's
  // transmission.
  const double cos_theta = -ray.d.z;
  float stop = 1;
  if (!trace_out(m_interfaces, m_aperture ? &*m_aperture : nullptr, false, ray, stop)) return s;
  const float w = float(stop * cos_theta * cos_theta * cos_theta * cos_theta * b.area() / (rear_z() * rear_z()));
  const LensRay out = to_camera(ray);
  if (!std::isfinite(w) || !is_finite(out.d) || !is_finite(out.o)) return s;  // a lens of absurd sizes
  s.ray = out;
  s.weight = w;
  return s;
}

}  // namespace tray
