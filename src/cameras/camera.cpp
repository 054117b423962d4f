#include "cameras/camera.h"

#include <algorithm>
#include <cmath>

namespace tray {

Camera::Camera(const CameraDesc& desc, int width, int height)
    : m_projection(desc.projection), m_mapping(desc.mapping), m_width(width), m_height(height),
      m_lens_radius(desc.projection == Projection::kSpherical || desc.projection == Projection::kRealistic ? 0 : desc.lens_radius),
      m_focus_distance(desc.focus_distance), m_lens(desc.lens), m_lens_scale(desc.lens_scale) {
  const Transform& c2w = desc.camera_to_world;
  m_origin = c2w.point(Vec3(0, 0, 0));
  m_right = normalize(c2w.vector(Vec3(1, 0, 0)));
  m_up = normalize(c2w.vector(Vec3(0, 1, 0)));
  m_forward = normalize(c2w.vector(Vec3(0, 0, 1)));
  if (m_projection == Projection::kRealistic) {
    if (!m_lens) m_projection = Projection::kPerspective;
    else {
      // The film's physical extent: its diagonal split by the image's aspect ratio (pbrt-v4).
      const double aspect = double(height) / double(width), d = m_lens->film_diagonal();
      const double x = std::sqrt(d * d / (1 + aspect * aspect));
      m_film_x = float(0.5 * x);
      m_film_y = float(0.5 * aspect * x);
    }
  }
  float half = desc.projection == Projection::kOrthographic ? 0.5f * desc.view_size : std::tan(radians(desc.fov) * 0.5f);
  float aspect = float(width) / float(height);
  if (aspect >= 1) {
    m_scale_y = half;
    m_scale_x = half * aspect;
  } else {
    m_scale_x = half;
    m_scale_y = half / aspect;
  }
}

Ray Camera::generate_ray(float fx, float fy, Vec2 u_lens, float& weight) const {
  weight = 1;
  if (m_projection == Projection::kSpherical) return spherical_ray(fx, fy);
  if (m_projection == Projection::kRealistic) return realistic_ray(fx, fy, u_lens, weight);
  float x = (2.0f * fx / float(m_width) - 1.0f) * m_scale_x;
  float y = (1.0f - 2.0f * fy / float(m_height)) * m_scale_y;
  // Camera-space origin and direction (not normalised): from the eye through the image plane at
  // z = 1, or from the window's point straight ahead.
  const bool ortho = m_projection == Projection::kOrthographic;
  Vec3 o_cam = ortho ? Vec3(x, y, 0) : Vec3(0, 0, 0);
  Vec3 d_cam = ortho ? Vec3(0, 0, 1) : Vec3(x, y, 1);
  if (m_lens_radius > 0) {
    Vec2 l = square_to_disc_concentric(u_lens) * m_lens_radius;
    // The point on the plane of focus (z = focus_distance).
    Vec3 focus = ortho ? o_cam + d_cam * m_focus_distance : d_cam * m_focus_distance;
    o_cam = o_cam + Vec3(l.x, l.y, 0);
    d_cam = focus - o_cam;
  }
  Vec3 o = m_origin + m_right * o_cam.x + m_up * o_cam.y;
  Vec3 d = normalize(m_right * d_cam.x + m_up * d_cam.y + m_forward * d_cam.z);
  return Ray{o, d, kInfinity};
}

Ray Camera::realistic_ray(float fx, float fy, Vec2 u_lens, float& weight) const {
  // The image's top-left corner is the film's bottom right, seen from behind the lens: the lens
  // turns the image over.
  const double sx = double(fx) / m_width, sy = double(fy) / m_height;
  const double x = m_film_x * (1 - 2 * sx), y = m_film_y * (2 * sy - 1);
  const LensSystem::Sample s = m_lens->sample(x, y, u_lens);
  weight = s.weight;
  if (!(s.weight > 0)) return Ray{m_origin, m_forward, kInfinity};
  const Vec3 o = m_origin + (m_right * s.ray.o.x + m_up * s.ray.o.y + m_forward * s.ray.o.z) * m_lens_scale;
  const Vec3 d = normalize(m_right * s.ray.d.x + m_up * s.ray.d.y + m_forward * s.ray.d.z);
  return Ray{o, d, kInfinity};
}

Ray Camera::spherical_ray(float fx, float fy) const {
  const float u = std::clamp(fx / float(m_width), 0.0f, 1.0f), v = std::clamp(fy / float(m_height), 0.0f, 1.0f);
  Vec3 c;  // camera space
  if (m_mapping == SphericalMapping::kEqualArea) {
    Vec3 s = square_to_sphere_equal_area(Vec2(u, v));
    c = Vec3(s.x, s.z, s.y);  // the square's pole is the camera's up (pbrt-v4 swaps y and z)
  } else {
    // theta from up (top row) to down (bottom row); phi across the image.
    const float theta = kPi * v, sin_theta = std::sin(theta), cos_theta = std::cos(theta);
    if (m_mapping == SphericalMapping::kEquirectangular) {
      const float phi = 2 * kPi * u;  // from +x toward +z
      c = Vec3(sin_theta * std::cos(phi), cos_theta, sin_theta * std::sin(phi));
    } else {
      const float phi = 2 * kPi * (u - 0.5f);  // from forward toward the right
      c = Vec3(sin_theta * std::sin(phi), cos_theta, sin_theta * std::cos(phi));
    }
  }
  Vec3 d = normalize(m_right * c.x + m_up * c.y + m_forward * c.z);
  return Ray{m_origin, d, kInfinity};
}

}  // namespace tray
