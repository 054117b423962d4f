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

// Veach's power heuristic (beta = 2) for strategy f against strategy g, with densities already
// multiplied by their sample counts.
inline float power_heuristic(float f, float g) {
  float f2 = f * f, g2 = g * g;
  return f2 + g2 > 0 ? f2 / (f2 + g2) : 0.0f;
}

}  // namespace tray
