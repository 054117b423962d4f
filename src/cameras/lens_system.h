// A camera lens as a stack of spherical glass surfaces and an aperture stop, traced ray by ray
// from the film into the scene: pbrt's realistic camera (Kolb, Mitchell and Hanrahan 1995, "A
// Realistic Camera Model for Computer Graphics"; pbrt-v4 sec. 5.4), with its lens files, its
// focusing by the thick-lens approximation and its weighting of rays.
//
// Lens space, in metres: the film is the plane z = 0 and the lens lies toward -z, its rear
// surface's vertex at z = -rear_z(); camera space is lens space with z negated (+z forward).
#pragma once
#include <optional>
#include <vector>

#include "cameras/aperture.h"
#include "core/vec.h"

namespace tray {

// One surface of the lens, from the front (the scene's side) to the back. Lens files give
// these in millimetres; the values here are in metres.
struct LensInterface {
  double curvature_radius;  // 0 for the aperture stop; > 0 when the centre of curvature lies behind (toward the film)
  double thickness;         // distance along the axis to the next surface (the last one's: to the film)
  double eta;               // index of refraction behind the surface (toward the film); 0 for the stop
  double aperture_radius;
};

struct LensRay {
  Vec3 o, d;  // camera space, d not normalised
};

class LensSystem {
 public:
  // Every rear surface's distance to the film set so that the plane at focus_distance (metres
  // from the film) is sharp; film_diagonal in metres. The stop is a circle, or shaped by
  // `aperture`. Throws std::invalid_argument when the lens passes no light along its axis or
  // cannot focus that close.
  LensSystem(std::vector<LensInterface> interfaces, double focus_distance, double film_diagonal,
             std::optional<Aperture> aperture = std::nullopt);

  // Traces a camera-space ray from the film toward the scene; nullopt when a surface's aperture
  // blocks it or it is totally reflected. `weight`, when given, receives the stop's
  // transmission where the ray crosses it (1 for a round stop).
  std::optional<LensRay> trace_from_film(const LensRay& r, float* weight = nullptr) const;
  // The same from the scene toward the film (used for focusing).
  std::optional<LensRay> trace_from_scene(const LensRay& r) const;

  // The ray that leaves film point (x, y) (camera space, metres) through the exit pupil's bound
  // at u in [0,1)^2, with pbrt's weight cos^4(theta) * A / rear_z^2 (A the bound's area): zero
  // weight when the lens blocks it.
  struct Sample {
    LensRay ray;
    float weight = 0;
  };
  Sample sample(double x, double y, Vec2 u) const;

  double rear_z() const { return m_interfaces.back().thickness; }
  double front_z() const;
  const std::vector<LensInterface>& interfaces() const { return m_interfaces; }
  // The rectangle on the rear surface's plane, for film points at distance r from the centre
  // along +x, that holds every ray the lens lets through ({lo, hi}; empty when none passes).
  struct Bounds {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return !(x1 > x0 && y1 > y0); }
    double area() const { return empty() ? 0 : (x1 - x0) * (y1 - y0); }
  };
  const Bounds& pupil_bounds(double r) const;
  double film_diagonal() const { return m_diagonal; }
  const std::optional<Aperture>& aperture() const { return m_aperture; }

 private:
  // trace_from_film, with the stop taken as the circle that holds the aperture's shape when
  // `bounding` (a bound for film points on +x then holds at every angle, though the shape is
  // not round).
  std::optional<LensRay> trace_film(const LensRay& r, bool bounding, float* weight) const;
  double focus_thick_lens(double focus_distance) const;
  Bounds bound_exit_pupil(double r0, double r1) const;

  std::vector<LensInterface> m_interfaces;
  double m_diagonal;
  double m_intervals_per_metre;  // of film radius, for pupil_bounds
  std::optional<Aperture> m_aperture;
  std::vector<Bounds> m_pupils;  // for film radii in kPupilIntervals equal steps of half the diagonal
};

}  // namespace tray
