// Constants and scalar helpers.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace tray {

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr double kPiD = 3.14159265358979323846;
inline constexpr float kInvPi = 0.31830988618379067154f;
inline constexpr float kInv2Pi = 0.15915494309189533577f;
inline constexpr float kInv4Pi = 0.07957747154594766788f;
inline constexpr float kInfinity = std::numeric_limits<float>::infinity();
// Largest float strictly below one: uniform samples live in [0, kOneMinusEpsilon].
inline constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

// The cell that x in [0, 1] falls in on a grid of n cells. NaN and values below 0 give cell 0,
// values from 1 up cell n - 1, without converting an out-of-range float to an integer.
inline int cell_index(float x, int n) {
  float f = x * float(n);
  return f > 0 ? (f < float(n - 1) ? int(f) : n - 1) : 0;
}

inline float radians(float deg) { return deg * (kPi / 180.0f); }
inline float degrees(float rad) { return rad * (180.0f / kPi); }
template <typename T> constexpr T clamp(T v, T lo, T hi) { return std::min(std::max(v, lo), hi); }
inline float sqr(float v) { return v * v; }
inline float safe_sqrt(float v) { return std::sqrt(std::max(v, 0.0f)); }
inline float safe_acos(float v) { return std::acos(clamp(v, -1.0f, 1.0f)); }

// atan2(y, x) in about a third of the C library's time: a polynomial for the arc tangent of the
// smaller magnitude over the larger (Abramowitz and Stegun 4.4.49, after Hastings: an error of
// at most 2e-8 on [0, 1]), then its octant. Within 3e-7 of the exact angle (MathTest.FastAtan2),
// with std::atan2's values at the zeros, infinities and NaN.
inline float fast_atan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float hi = std::max(ax, ay), lo = std::min(ax, ay);
  // 1 where both are infinite (an angle of pi / 4, as std::atan2), 0 where both are zero.
  const float z = hi == lo ? (hi > 0 ? 1.0f : 0.0f) : lo / hi;
  const float z2 = z * z;
  float p = 0.0028662257f;
  p = p * z2 - 0.0161657367f;
  p = p * z2 + 0.0429096138f;
  p = p * z2 - 0.0752896400f;
  p = p * z2 + 0.1065626393f;
  p = p * z2 - 0.1420889944f;
  p = p * z2 + 0.1999355085f;
  p = p * z2 - 0.3333314528f;
  float r = z + z * (z2 * p);
  if (ay > ax) r = 0.5f * kPi - r;
  if (std::signbit(x)) r = kPi - r;
  r = std::copysign(r, y);
  return std::isnan(x) || std::isnan(y) ? x + y : r;
}

// Veach's power heuristic (beta = 2) for strategy f against strategy g, with densities already
// multiplied by their sample counts.
inline float power_heuristic(float f, float g) {
  float f2 = f * f, g2 = g * g;
  return f2 + g2 > 0 ? f2 / (f2 + g2) : 0.0f;
}

}  // namespace tray
