#include "lights/light_sampler.h"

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
  std::vector<float> w(lights.size(), 1.0f);
  if (mode == LightSelection::kPower)
    for (size_t i = 0; i < lights.size(); ++i) w[i] = std::max(power(lights[i]).luminance(), 0.0f);
  double total = 0;
  for (float x : w) total += x;
  if (!(total > 0)) {
    w.assign(lights.size(), 1.0f);
    total = double(lights.size());
  }
  m_prob.resize(lights.size());
  for (size_t i = 0; i < lights.size(); ++i) m_prob[i] = float(double(w[i]) / total);
  m_dist = lights.empty() ? Distribution1D() : Distribution1D(w);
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
