#include "lights/light_sampler.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tray {

LightSelection parse_light_selection(const std::string& s) {
  if (s == "all") return LightSelection::kAll;
  if (s == "power") return LightSelection::kPower;
  if (s == "uniform") return LightSelection::kUniform;
  throw std::invalid_argument("unknown light selection \"" + s + "\" (expected all, power or uniform)");
}

void LightSampler::build(const std::vector<Light>& lights, LightSelection mode) {
  m_mode = mode;
  // Weights in double precision, divided by the largest before they become floats, so that no
  // weight or sum overflows whatever the scene's size.
  std::vector<double> w(lights.size(), 1.0);
  if (mode == LightSelection::kPower)
    for (size_t i = 0; i < lights.size(); ++i) {
      double p = power(lights[i]);
      w[i] = p > 0 && std::isfinite(p) ? p : 0;  // NaN and negative powers are never picked
    }
  double largest = 0, total = 0;
  for (double x : w) largest = std::max(largest, x);
  if (!(largest > 0)) {
    w.assign(lights.size(), 1.0);
    largest = 1;
  }
  std::vector<float> weights(lights.size());
  for (size_t i = 0; i < lights.size(); ++i) {
    weights[i] = float(w[i] / largest);
    total += double(weights[i]);
  }
  m_prob.resize(lights.size());
  for (size_t i = 0; i < lights.size(); ++i) m_prob[i] = float(double(weights[i]) / total);
  m_dist = lights.empty() ? Distribution1D() : Distribution1D(weights);
}

uint32_t LightSampler::pick(float u, float& prob) const {
  if (m_prob.size() == 1) {
    prob = m_prob[0];
    return 0;
  }
  float pdf;
  size_t cell;
  m_dist.sample(u, pdf, cell);
  prob = m_prob[cell];
  return uint32_t(cell);
}

}  // namespace tray
