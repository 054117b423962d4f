// An exact, order-independent accumulator for sample values.
//
// Each value is rounded once to a multiple of 2^-kFractionBits and added as a 128-bit integer.
// Integer addition is associative, so the sum of any set of samples has the same bits whatever
// the order, the thread or the process that added them: this is what makes split renders,
// merges, resumed checkpoints and MPI reductions bit-identical to a single render.
// Resolution 2^-50 (about 9e-16) and range 2^76 cover any radiance a scene produces; values
// beyond kMaxValue are clamped (and counted by the caller as rejected).
#pragma once
#include <cmath>
#include <cstdint>

namespace tray {

__extension__ typedef __int128 int128_t;
__extension__ typedef unsigned __int128 uint128_t;

struct ExactSum {
  static constexpr int kFractionBits = 50;
  static constexpr double kScale = 1125899906842624.0;  // 2^50
  static constexpr double kMaxValue = 1e15;             // per sample: 2^27 samples cannot overflow

  int128_t v = 0;

  void add(double x) {
    x = x > kMaxValue ? kMaxValue : (x < -kMaxValue ? -kMaxValue : x);
    double r = std::nearbyint(x * kScale);
    // Through a 64-bit integer when it fits (one instruction instead of a library call).
    v += std::fabs(r) < 0x1p62 ? int128_t(int64_t(r)) : int128_t(r);
  }
  void add(const ExactSum& o) { v += o.v; }
  double value() const { return double(v) / kScale; }
};

}  // namespace tray
