// Types shared by every BRDF model.
#pragma once
#include <cstdint>

#include "core/vec.h"

namespace tray {

// Which kind of lobe produced a sample.
enum LobeFlags : uint8_t {
  kLobeNone = 0,
  kLobeReflection = 1 << 0,
  kLobeTransmission = 1 << 1,
  kLobeDiffuse = 1 << 2,
  kLobeGlossy = 1 << 3,
  kLobeDelta = 1 << 4,  // a Dirac lobe (perfect mirror or refraction): pdf and value are implicit
};

// Which lobes of an interface a sample may take: both, or one alone (a layered model samples
// its coating's refraction and reflection separately, materials/coated.h).
enum class Lobes : uint8_t { kBoth, kReflection, kTransmission };

// A direction sampled from a BRDF, in the local shading frame.
struct BsdfSample {
  Vec3 wi;
  Rgb f;      // BRDF value f(wo, wi) (for delta lobes, the weight of the Dirac delta)
  float pdf;  // solid-angle density (for delta lobes, the discrete probability of the lobe)
  uint8_t flags = kLobeNone;
  // Set by models whose sample is a random walk (materials/coated.h): f / pdf is an unbiased
  // estimate of the sample's weight, but pdf is not the density of wi. MIS then needs the
  // model's pdf(wo, wi), which the material returns instead (Material::sample).
  bool pdf_is_proportional = false;
  bool is_delta() const { return flags & kLobeDelta; }
};

}  // namespace tray
