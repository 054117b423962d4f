#include "materials/coated.h"

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>

#include "core/math.h"
#include "core/rng.h"
#include "materials/fresnel.h"
#include "materials/rough_dielectric.h"
#include "media/medium.h"

namespace tray {

namespace {

// The walk's view of a Coated: its two interfaces and the layer between them. Directions are
// those of the upper side (a two-sided model turns wo up first); the coating is at z =
// thickness with the outside above it, the base at z = 0 facing up into the layer.
struct Layer {
  const Coated& c;
  RoughDielectric coat;
  HenyeyGreenstein phase;
  bool coat_specular, base_specular, medium;

  explicit Layer(const Coated& coated)
      : c(coated), coat{coated.eta, coated.distribution, Rgb(1.0f)}, phase{coated.g} {
    coat_specular = coat.is_dirac();
    const Conductor* metal = std::get_if<Conductor>(&c.base);
    base_specular = metal && metal->distribution.is_smooth();
    medium = !c.layer_albedo.is_black();
  }

  Rgb base_eval(Vec3 wo, Vec3 wi) const { return std::visit([&](const auto& b) { return b.eval(wo, wi); }, c.base); }
  float base_pdf(Vec3 wo, Vec3 wi) const { return std::visit([&](const auto& b) { return b.pdf(wo, wi); }, c.base); }
  std::optional<BsdfSample> base_sample(Vec3 wo, float uc, Vec2 u) const {
    return std::visit([&](const auto& b) { return b.sample(wo, uc, u); }, c.base);
  }
  // What a crossing of the layer at direction w keeps: exp(-dz / |cos|), unit extinction.
  static float transmittance(float dz, Vec3 w) {
    return std::fabs(dz) <= FLT_MIN ? 1.0f : std::exp(-std::fabs(dz / w.z));
  }
  // The depth at which a walk from depth z along w meets the medium, a free path drawn with
  // uniform u (unit extinction).
  static float free_flight(float z, Vec3 w, float u) {
    // -log(1 - u) by logf: u is a multiple of 2^-24 (Pcg32::next_float), so 1 - u is exact
    // and logf as accurate as log1pf (Pcg32::next_exponential).
    const float dz = -std::log(1.0f - u) * std::fabs(w.z);
    return w.z > 0 ? z + dz : z - dz;
  }
  // Russian roulette past a walk's third vertex once its weight is below 1/4 (pbrt-v4's rule):
  // false when the walk ends, else the weight grows to make up for the walks that ended.
  template <typename Uniform>
  static bool survive(int depth, Rgb& weight, Uniform& r) {
    if (depth <= 3 || !(weight.max() < 0.25f)) return true;
    const float q = std::max(0.0f, 1.0f - weight.max());
    if (r() < q) return false;
    weight *= 1.0f / (1.0f - q);
    return true;
  }
};

bool usable(const std::optional<BsdfSample>& s) { return s && !s->f.is_black() && s->pdf > 0 && s->wi.z != 0; }

// A generator of the walk's numbers from the bits of two directions and a salt.
Pcg32 walk_rng(Vec3 a, Vec3 b, uint64_t salt) {
  auto bits = [](Vec3 v) {
    return hash_combine(uint64_t(std::bit_cast<uint32_t>(v.x)) | uint64_t(std::bit_cast<uint32_t>(v.y)) << 32,
                        std::bit_cast<uint32_t>(v.z));
  };
  return Pcg32(hash_combine(bits(a), salt), bits(b));
}

}  // namespace

uint8_t Coated::flags() const {
  const Layer l(*this);
  uint8_t f = kLobeReflection;
  if (l.coat_specular && l.base_specular && !l.medium) return f | kLobeDelta;
  if (!l.coat_specular || std::holds_alternative<Conductor>(base) || l.medium) f |= kLobeGlossy;
  if (std::holds_alternative<Lambertian>(base)) f |= kLobeDiffuse;
  return f;
}

Rgb Coated::eval(Vec3 wo, Vec3 wi) const {
  if (wo.z < 0) {
    wo = -wo;
    wi = -wi;
  }
  if (!(wo.z > 0) || !(wi.z > 0)) return Rgb(0.0f);
  const Layer l(*this);
  Rgb f = l.coat.eval(wo, wi) * float(samples);  // the coating's own reflection
  Pcg32 rng = walk_rng(wo, wi, 0x6c61796572ull);
  auto r = [&] { return rng.next_float(); };
  for (int s = 0; s < samples; ++s) {
    // Into the layer along wo, and (the light's way, its adjoint) along wi: light leaving
    // through the coating toward wi is found by next-event estimates along wis.
    const auto wos = l.coat.sample(wo, r(), {r(), r()}, Lobes::kTransmission);
    if (!usable(wos)) continue;
    auto wis = l.coat.sample(wi, r(), {r(), r()}, Lobes::kTransmission);
    if (!usable(wis)) continue;
    wis->f *= sqr(eta);  // the adjoint's refraction does not change radiance by 1/eta^2
    Rgb beta = wos->f * (std::fabs(wos->wi.z) / wos->pdf);
    float z = thickness;
    Vec3 w = wos->wi;
    for (int depth = 0; depth < max_depth; ++depth) {
      if (!Layer::survive(depth, beta, r)) break;
      if (!l.medium) {
        z = z == thickness ? 0.0f : thickness;
        beta *= Layer::transmittance(thickness, w);
      } else {
        const float zp = Layer::free_flight(z, w, r());
        if (zp == z) continue;
        if (0 < zp && zp < thickness) {
          // Scattered in the layer: toward wis, then on in a direction the phase function draws.
          const float ph = l.phase.eval(-w, -wis->wi);
          const float wt = l.coat_specular ? 1.0f : power_heuristic(wis->pdf, ph);
          f += beta * layer_albedo * wis->f * (ph * wt * Layer::transmittance(zp - thickness, wis->wi) / wis->pdf);
          const Vec3 wn = l.phase.sample(-w, {r(), r()});
          const float pn = l.phase.eval(-w, wn);
          if (!(pn > 0) || wn.z == 0) continue;
          beta *= layer_albedo;  // the phase function over its own density
          w = wn;
          z = zp;
          if (w.z > 0 && !l.coat_specular) {
            const Rgb f_exit = l.coat.eval(-w, wi);
            if (!f_exit.is_black())
              f += beta * f_exit *
                   (Layer::transmittance(zp - thickness, w) * power_heuristic(pn, l.coat.pdf(wi, -w, Lobes::kTransmission)));
          }
          continue;
        }
        z = clamp(zp, 0.0f, thickness);
      }
      if (z == thickness) {
        // Back down from the coating's underside.
        const auto es = l.coat.sample(-w, r(), {r(), r()}, Lobes::kReflection);
        if (!usable(es)) break;
        beta *= es->f * (std::fabs(es->wi.z) / es->pdf);
        w = es->wi;
        continue;
      }
      // On the base: an estimate toward wis, then a bounce, whose way out through a rough
      // coating is a second estimate.
      if (!l.base_specular) {
        const float wt = l.coat_specular ? 1.0f : power_heuristic(wis->pdf, l.base_pdf(-w, -wis->wi));
        f += beta * l.base_eval(-w, -wis->wi) * wis->f *
             (std::fabs(wis->wi.z) * wt * Layer::transmittance(thickness, wis->wi) / wis->pdf);
      }
      const auto bs = l.base_sample(-w, r(), {r(), r()});
      if (!usable(bs)) break;
      beta *= bs->f * (std::fabs(bs->wi.z) / bs->pdf);
      w = bs->wi;
      if (!l.coat_specular) {
        const Rgb f_exit = l.coat.eval(-w, wi);
        if (!f_exit.is_black()) {
          const float wt = l.base_specular ? 1.0f : power_heuristic(bs->pdf, l.coat.pdf(wi, -w, Lobes::kTransmission));
          f += beta * f_exit * (Layer::transmittance(thickness, bs->wi) * wt);
        }
      }
    }
  }
  return f * (1.0f / float(samples));
}

float Coated::pdf(Vec3 wo, Vec3 wi) const {
  if (wo.z < 0) {
    wo = -wo;
    wi = -wi;
  }
  if (!(wo.z > 0) || !(wi.z > 0)) return 0;
  const Layer l(*this);
  Pcg32 rng = walk_rng(wi, wo, 0x706466ull);
  auto r = [&] { return rng.next_float(); };
  float sum = float(samples) * l.coat.pdf(wo, wi, Lobes::kReflection);
  for (int s = 0; s < samples; ++s) {
    // Through the coating, off the base, out through the coating.
    const auto wos = l.coat.sample(wo, r(), {r(), r()}, Lobes::kTransmission);
    const auto wis = l.coat.sample(wi, r(), {r(), r()}, Lobes::kTransmission);
    if (!usable(wos) || !usable(wis)) continue;
    if (l.coat_specular) {
      sum += l.base_pdf(-wos->wi, -wis->wi);
      continue;
    }
    const auto rs = l.base_sample(-wos->wi, r(), {r(), r()});
    if (!usable(rs)) continue;
    if (l.base_specular) {
      sum += l.coat.pdf(-rs->wi, wi);
      continue;
    }
    const float p_base = l.base_pdf(-wos->wi, -wis->wi), p_coat = l.coat.pdf(-rs->wi, wi);
    sum += power_heuristic(wis->pdf, p_base) * p_base + power_heuristic(rs->pdf, p_coat) * p_coat;
  }
  // Mixed with the sphere's uniform density, as pbrt-v4 does, so that it is never zero where
  // eval is not.
  return 0.1f * kInv4Pi + 0.9f * sum / float(samples);
}

std::optional<BsdfSample> Coated::sample(Vec3 wo, float uc, Vec2 u) const {
  if (wo.z == 0) return std::nullopt;
  const bool flip = wo.z < 0;
  if (flip) wo = -wo;
  const Layer l(*this);
  // The coating's reflection or the way into the layer, chosen as plastic chooses its lobes:
  // by the Fresnel reflectance against what the layer sends back (pbrt-v4 chooses by the
  // reflectance alone, which leaves the bright mirror image to a few samples of large weight).
  const float fresnel = fresnel_dielectric(wo.z, eta);
  const float back = std::clamp(albedo_estimate().average(), 0.05f, 1.0f);
  const float p_reflect = fresnel / (fresnel + (1.0f - fresnel) * back);
  const bool reflect = uc < p_reflect;
  const float uc_lobe = reflect ? uc / p_reflect : (uc - p_reflect) / (1.0f - p_reflect);
  auto bs = l.coat.sample(wo, std::min(uc_lobe, kOneMinusEpsilon), u, reflect ? Lobes::kReflection : Lobes::kTransmission);
  if (!usable(bs)) return std::nullopt;
  bs->pdf *= reflect ? p_reflect : 1.0f - p_reflect;
  if (reflect) {
    if (flip) bs->wi = -bs->wi;
    bs->pdf_is_proportional = !bs->is_delta();
    return bs;
  }
  Pcg32 rng = walk_rng(wo, Vec3(uc, u.x, u.y), 0x73616d706c65ull);
  auto r = [&] { return rng.next_float(); };
  // The walk's weight f |cos| / pdf so far: kept as one ratio, since the value and the density
  // of a walk of hundreds of events would each leave float's range.
  Rgb weight = bs->f * (std::fabs(bs->wi.z) / bs->pdf);
  Vec3 w = bs->wi;
  bool specular = bs->is_delta();
  float z = thickness;
  for (int depth = 0; depth < max_depth; ++depth) {
    if (!Layer::survive(depth, weight, r)) return std::nullopt;
    if (w.z == 0) return std::nullopt;
    if (!l.medium) {
      z = z == thickness ? 0.0f : thickness;
      weight *= Layer::transmittance(thickness, w);
    } else {
      const float zp = Layer::free_flight(z, w, r());
      if (zp == z) return std::nullopt;
      if (0 < zp && zp < thickness) {
        // Scattered: the phase function is sampled exactly, so the weight takes the albedo.
        const Vec3 wn = l.phase.sample(-w, {r(), r()});
        if (!(l.phase.eval(-w, wn) > 0) || wn.z == 0) return std::nullopt;
        weight *= layer_albedo;
        specular = false;
        w = wn;
        z = zp;
        continue;
      }
      z = clamp(zp, 0.0f, thickness);
    }
    const auto is = z == 0 ? l.base_sample(-w, r(), {r(), r()}) : l.coat.sample(-w, r(), {r(), r()});
    if (!usable(is)) return std::nullopt;
    specular = specular && is->is_delta();
    w = is->wi;
    if (is->flags & kLobeTransmission) {
      // Out through the coating: f |cos| / pdf is the walk's weight.
      const uint8_t lobe = kLobeReflection | (specular ? kLobeDelta : std::holds_alternative<Lambertian>(base) && !l.medium ? kLobeDiffuse : kLobeGlossy);
      BsdfSample out{flip ? -w : w, weight * is->f * (1.0f / is->pdf), 1.0f, lobe};
      out.pdf_is_proportional = !specular;
      return out;
    }
    weight *= is->f * (std::fabs(is->wi.z) / is->pdf);
  }
  return std::nullopt;
}

Rgb Coated::albedo_estimate() const {
  const float f0 = fresnel_dielectric(1.0f, eta);
  const Rgb a = std::visit([](const auto& b) { return b.albedo_estimate(); }, base);
  const float t = sqr(1.0f - f0) * sqr(Layer::transmittance(thickness, Vec3(0, 0, 1)));
  auto one = [&](float v) { return f0 + t * v / std::max(1.0f - f0 * v, 1e-3f); };
  return {one(a.r), one(a.g), one(a.b)};
}

}  // namespace tray
