#include "media/tracking.h"

namespace tray {

Rgb medium_transmittance(const Medium& m, Vec3 o, Vec3 d, float dist, Pcg32& rng) {
  if (m.homogeneous()) return m.transmittance(dist);
  MajorantWalk walk = m.walk(o, d, dist);
  MajorantSegment seg;
  Rgb tr(1.0f);
  int collisions = 0;
  while (walk.next(seg)) {
    const float mu = seg.majorant.max();
    if (!(mu > 0)) continue;  // an empty cell
    for (float t = seg.t0;;) {
      const float next = t + rng.next_exponential() / mu;
      if (!(next < seg.t1)) break;
      if (++collisions > kMaxCollisions || !(next > t)) return Rgb(0.0f);
      t = next;
      const MediumPoint mp = m.at(o + d * t);
      const Rgb st = mp.sigma_a + mp.sigma_s;
      tr *= Rgb(std::max(0.0f, 1 - st.r / mu), std::max(0.0f, 1 - st.g / mu), std::max(0.0f, 1 - st.b / mu));
      if (tr.max() < 1.0f / 16) {
        if (rng.next_float() < 0.5f) return Rgb(0.0f);
        tr *= 2.0f;
      }
    }
  }
  return tr;
}

}  // namespace tray
