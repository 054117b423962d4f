// The closed set of BRDF models. A new model is a new struct with flags, eval, pdf, sample and
// albedo_estimate, checked by the BrdfModel concept, and one entry in Brdf.
//
// All work in the local shading frame (z = shading normal, see core/frame.h):
//   eval(wo, wi)        f(wo, wi) without the cosine; 0 for delta lobes
//   pdf(wo, wi)         solid-angle density of sample(); 0 for delta lobes
//   sample(wo, uc, u)   a direction wi with f, pdf and lobe flags; uc chooses between lobes
//                       (reflection or refraction, say), u the direction
//   albedo_estimate()   a rough directional albedo, to choose between components of a mix
//   flags()             the union of the model's lobe flags, with kLobeDelta only when every
//                       lobe is a Dirac lobe (is_delta relies on it; Plastic's smooth coating
//                       has a Dirac lobe beside a diffuse one)
//
// A Dirac lobe's sample has pdf = the probability of choosing that lobe and f = its weight
// divided by |cos(wi)|, so that the integrator's f |cos(wi)| / pdf is weight / probability.
#pragma once
#include <concepts>
#include <optional>
#include <variant>

#include "materials/coated.h"
#include "materials/conductor.h"
#include "materials/dielectric.h"
#include "materials/diffuse_transmission.h"
#include "materials/hair.h"
#include "materials/lambertian.h"
#include "materials/measured.h"
#include "materials/mirror.h"
#include "materials/oren_nayar.h"
#include "materials/phong.h"
#include "materials/plastic.h"
#include "materials/rough_dielectric.h"

namespace tray {

template <typename B>
concept BrdfModel = requires(const B& b, Vec3 w, float uc, Vec2 u) {
  { b.eval(w, w) } -> std::same_as<Rgb>;
  { b.pdf(w, w) } -> std::convertible_to<float>;
  { b.sample(w, uc, u) } -> std::same_as<std::optional<BsdfSample>>;
  { b.flags() } -> std::convertible_to<uint8_t>;
  { b.albedo_estimate() } -> std::same_as<Rgb>;
};
static_assert(BrdfModel<Lambertian>);
static_assert(BrdfModel<Phong>);
static_assert(BrdfModel<OrenNayar>);
static_assert(BrdfModel<Mirror>);
static_assert(BrdfModel<Dielectric>);
static_assert(BrdfModel<Conductor>);
static_assert(BrdfModel<RoughDielectric>);
static_assert(BrdfModel<Plastic>);
static_assert(BrdfModel<DiffuseTransmission>);
static_assert(BrdfModel<Coated>);
static_assert(BrdfModel<Hair>);
static_assert(BrdfModel<Measured>);

using Brdf =
    std::variant<Lambertian, Phong, OrenNayar, Mirror, Dielectric, Conductor, RoughDielectric, Plastic, DiffuseTransmission, Coated,
                 Hair, Measured>;

// The Lambertian model, the most common by far, is tested first: the test is a predictable
// branch and lets the compiler inline it. The other models go through the variant's dispatch,
// an indirect call anyway, kept out of line (brdf.cpp) so that the code of the integrator's
// loops, which inline these, stays small.
Rgb eval_other(const Brdf& b, Vec3 wo, Vec3 wi);
float pdf_other(const Brdf& b, Vec3 wo, Vec3 wi);
std::optional<BsdfSample> sample_other(const Brdf& b, Vec3 wo, float uc, Vec2 u);

inline Rgb eval(const Brdf& b, Vec3 wo, Vec3 wi) {
  if (const auto* l = std::get_if<Lambertian>(&b)) return l->eval(wo, wi);
  return eval_other(b, wo, wi);
}
inline float pdf(const Brdf& b, Vec3 wo, Vec3 wi) {
  if (const auto* l = std::get_if<Lambertian>(&b)) return l->pdf(wo, wi);
  return pdf_other(b, wo, wi);
}
inline std::optional<BsdfSample> sample(const Brdf& b, Vec3 wo, float uc, Vec2 u) {
  if (const auto* l = std::get_if<Lambertian>(&b)) return l->sample(wo, uc, u);
  return sample_other(b, wo, uc, u);
}
inline bool is_delta(const Brdf& b) {
  return std::visit([](const auto& m) { return (m.flags() & kLobeDelta) != 0; }, b);
}

}  // namespace tray
