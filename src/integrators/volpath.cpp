#include "integrators/volpath.h"

#include <bit>
#include <cmath>
#include <new>
#include <optional>
#include <type_traits>
#include <variant>

#include "core/rng.h"
#include "integrators/path_common.h"
#include "media/tracking.h"

namespace tray {

namespace {

// How a vertex scatters: a material in its shading frame, or a medium's phase function.
struct Scatterer {
  const Material* mat = nullptr;  // null at a medium vertex
  const Frame* frame = nullptr;
  Vec3 wo_local;                          // at a surface
  const HenyeyGreenstein* phase = nullptr;  // in a medium
  Vec3 wo;                                // in a medium, the unit direction back along the path

  // f(wo, wi) |cos theta_i| at a surface, the phase function in a medium, and the density of
  // sampling wi (world space) the vertex's own way.
  Rgb f(Vec3 wi, float& pdf) const {
    if (phase) {
      pdf = phase->eval(wo, wi);
      return Rgb(pdf);
    }
    Vec3 wl = frame->to_local(wi);
    pdf = mat->pdf(wo_local, wl);
    return mat->eval(wo_local, wl) * std::fabs(wl.z);
  }
};

// Where a vertex is: the point, its geometric normal (zero in a medium) and its medium.
struct Place {
  Vec3 p, ng;
  int32_t medium;
  MediumInterface media;  // of the surface (none in a medium)
  bool surface() const { return ng.x != 0 || ng.y != 0 || ng.z != 0; }
  // A ray leaving the place in direction d, or toward the point q.
  Ray leave(Vec3 d) const { return surface() ? spawn_ray(p, ng, d) : Ray{p, d, kInfinity}; }
  Ray leave_to(Vec3 q) const { return surface() ? spawn_ray_to(p, ng, q) : Ray{p, q - p, 1.0f - 1e-4f}; }
  int32_t medium_toward(Vec3 d) const { return surface() ? media.medium_toward(d, ng, medium) : medium; }
};

// The fraction of light that a shadow ray from a vertex carries to its light: zero when a
// surface other than an interface blocks it, otherwise the product of the transmittances of
// the media it crosses. `target` is the ray's end (unused for rays toward infinite lights).
Rgb shadow_transmittance(const Scene& scene, Ray r, int32_t medium, bool infinite, Vec3 target, Pcg32& rng, PathStats& stats) {
  Rgb tr(1.0f);
  auto through = [&](float t) {  // the medium's transmittance over the ray's first t units of r.d
    if (medium < 0) return Rgb(1.0f);
    const float len = length(r.d);
    return medium_transmittance(scene.media[size_t(medium)], r.o, r.d * (1.0f / len), t * len, rng);
  };
  if (!scene.interfaces) {
    // No surface lets the ray through: one occlusion query, then the one medium's attenuation.
    ++stats.rays;
    if (scene.occluded(r)) return Rgb(0.0f);
    return through(r.t_max);
  }
  for (int crossing = 0; crossing <= kMaxCrossings; ++crossing) {
    ++stats.rays;
    Hit hit;
    if (!scene.intersect(r, hit)) return tr * through(r.t_max);
    const Scene::HitInfo info = scene.resolve(r, hit);
    if (!scene.materials[info.material].is_interface()) return Rgb(0.0f);
    tr *= through(hit.t);
    if (tr.is_black()) return tr;
    medium = scene.medium_interface(hit).medium_toward(r.d, info.sp.ng, medium);
    r = infinite ? spawn_ray(info.sp.p, info.sp.ng, r.d) : spawn_ray_to(info.sp.p, info.sp.ng, target);
  }
  return Rgb(0.0f);
}

// Point, spot and image lights: delta lights at a place.
bool is_positional(const Light& l) {
  return std::holds_alternative<PointLight>(l) || std::holds_alternative<SpotLight>(l) || std::holds_alternative<ImagePointLight>(l);
}
Vec3 position_of(const Light& l) {
  if (const auto* p = std::get_if<PointLight>(&l)) return p->p;
  if (const auto* i = std::get_if<ImagePointLight>(&l)) return i->p;
  return std::get<SpotLight>(l).p;
}

// The light of the point and spot lights scattered toward the path along the segment
// o + t d, t in [t_begin, t_end) (unit d), of medium m: light_samples times, a light picked
// by power and a distance with density proportional to 1 / (squared distance to the light),
// equiangular sampling (Kulla and Fajardo 2012, "Importance Sampling Techniques for Path
// Tracing in Participating Media"): t = delta + D tan(theta) for theta uniform between
// the angles of the segment's ends seen from the light, D the light's distance from the line
// and delta the foot of the perpendicular. Near a light, distance sampling followed by light
// sampling is dominated by the 1 / r^2 of the rare points close to it; this density cancels it.
// The segment of a grid medium is its part inside the grid's box, where the medium is.
template <typename S>
Rgb equiangular_lights(const Scene& scene, Vec3 o, Vec3 d, float t_begin, float t_end, const Medium& m, int32_t medium,
                       S& sampler, Pcg32& rng, PathStats& stats) {
  const std::vector<uint32_t>& lights = scene.positional_lights;
  Rgb sum(0.0f);
  const int n = scene.settings.light_samples;
  for (int k = 0; k < n; ++k) {
    const float u_pick = sampler.get_1d(), u_t = sampler.get_1d();
    float pick_pdf;
    size_t index;
    scene.positional_power.sample(u_pick, pick_pdf, index);
    const float prob = pick_pdf / float(lights.size());  // the density over [0, 1) is n times the cell's probability
    if (!(prob > 0)) continue;
    const Light& l = scene.lights[lights[std::min(index, lights.size() - 1)]];
    const Vec3 c = position_of(l);
    const float delta = dot(c - o, d);
    const float dist = length(c - (o + d * delta));
    if (!(dist > 0)) continue;  // a ray through the light itself: a set of measure zero
    // With a = tan(theta_a) and b = tan(theta_b), the angle between the ends is
    // atan2(b - a, 1 + a b) (their sine and cosine over cos(theta_a) cos(theta_b) > 0), or
    // atan2(1, a) up to theta_b = pi / 2; and tan(theta_a + phi) = (a + tan phi) / (1 - a tan phi).
    // One inverse tangent instead of two, and b - a from the segment's length, without the
    // cancellation of two nearly equal angles.
    const float a = (t_begin - delta) / dist;
    const float span = t_end < kInfinity ? fast_atan2((t_end - t_begin) / dist, 1 + a * ((t_end - delta) / dist)) : fast_atan2(1.0f, a);
    if (!(span > 0)) continue;
    const float tp = std::tan(u_t * span);
    const float x = dist * ((a + tp) / (1 - a * tp));
    const float t = delta + x;
    if (!(t >= t_begin && t < t_end)) continue;
    const float pdf = dist / (span * (dist * dist + x * x));
    const Vec3 p = o + d * t;
    auto ls = sample_li(l, -1, p, Vec2(0.5f, 0.5f));
    if (!ls) continue;
    const float phase = m.phase.eval(-d, ls->wi);
    const Rgb sigma_s = m.homogeneous() ? m.sigma_s : m.at(p).sigma_s;
    if (sigma_s.is_black()) continue;
    const Rgb tr = shadow_transmittance(scene, Ray{p, ls->p - p, 1.0f - 1e-4f}, medium, false, ls->p, rng, stats);
    if (tr.is_black()) continue;
    sum += medium_transmittance(m, o, d, t, rng) * sigma_s * ls->L * tr * (phase / (pdf * prob * float(n)));
  }
  return sum;
}

// Next-event estimation at a vertex: the light samples' contributions (before the path's
// throughput), each weighted by MIS against the vertex's own sampling for non-delta lights.
// Draws, for each shadow ray, the light choice (unless every light is sampled) and the point.
// In a medium, the point and spot lights are left to equiangular sampling along the segments
// (equiangular_lights), which estimates all of their in-scattered light.
template <typename S>
Rgb sample_lights(const Scene& scene, const Place& at, const Scatterer& sc, S& sampler, Pcg32& rng, PathStats& stats) {
  Rgb sum(0.0f);
  if (scene.lights.empty()) return sum;
  const int n = scene.settings.light_samples;
  auto one = [&](const Light& l, int32_t slot, float prob, Vec2 u) {
    if (!at.surface() && is_positional(l)) return;
    auto ls = sample_li(l, slot, at.p, u);
    if (!ls || ls->pdf == 0) return;
    float pdf_scatter;
    Rgb f = sc.f(ls->wi, pdf_scatter);
    if (f.is_black()) return;
    const Vec3 target = ls->n == Vec3(0.0f) ? ls->p : offset_origin(ls->p, ls->n, -ls->wi);
    const Ray shadow = ls->infinite ? at.leave(ls->wi) : at.leave_to(target);
    const Rgb tr = shadow_transmittance(scene, shadow, at.medium_toward(ls->wi), ls->infinite, target, rng, stats);
    if (tr.is_black()) return;
    const float pdf = ls->pdf * prob;
    float w = 1;
    if (!ls->delta && scene.settings.mis) w = power_heuristic(float(n) * pdf, pdf_scatter);
    sum += f * ls->L * tr * (w / (pdf * float(n)));
  };
  if (scene.light_sampler.mode() == LightSelection::kAll) {
    for (const Light& light : scene.lights)
      for (int k = 0; k < n; ++k) one(light, -1, 1.0f, sampler.get_2d());
    return sum;
  }
  for (int k = 0; k < n; ++k) {
    LightPick pick;
    const bool picked = scene.light_sampler.pick(at.p, at.ng, sampler.get_1d(), pick);
    const Vec2 u = sampler.get_2d();  // drawn whether or not a light was picked
    if (picked) one(scene.lights[pick.light], pick.slot, pick.prob, u);
  }
  return sum;
}

Pcg32 tracking_rng(const Ray& ray) {
  auto bits = [](float f) { return uint64_t(std::bit_cast<uint32_t>(f)); };
  const uint64_t h = hash_combine(hash_combine(bits(ray.o.x) | bits(ray.o.y) << 32, bits(ray.o.z) | bits(ray.d.x) << 32),
                                  bits(ray.d.y) | bits(ray.d.z) << 32);
  return Pcg32(h, mix64(h));
}

}  // namespace

template <typename S>
Rgb volpath_li(const Scene& scene, Ray ray, S& sampler, PathStats& stats, PathAovs* aovs) {
  const RenderSettings& cfg = scene.settings;
  const int max_depth = cfg.integrator == RenderSettings::Integrator::kDirect ? std::min(cfg.max_depth, 1) : cfg.max_depth;
  Rgb L(0.0f), beta(1.0f);
  bool specular = true;  // camera rays and rays after delta lobes see emitters with full weight
  float pdf_dir = 0;     // density of the direction sample that made the current ray
  Vec3 prev_p, prev_n;   // where that ray started, and the geometric normal there (0 in a medium)
  int diffuse = 0;
  int32_t medium = scene.camera_medium;
  if (aovs) *aovs = PathAovs{};
  // The hero channel, which samples every distance along the path, and each channel's density
  // of the path's distances over the hero's: a contribution is divided by their mean, the
  // balance heuristic over the three ways of sampling the path.
  const int hero = std::min(int(sampler.get_1d() * 3), 2);
  Rgb r(1.0f);
  auto add = [&](Rgb c, int bounces, int diffuse_bounces) {
    add_contribution(cfg, c * (1.0f / r.average()), bounces, diffuse_bounces, L, aovs);
  };
  // Emission found at vertex `depth` (one past the last scattering event).
  int depth = 0;
  auto emit = [&](Rgb Le, float w, bool weighted) { add(weighted ? beta * Le * w : beta * Le, depth, diffuse); };
  // Russian roulette on the way to the vertex after `depth`: false when the path ends. As on
  // surfaces, the path ends with probability rr_probability, except that one still carrying
  // more than 1 - rr_probability of its light (its throughput over the channel balance) ends
  // only with probability 1 - that, and one carrying all of it goes on for sure: in media that
  // lose little light a walk takes hundreds of scattering events, and a fixed probability
  // would give the few long walks weights of (1 - q)^-n.
  auto survive = [&]() {
    if (depth + 1 < cfg.rr_depth) return true;
    const float carried = (beta * (1.0f / r.average())).max();
    const float q = std::min(cfg.rr_probability, std::max(0.0f, 1.0f - carried));
    if (sampler.get_1d() < q) return false;
    beta *= 1.0f / (1.0f - q);
    return true;
  };
  // Random numbers for tracking through grid media, whose count has no bound: a generator
  // of the path's own, seeded from its camera ray.
  Pcg32 rng = tracking_rng(ray);
  int crossings = 0;
  float travelled = 0;  // by the camera ray across the interfaces it passed, for the depth account
  for (;;) {
    Hit hit;
    ++stats.rays;
    const bool found = scene.intersect(ray, hit);

    if (medium >= 0) {
      // A distance by the hero channel's density; r tracks every channel's density of the
      // same path relative to the hero's.
      const Medium& m = scene.media[size_t(medium)];
      const float len = length(ray.d);
      const float t_surface = found ? hit.t * len : kInfinity;
      const Vec3 dir = ray.d * (1.0f / len);
      float s = kInfinity;  // where the path scatters, if before the surface
      if (m.homogeneous()) {
        const Rgb st = m.sigma_t();
        // The medium's own emission along the whole segment, exactly.
        if (!m.emission.is_black()) add(beta * m.emitted(t_surface), depth, diffuse);
        if (!scene.positional_lights.empty() && depth < max_depth && !m.sigma_s.is_black())
          add(beta * equiangular_lights(scene, ray.o, dir, 0.0f, t_surface, m, medium, sampler, rng, stats), depth + 1, diffuse);
        const float sh = st[hero];
        s = sh > 0 ? -std::log1p(-sampler.get_1d()) / sh : kInfinity;
        if (s < t_surface) {
          const Rgb tr = m.transmittance(s);
          const Rgb density = st * tr;  // of scattering at s, per channel
          const float ph = density[hero];
          beta *= m.sigma_s * tr * (1.0f / ph);
          r *= density * (1.0f / ph);
        } else {
          const Rgb tr = m.transmittance(t_surface);
          if (!(tr[hero] > 0)) break;  // an unbounded medium that attenuates every channel
          beta *= tr * (1.0f / tr[hero]);
          r *= tr * (1.0f / tr[hero]);
        }
      } else {
        float t0, t1;
        if (!scene.positional_lights.empty() && depth < max_depth && m.clip(ray.o, dir, t_surface, t0, t1))
          add(beta * equiangular_lights(scene, ray.o, dir, t0, t1, m, medium, sampler, rng, stats), depth + 1, diffuse);
        auto emit = [&](Rgb c, Rgb r_e) { add_contribution(cfg, c * (1.0f / r_e.average()), depth, diffuse, L, aovs); };
        const Collision c = delta_track(m, ray.o, dir, t_surface, hero, rng, beta, r, emit);
        if (c.kind == Collision::kAbsorb) break;
        if (c.kind == Collision::kScatter) s = c.t;
      }
      if (s < t_surface) {
        if (depth >= max_depth || beta.is_black()) break;
        const Vec3 wo = -dir;
        const Place at{ray.o + ray.d * (s / len), Vec3(0.0f), medium, {}};
        if (aovs && depth == 0) {
          // The denoiser's guides where the camera ray scatters first: the medium's colour (its
          // single-scattering albedo), a normal facing the camera and the distance.
          const MediumPoint mp = m.homogeneous() ? MediumPoint{m.sigma_a, m.sigma_s, m.emission} : m.at(at.p);
          const Rgb st = mp.sigma_a + mp.sigma_s;
          auto ratio = [](float a, float b) { return b > 0 ? a / b : 0.0f; };
          aovs->albedo = Rgb(ratio(mp.sigma_s.r, st.r), ratio(mp.sigma_s.g, st.g), ratio(mp.sigma_s.b, st.b));
          aovs->normal = wo;
          aovs->depth = travelled + s;
        }
        Scatterer sc;
        sc.phase = &m.phase;
        sc.wo = wo;
        add(beta * sample_lights(scene, at, sc, sampler, rng, stats), depth + 1, diffuse);
        const Vec3 wi = m.phase.sample(wo, sampler.get_2d());
        pdf_dir = m.phase.eval(wo, wi);  // the phase function over its density: beta stays
        specular = false;
        prev_p = at.p;
        prev_n = Vec3(0.0f);
        if (!survive()) break;
        ray = Ray{at.p, wi, kInfinity};
        ++depth;
        crossings = 0;
        continue;
      }
    }

    if (!found) {
      escaped_emission(scene, ray.d, specular, pdf_dir, prev_p, prev_n, emit);
      break;
    }
    auto [sp, material, light, tri] = scene.resolve(ray, hit);
    const MediumInterface media = scene.medium_interface(hit);
    const Material& stored = scene.materials[material];
    if (stored.is_interface()) {
      // Through the boundary, into the medium beyond it; nothing else changes. An emitting one
      // (pbrt's area light on an "interface" shape) glows, weighed against the light samples
      // of the path's last vertex, whose shadow rays pass through it alike.
      surface_emission(scene, light, tri, sp, -ray.d, specular, pdf_dir, prev_p, prev_n, emit);
      medium = media.medium_toward(ray.d, sp.ng, medium);
      if (depth == 0) travelled += hit.t * length(ray.d);
      if (++crossings > kMaxCrossings) break;
      ray = spawn_ray(sp.p, sp.ng, ray.d);
      continue;
    }
    crossings = 0;
    const Vec3 wo = -ray.d;
    if (aovs && depth == 0) {
      aovs->normal = dot(sp.ns, wo) < 0 ? -sp.ns : sp.ns;
      aovs->depth = travelled + hit.t * length(ray.d);
    }
    surface_emission(scene, light, tri, sp, wo, specular, pdf_dir, prev_p, prev_n, emit);
    if (depth >= max_depth) break;

    alignas(Material) unsigned char textured[sizeof(Material)];
    const Material& mat = material_at(scene, stored, sp, depth == 0, aovs, textured);
    if (mat.is_black()) break;
    Frame frame = shading_frame(scene, mat, hit, sp, wo, depth == 0, aovs);
    const Place at{sp.p, sp.ng, medium, media};
    Scatterer sc;
    sc.mat = &mat;
    sc.frame = &frame;
    sc.wo_local = frame.to_local(wo);
    if (!mat.is_delta()) add(beta * sample_lights(scene, at, sc, sampler, rng, stats), depth + 1, diffuse + (mat.is_diffuse() ? 1 : 0));
    const float u_select = sampler.get_1d();
    auto bs = mat.sample(sc.wo_local, u_select, sampler.get_2d());
    if (!bs) break;
    const Vec3 wi = frame.to_world(bs->wi);
    beta *= bs->f * (std::fabs(bs->wi.z) / bs->pdf);
    specular = bs->is_delta();
    if (bs->flags & kLobeDiffuse) ++diffuse;
    pdf_dir = bs->pdf;
    prev_p = sp.p;
    prev_n = sp.ng;
    if (beta.is_black() || !survive()) break;
    medium = at.medium_toward(wi);
    ray = spawn_ray(sp.p, sp.ng, wi);
    ++depth;
  }
  return L;
}

template Rgb volpath_li<IndependentSampler>(const Scene&, Ray, IndependentSampler&, PathStats&, PathAovs*);
template Rgb volpath_li<StratifiedSampler>(const Scene&, Ray, StratifiedSampler&, PathStats&, PathAovs*);

}  // namespace tray
