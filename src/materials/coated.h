// A base (Lambertian or conductor) under a dielectric coating, with a layer between the two
// that absorbs and may scatter: pbrt-v4's coateddiffuse and coatedconductor, its LayeredBxDF
// (Pharr, Jakob, Humphreys, "Physically Based Rendering", 4th ed., section 14.3), after the
// position-free random walks of Guo, Hasan and Zhao 2018, "Position-Free Monte Carlo
// Simulation for Arbitrary Layered BSDFs".
//
// Light enters through the coating (smooth or GGX-rough, index eta), crosses the layer (of
// thickness d and unit extinction, so a crossing at cosine mu keeps exp(-d / |mu|) unless the
// layer's medium scatters it, with single-scattering albedo `layer_albedo` and Henyey-Greenstein
// asymmetry g), bounces between base and coating and leaves through the coating. eval, pdf and
// sample estimate this by random walks between the two interfaces:
//
//   eval    the coating's own reflection plus, per walk, next-event estimates toward wi at
//           every vertex on the base and in the medium, combined by the power heuristic with
//           the walk's own crossings of a rough coating (pbrt's estimator; the weight of a
//           crossing uses the density with which the estimate toward wi would have drawn the
//           same segment, so that the two weights of a path sum to one); unbiased, noisy.
//   pdf     the coating's reflection density plus a one-bounce estimate (coating, base,
//           coating), mixed 9:1 with the uniform density of the sphere, as pbrt-v4 does: an
//           approximation, used only for MIS weights, for which any positive density is fair.
//   sample  the coating's reflection, or a walk from wo until it leaves through the coating,
//           chosen by the coating's reflectance against the layer's albedo estimate (as
//           plastic chooses; pbrt-v4 by the reflectance alone): f / pdf is an unbiased weight,
//           but pdf is not wi's density (BsdfSample::pdf_is_proportional; Material::sample
//           then puts pdf(wo, wi) in its place).
//
// Each walk draws its numbers from a generator seeded with the directions' bits, so a value is
// a function of its arguments (images stay the same for any thread count). `samples` walks
// are averaged; a walk has at most `max_depth` vertices, with Russian roulette past three.
// Reflects on both sides (two-sided, as pbrt's coated materials); transmits nothing.
//
// Parameters: eta (default 1.5), coating widths alpha_x, alpha_y (default 0), the base,
// thickness (default 0.01), layer_albedo (default 0) and g (default 0) of the layer, max_depth
// (default 10), samples (default 1).
#pragma once
#include <optional>
#include <variant>

#include "materials/bsdf_sample.h"
#include "materials/conductor.h"
#include "materials/lambertian.h"
#include "materials/trowbridge_reitz.h"

namespace tray {

struct Coated {
  float eta = 1.5f;
  TrowbridgeReitz distribution{};  // the coating's microfacets
  std::variant<Lambertian, Conductor> base{Lambertian{}};
  float thickness = 0.01f;
  Rgb layer_albedo{0.0f};  // of the medium in the layer; black: it only absorbs
  float g = 0;
  uint8_t max_depth = 10, samples = 1;

  // A texture's value at a hit: the Lambertian base's albedo, or the conductor base's
  // normal-incidence reflectance in air, its indices then taken relative to the coating's as
  // pbrt-v4 takes them (divided by eta).
  void set_albedo(Rgb a) {
    if (auto* l = std::get_if<Lambertian>(&base)) l->albedo = a;
  }
  void set_reflectance(Rgb r) {
    if (auto* c = std::get_if<Conductor>(&base)) {
      c->set_reflectance(r);
      c->eta = c->eta * (1 / eta);
      c->k = c->k * (1 / eta);
    }
  }
  // The conductor base's microfacets (a roughness texture's, say), or null.
  TrowbridgeReitz* base_distribution() {
    auto* c = std::get_if<Conductor>(&base);
    return c ? &c->distribution : nullptr;
  }

  uint8_t flags() const;
  Rgb eval(Vec3 wo, Vec3 wi) const;
  float pdf(Vec3 wo, Vec3 wi) const;
  std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const;
  // The smooth coating's reflectance at normal incidence plus what it lets the base return
  // (the internal reflections summed for a base that returns light as it came).
  Rgb albedo_estimate() const;
};

}  // namespace tray
