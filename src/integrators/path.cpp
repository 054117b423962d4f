#include "integrators/path.h"

#include "integrators/path_common.h"
#include "textures/bump_map.h"
#include "textures/normal_map.h"

#include <new>
#include <optional>
#include <type_traits>
#include <vector>

#include <tbb/cache_aligned_allocator.h>

namespace tray {

namespace {

// A thread's scratch storage, written at every path vertex, in cache lines of its own: in a
// heap line shared with the scene's data, each write would take the line from the other cores
// reading that data.
template <typename T>
using ScratchVector = std::vector<T, tbb::cache_aligned_allocator<T>>;

struct Vertex {
  const Scene& scene;
  const SurfacePoint& sp;
  const Frame& frame;
  const Material& mat;
  Vec3 wo_local;
};

// A light sample whose shadow ray is still to be traced: it adds `c` when the ray is not
// blocked. Tracing the shadow rays after the vertex's next ray is known lets the first of them
// share a traversal with that ray (Scene::intersect_and_occluded).
struct PendingLight {
  Ray shadow;
  Rgb c;
};

// One light sample toward light `l` (with slot >= 0, toward that emissive triangle of a mesh
// light alone) picked with probability `prob` (1 when every light is sampled), weighted by MIS against BRDF sampling when the light is not a delta light. Returns
// false when it cannot contribute, and then has no shadow ray.
bool light_sample(const Vertex& v, const Light& l, int32_t slot, float prob, float n_light, Vec2 u, PendingLight& out) {
  auto ls = sample_li(l, slot, v.sp.p, u);
  if (!ls || ls->pdf == 0) return false;
  Vec3 wi_local = v.frame.to_local(ls->wi);
  Rgb f = v.mat.eval(v.wo_local, wi_local);
  if (f.is_black()) return false;
  out.shadow = ls->infinite ? spawn_ray(v.sp.p, v.sp.ng, ls->wi)
                            : spawn_ray_to(v.sp.p, v.sp.ng, ls->n == Vec3(0.0f) ? ls->p : offset_origin(ls->p, ls->n, -ls->wi));
  float pdf = ls->pdf * prob;
  float w = 1;
  if (!ls->delta && v.scene.settings.mis) w = power_heuristic(n_light * pdf, v.mat.pdf(v.wo_local, wi_local));
  out.c = f * ls->L * (std::fabs(wi_local.z) * w / (pdf * n_light));
  return true;
}

// The numbers of one path vertex, drawn from the sampler in its order (samplers/sampler.h)
// before the vertex's ray is traced: they do not depend on what the ray hits, and drawing
// them first lets the CPU overlap the sampler's arithmetic with the traversal. Every vertex
// below the maximum depth draws them all, used or not (a mirror draws light numbers too), so
// that a dimension means the same thing in every path. Dimension d's numbers are first[d] and,
// for a pair, second[d] (the samplers' get_dims).
struct VertexNumbers {
  explicit VertexNumbers(ScratchVector<float>& storage, size_t dims) {
    const size_t stride = dims + StratifiedSampler::kDimsSlack;
    if (storage.size() < 2 * stride) storage.resize(2 * stride);
    first = storage.data();
    second = first + stride;
  }
  float* first;
  float* second;
  size_t next = 0;    // the next dimension for sample_lights, whose come first, in its order
  float select = 0;  // BRDF component
  Vec2 bsdf;         // BRDF direction
  float roulette = 1;

  float get_1d() { return first[next++]; }
  Vec2 get_2d() {
    ++next;
    return {first[next - 1], second[next - 1]};
  }
};

// Storage for the light numbers and samples, allocated once per thread.
thread_local ScratchVector<float> t_vertex_numbers;
thread_local ScratchVector<PendingLight> t_pending;

// Next-event estimation at a vertex with a non-delta material, with the vertex's numbers:
// appends the light samples that may contribute, in the order their contributions are summed.
void sample_lights(const Vertex& v, VertexNumbers& u, ScratchVector<PendingLight>& out) {
  const Scene& scene = v.scene;
  if (scene.lights.empty()) return;
  const int n = scene.settings.light_samples;
  // Each sample is written in place at the end of `out` and dropped when it cannot contribute:
  // a copy of a sample just written field by field would load across those stores, which the
  // CPU cannot forward.
  auto add = [&](const Light& light, int32_t slot, float prob, Vec2 ul) {
    if (!light_sample(v, light, slot, prob, float(n), ul, out.emplace_back())) out.pop_back();
  };
  if (scene.light_sampler.mode() == LightSelection::kAll) {
    for (const Light& light : scene.lights)
      for (int k = 0; k < n; ++k) add(light, -1, 1.0f, u.get_2d());
    return;
  }
  for (int k = 0; k < n; ++k) {
    LightPick pick;
    const bool picked = scene.light_sampler.pick(v.sp.p, v.sp.ng, u.get_1d(), pick);
    const Vec2 u_light = u.get_2d();  // drawn whether or not a light was picked
    if (picked) add(scene.lights[pick.light], pick.slot, pick.prob, u_light);
  }
}

// The widths (1 or 2 numbers) of a vertex's dimensions in the order they are drawn: for each
// shadow ray the light choice (unless every light is sampled) and the point on the light, then
// the BRDF component, the BRDF direction and last the roulette. Built once per thread.
const std::vector<uint8_t>& vertex_widths(bool all, int64_t shadow_rays) {
  thread_local std::vector<uint8_t> widths;
  thread_local int64_t key = -1;
  if (key != shadow_rays * 2 + all) {
    key = shadow_rays * 2 + all;
    widths.clear();
    for (int64_t k = 0; k < shadow_rays; ++k) {
      if (!all) widths.push_back(1);
      widths.push_back(2);
    }
    for (uint8_t w : {1, 2, 1}) widths.push_back(w);
  }
  return widths;
}

template <typename S>
void draw_vertex_numbers(S& sampler, const std::vector<uint8_t>& widths, size_t light_dims, bool roulette, VertexNumbers& u) {
  sampler.get_dims(widths.data(), int(widths.size()) - (roulette ? 0 : 1), u.first, u.second);
  u.next = 0;
  u.select = u.first[light_dims];
  u.bsdf = {u.first[light_dims + 1], u.second[light_dims + 1]};
  if (roulette) u.roulette = u.first[light_dims + 2];
}

}  // namespace

const Material& textured_material(const Scene& scene, const Material& stored, const SurfacePoint& sp, unsigned char* storage) {
  return *new (storage) Material(stored.at(TexturePoint{sp.uv, sp.p, sp.ng}, scene.textures));
}

Vec3 mapped_normal(const Scene& scene, const Material& mat, const Hit& hit, const SurfacePoint& sp) {
  Vec3 ns = sp.ns;
  if (mat.normal_map() >= 0)
    ns = normal_mapped(ns, scene.tangent(hit), eval_texture(scene.textures[size_t(mat.normal_map())], TexturePoint{sp.uv, sp.p, sp.ng}));
  if (mat.bump_map() >= 0) {
    const Texture& bump = scene.textures[size_t(mat.bump_map())];
    // A step in u moves the point by dp/du times the step (solid textures read the point).
    const Vec3 dpdu = scene.tangent(hit), dpdv = scene.bitangent(hit);
    auto height = [&](Vec2 duv) {
      return mat.bump_scale() * eval_texture(bump, TexturePoint{sp.uv + duv, sp.p + dpdu * duv.x + dpdv * duv.y, sp.ng}).average();
    };
    ns = bump_mapped(ns, dpdu, dpdv, height(Vec2(0, 0)), height(Vec2(kBumpStep, 0)), height(Vec2(0, kBumpStep)));
  }
  return ns;
}

template <typename S>
Rgb path_li(const Scene& scene, Ray ray, S& sampler, PathStats& stats, PathAovs* aovs) {
  const RenderSettings& cfg = scene.settings;
  const int max_depth = cfg.integrator == RenderSettings::Integrator::kDirect ? std::min(cfg.max_depth, 1) : cfg.max_depth;
  Rgb L(0.0f), beta(1.0f);
  bool specular = true;  // camera rays and rays after delta lobes see emitters with full weight
  float pdf_bsdf = 0;    // density of the BRDF sample that made the current ray
  Vec3 prev_p, prev_n;   // where that ray started, and the geometric normal there
  int diffuse = 0;        // diffuse reflections so far along the path
  if (aovs) *aovs = PathAovs{};
  auto add = [&](Rgb c, int bounces, int diffuse_bounces) { add_contribution(cfg, c, bounces, diffuse_bounces, L, aovs); };
  // Emission found at vertex `depth` (one past the last scattering event).
  int depth = 0;
  auto emit = [&](Rgb Le, float w, bool weighted) { add(weighted ? beta * Le * w : beta * Le, depth, diffuse); };
  const int64_t shadow_rays = scene.lights.empty() ? 0
                              : int64_t(cfg.light_samples) *
                                    (scene.light_sampler.mode() == LightSelection::kAll ? int64_t(scene.lights.size()) : 1);
  const bool all_lights = scene.light_sampler.mode() == LightSelection::kAll;
  const std::vector<uint8_t>& widths = vertex_widths(all_lights, shadow_rays);
  const size_t light_dims = size_t(shadow_rays) * (all_lights ? 1 : 2);
  VertexNumbers u{t_vertex_numbers, widths.size()};
  ScratchVector<PendingLight>& pending = t_pending;
  if (max_depth > 0) draw_vertex_numbers(sampler, widths, light_dims, 1 >= cfg.rr_depth, u);
  Hit hit;
  ++stats.rays;
  bool found = scene.intersect(ray, hit);
  // Each pass handles the hit of `ray` (depth: scattering events before it), then traces the
  // vertex's shadow rays and its next ray.
  for (;; ++depth) {
    if (!found) {
      escaped_emission(scene, ray.d, specular, pdf_bsdf, prev_p, prev_n, emit);
      break;
    }
    auto [sp, material, light, tri] = scene.resolve(ray, hit);
    Vec3 wo = -ray.d;
    if (aovs && depth == 0) {
      aovs->normal = dot(sp.ns, wo) < 0 ? -sp.ns : sp.ns;
      aovs->depth = hit.t * length(ray.d);
    }
    surface_emission(scene, light, tri, sp, wo, specular, pdf_bsdf, prev_p, prev_n, emit);
    if (depth >= max_depth) break;

    alignas(Material) unsigned char textured[sizeof(Material)];
    const Material& mat = material_at(scene, scene.materials[material], sp, depth == 0, aovs, textured);
    if (mat.is_black()) break;
    Frame frame = shading_frame(scene, mat, hit, sp, wo, depth == 0, aovs);
    Vec3 wo_local = frame.to_local(wo);
    // The BRDF is sampled before the light: the two do not depend on each other, and the
    // sampling arithmetic then overlaps the light sampling.
    auto bs = mat.sample(wo_local, u.select, u.bsdf);
    const bool nee = !mat.is_delta();
    pending.clear();
    if (nee) sample_lights(Vertex{scene, sp, frame, mat, wo_local}, u, pending);
    const Rgb beta_nee = beta;
    const int diffuse_nee = diffuse + (mat.is_diffuse() ? 1 : 0);

    // The next ray, unless the path ends here.
    bool next = false;
    if (bs) {
      Vec3 wi = frame.to_world(bs->wi);
      beta *= bs->f * (std::fabs(bs->wi.z) / bs->pdf);
      specular = bs->is_delta();
      if (bs->flags & kLobeDiffuse) ++diffuse;
      pdf_bsdf = bs->pdf;
      prev_p = sp.p;
      prev_n = sp.ng;
      if (!beta.is_black()) {
        ray = spawn_ray(sp.p, sp.ng, wi);
        next = true;
        // Russian roulette, from the rr_depth-th bounce on.
        if (depth + 1 >= cfg.rr_depth) {
          if (u.roulette < cfg.rr_probability)
            next = false;
          else
            beta *= 1.0f / (1.0f - cfg.rr_probability);
        }
      }
    }
    if (next && depth + 1 < max_depth) draw_vertex_numbers(sampler, widths, light_dims, depth + 2 >= cfg.rr_depth, u);

    // The shadow rays, the first one together with the next ray; the light samples that reach
    // their light add up in their order.
    Rgb direct(0.0f);
    size_t k = 0;
    if (next && !pending.empty()) {
      stats.rays += 2;
      auto r = scene.intersect_and_occluded(ray, hit, pending[0].shadow);
      found = r.hit;
      if (!r.occluded) direct += pending[0].c;
      k = 1;
    } else if (next) {
      ++stats.rays;
      found = scene.intersect(ray, hit);
    }
    for (; k < pending.size(); ++k) {
      ++stats.rays;
      if (!scene.occluded(pending[k].shadow)) direct += pending[k].c;
    }
    if (nee) add(beta_nee * direct, depth + 1, diffuse_nee);
    if (!next) break;
  }
  return L;
}

template Rgb path_li<IndependentSampler>(const Scene&, Ray, IndependentSampler&, PathStats&, PathAovs*);
template Rgb path_li<StratifiedSampler>(const Scene&, Ray, StratifiedSampler&, PathStats&, PathAovs*);

}  // namespace tray
