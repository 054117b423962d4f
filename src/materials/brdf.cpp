#include "materials/brdf.h"

namespace tray {

Rgb eval_other(const Brdf& b, Vec3 wo, Vec3 wi) {
  return std::visit([&](const auto& m) { return m.eval(wo, wi); }, b);
}

float pdf_other(const Brdf& b, Vec3 wo, Vec3 wi) {
  return std::visit([&](const auto& m) { return m.pdf(wo, wi); }, b);
}

std::optional<BsdfSample> sample_other(const Brdf& b, Vec3 wo, float uc, Vec2 u) {
  return std::visit([&](const auto& m) { return m.sample(wo, uc, u); }, b);
}

}  // namespace tray
