// The camera: perspective (a pinhole, or a thin lens focused at focus_distance: Kolb, Mitchell,
// Hanrahan 1995; pbrt-v4 sec. 5.2.3), orthographic (parallel rays from a window, optionally
// through a thin lens, pbrt-v4 sec. 5.2.1) or spherical (every direction around one point,
// pbrt-v4 sec. 5.3) or realistic (a lens system traced ray by ray: cameras/lens_system.h).
//
// Camera space: +x right, +y up, +z forward (the viewing direction). The field of view and the
// orthographic window span the shorter image side. Pixel (0, 0) is the top-left corner.
#pragma once
#include <cstdint>
#include <memory>

#include "cameras/lens_system.h"
#include "core/ray.h"
#include "core/transform.h"
#include "core/warp.h"

namespace tray {

enum class Projection : uint8_t { kPerspective, kOrthographic, kSpherical, kRealistic };

// How a spherical camera lays the sphere out on the image.
enum class SphericalMapping : uint8_t {
  kPanorama,         // latitude-longitude: forward at the centre, up at the top, turning right across
  kEquirectangular,  // pbrt-v4's latitude-longitude layout: +x at the left edge, +z a quarter across
  kEqualArea,        // pbrt-v4's equal-area octahedral square: up at the centre, down at the corners
};

// What a scene says of its camera.
struct CameraDesc {
  Transform camera_to_world;
  Projection projection = Projection::kPerspective;
  float fov = 40;              // perspective: degrees across the shorter image side
  float view_size = 2;         // orthographic: the window's extent across the shorter side (scene units)
  float lens_radius = 0;       // perspective and orthographic; 0 is a pinhole
  float focus_distance = 1;
  SphericalMapping mapping = SphericalMapping::kPanorama;
  std::shared_ptr<const LensSystem> lens;  // realistic: the lens, focused, and its film's diagonal
  float lens_scale = 1;                    // realistic: scene units per metre of the lens (pbrt: the camera transform's scale)
};

class Camera {
 public:
  Camera() = default;
  Camera(const CameraDesc& desc, int width, int height);

  // The ray through film position (fx, fy) in pixels (continuous, in [0, width] x [0, height]),
  // through lens position u in [0,1)^2 (ignored without a lens).
  Ray generate_ray(float fx, float fy, Vec2 u_lens) const {
    float weight;
    return generate_ray(fx, fy, u_lens, weight);
  }
  // The same with the ray's weight in the camera's measurement: 1, except through a realistic
  // lens (cos^4 falloff and the pupil's size, as pbrt weighs it; 0 when the lens blocks the ray).
  Ray generate_ray(float fx, float fy, Vec2 u_lens, float& weight) const;

  int width() const { return m_width; }
  int height() const { return m_height; }
  bool has_lens() const { return m_lens_radius > 0; }

 private:
  Ray spherical_ray(float fx, float fy) const;
  Ray realistic_ray(float fx, float fy, Vec2 u_lens, float& weight) const;

  Projection m_projection = Projection::kPerspective;
  SphericalMapping m_mapping = SphericalMapping::kPanorama;
  Vec3 m_origin, m_right, m_up, m_forward;  // world-space camera frame (unit vectors)
  float m_scale_x = 1, m_scale_y = 1;       // half the view per axis: tan(fov/2) or half the window, by the aspect
  int m_width = 1, m_height = 1;
  float m_lens_radius = 0, m_focus_distance = 1;
  std::shared_ptr<const LensSystem> m_lens;
  float m_lens_scale = 1;
  float m_film_x = 0, m_film_y = 0;  // realistic: the film's half width and height in metres
};

}  // namespace tray
