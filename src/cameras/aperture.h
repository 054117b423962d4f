// The shape of a lens's aperture stop: a transmission map over the square that holds the stop's
// circle, as pbrt-v4's realistic camera takes it (a built-in shape or an image). A ray that
// crosses the stop is weighted by the map's value there, and blocked where it is 0.
#pragma once
#include <optional>
#include <string_view>
#include <vector>

namespace tray {

class Aperture {
 public:
  // pbrt-v4's built-in shapes: "gaussian" (exp(-r^2) - exp(-1), zero past the circle),
  // "square" (of half the stop's width), "pentagon" (0.8 of the stop's radius) and "star"
  // (five points on the stop's circle); nullopt for any other name.
  static std::optional<Aperture> builtin(std::string_view name);
  // An image of width x height linear RGB pixels, row-major from the top-left one; its top
  // lies toward +y of lens space. The channels' mean is the transmission. Throws
  // std::invalid_argument when the image is empty, black, or holds negative or non-finite values.
  static Aperture from_image(int width, int height, const std::vector<float>& rgb);

  // The transmission at (x, y) of the stop, in units of its radius: bilinear between the
  // map's texel centres, 0 beyond its edge. The map is scaled so that its mean over the square
  // is pi/4, that of the open circle: a shaped stop lets through as much light as a round one.
  float weight(double x, double y) const;
  // The radius (in units of the stop's) of a circle outside which weight() is 0.
  double support_radius() const { return m_support; }
  int width() const { return m_w; }
  int height() const { return m_h; }

 private:
  Aperture(int w, int h, std::vector<float> v);  // rows from y = -1 up; normalises, or throws
  static Aperture draw(std::string_view name);   // one of the built-in shapes, which builtin() keeps
  // The shape `name` drawn once, kept in the I-th slot.
  template <int I>
  static const Aperture& kept(std::string_view name) {
    static const Aperture shape = draw(name);
    return shape;
  }
  int m_w = 0, m_h = 0;
  std::vector<float> m_v;
  double m_support = 0;
};

}  // namespace tray
