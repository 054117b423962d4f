#include "lights/light_sampler.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tray {

LightSelection parse_light_selection(const std::string& s) {
  if (s == "all") return LightSelection::kAll;
  if (s == "power") return LightSelection::kPower;
  if (s == "uniform") return LightSelection::kUniform;
  if (s == "bvh") return LightSelection::kBvh;
  throw std::invalid_argument("unknown light selection \"" + s + "\" (expected all, power, uniform or bvh)");
}

namespace {

// Mesh lights of at most this many triangles that are one flat panel of one radiance are one
// entry of the light BVH.
constexpr size_t kMaxPanelTriangles = 16;

// A planar emitter of radiance Le (largest channel) and area a facing n.
LightBounds planar_bounds(const Bounds3& box, Vec3 n, float le, float a, bool two_sided) {
  LightBounds b;
  b.box = box;
  b.w = n;
  b.cos_o = 1;
  b.cos_e = 0;
  b.phi = double(le) * double(a);  // the intensity along the normal
  b.two_sided = two_sided;
  return b;
}

// The bounds of the lights that have a position; infinite lights get none.
void light_bounds(const Light& light, uint32_t index, size_t max_triangle_entries, std::vector<LightEntry>& out) {
  auto point = [](Vec3 p) { return Bounds3{p, p}; };
  if (auto* pl = std::get_if<PointLight>(&light)) {
    LightBounds b;
    b.box = point(pl->p);
    b.phi = double(pl->intensity.max());
    out.push_back({index, -1, b});
  } else if (auto* il = std::get_if<ImagePointLight>(&light)) {
    LightBounds b;  // bounded as an isotropic point light of its largest intensity
    b.box = point(il->p);
    b.phi = double(il->max_intensity().max());
    out.push_back({index, -1, b});
  } else if (auto* sl = std::get_if<SpotLight>(&light)) {
    LightBounds b;
    b.box = point(sl->p);
    b.w = sl->direction;
    b.cos_o = sl->cos_falloff_start;
    // Light leaves within theta_total - theta_start of the cone of full intensity.
    b.cos_e = std::cos(std::max(0.0f, safe_acos(sl->cos_total_width) - safe_acos(sl->cos_falloff_start)));
    b.phi = double(sl->intensity.max());
    out.push_back({index, -1, b});
  } else if (auto* al = std::get_if<AreaLight>(&light)) {
    const float le = al->mean_radiance().max();
    LightBounds b;
    if (auto* s = std::get_if<Sphere>(&al->shape)) {
      b.box = s->bounds();
      b.phi = double(le) * kPiD * double(s->r) * double(s->r);  // seen from anywhere: a disc
    } else if (auto* q = std::get_if<Quad>(&al->shape)) {
      b = planar_bounds(q->bounds(), q->n, le, q->area(), al->two_sided);
    } else if (auto* d = std::get_if<Disc>(&al->shape)) {
      b = planar_bounds(d->bounds(), d->frame.n, le, d->area(), al->two_sided);
    } else if (auto* t = std::get_if<Triangle>(&al->shape)) {
      // Shading normals may turn the emitting side: then both sides bound it.
      b = planar_bounds(t->bounds(), normalize(t->face_normal()), le, t->area(), al->two_sided || t->has_normals);
    }
    out.push_back({index, -1, b});
  } else if (auto* ml = std::get_if<MeshLight>(&light)) {
    if (ml->triangles.size() > max_triangle_entries) {
      // One entry for the whole mesh: its box, normals in every direction, and the sum of its
      // triangles' intensities.
      LightBounds b;
      b.two_sided = true;
      for (size_t i = 0; i < ml->triangles.size(); ++i) {
        Vec3 a, bv, c;
        ml->geometry->vertices(ml->triangles[i], a, bv, c);
        b.box.expand(a), b.box.expand(bv), b.box.expand(c);
        b.phi += double(ml->mean_radiance(i).max()) * double(ml->area[i]);
      }
      out.push_back({index, -1, b});
      return;
    }
    const Mesh& mesh = *ml->geometry;
    const auto& g = mesh.geom;
    const size_t first = out.size();
    for (size_t i = 0; i < ml->triangles.size(); ++i) {
      const uint32_t* v = &g.indices[3 * size_t(ml->triangles[i])];
      const Vec3 a = g.positions[v[0]], b = g.positions[v[1]], c = g.positions[v[2]];
      Bounds3 box;
      box.expand(a), box.expand(b), box.expand(c);
      // The emitting side is that of the geometric normal, which the mesh turns toward the
      // interpolated vertex normal: it turns nowhere inside the triangle when the three
      // vertex normals lie on the same side (the interpolation is linear).
      Vec3 n = normalize(cross(b - a, c - a));
      bool one_side = true;
      if (!g.normals.empty()) {
        const float s0 = dot(g.normals[v[0]], n), s1 = dot(g.normals[v[1]], n), s2 = dot(g.normals[v[2]], n);
        one_side = (s0 > 0 && s1 > 0 && s2 > 0) || (s0 < 0 && s1 < 0 && s2 < 0);
        if (s0 < 0) n = -n;
      }
      out.push_back({index, int32_t(i), planar_bounds(box, n, ml->mean_radiance(i).max(), ml->area[i], ml->two_sided || !one_side)});
    }
    // A small flat panel of one radiance (the usual quad lamp of two triangles) is sampled
    // best as a whole, by area, as a quad light is: its triangles face alike, and telling them
    // apart by their bounds would cost more than it gains.
    if (out.size() == first) return;
    const LightBounds& b0 = out[first].bounds;
    bool panel = ml->triangles.size() <= kMaxPanelTriangles;
    LightBounds whole = b0;
    for (size_t i = first + 1; panel && i < out.size(); ++i) {
      const LightBounds& bi = out[i].bounds;
      panel = bi.two_sided == b0.two_sided && dot(bi.w, b0.w) > 0.9999f && ml->radiance[i - first] == ml->radiance[0];
      whole.box.expand(bi.box);
      whole.cos_o = std::min(whole.cos_o, std::nextafter(dot(bi.w, b0.w), -1.0f));
      whole.phi += bi.phi;
    }
    if (panel && out.size() - first > 1) {
      out.resize(first);
      out.push_back({index, -1, whole});
    }
  }
}

}  // namespace

void LightSampler::build(const std::vector<Light>& lights, LightSelection mode, size_t max_triangle_entries) {
  m_mode = mode;
  m_prob.clear();
  m_dist = Distribution1D();
  m_bvh = LightBvh();
  m_first_entry.clear();
  m_per_triangle.assign(lights.size(), false);
  m_infinite.clear();
  m_infinite_each = 0;
  m_tree_share = 0;
  m_single = m_single_slot = -1;
  if (mode == LightSelection::kBvh) {
    std::vector<LightEntry> entries;
    for (uint32_t i = 0; i < lights.size(); ++i) {
      m_first_entry.push_back(uint32_t(entries.size()));
      if (is_infinite(lights[i])) {
        double p = power(lights[i]);
        if (p > 0 && std::isfinite(p)) m_infinite.push_back(i);
      } else {
        const size_t before = entries.size();
        light_bounds(lights[i], i, max_triangle_entries, entries);
        m_per_triangle[i] = entries.size() > before && entries[before].slot >= 0;
      }
    }
    m_bvh.build(std::move(entries));
    const size_t shares = m_infinite.size() + (m_bvh.empty() ? 0 : 1);
    if (shares > 0) {
      m_infinite_each = float(1.0 / double(shares));
      m_tree_share = m_bvh.empty() ? 0.0 : 1.0 / double(shares);
    }
    uint32_t e;
    double pmf;
    if (m_infinite.empty() && m_bvh.single_leaf() && m_bvh.pick(Vec3(0.0f), Vec3(0.0f), 0.5f, e, pmf)) {
      m_single = int32_t(m_bvh.entry(e).light);
      m_single_slot = m_bvh.entry(e).slot;
    }
    return;
  }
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

bool LightSampler::pick(Vec3 p, Vec3 n, float u, LightPick& out) const {
  if (m_single >= 0) {
    out = {uint32_t(m_single), m_single_slot, 1.0f};
    return true;
  }
  if (m_mode == LightSelection::kBvh) {
    // The infinite lights take the first shares of [0, 1), the tree the last one.
    const float infinite_part = float(m_infinite.size()) * m_infinite_each;
    if (u < infinite_part) {
      size_t k = std::min(size_t(u / m_infinite_each), m_infinite.size() - 1);
      out = {m_infinite[k], -1, m_infinite_each};
      return true;
    }
    if (m_bvh.empty()) return false;
    float v = m_infinite.empty() ? u : std::min((u - infinite_part) / (1 - infinite_part), kOneMinusEpsilon);
    uint32_t e;
    double pmf;
    if (!m_bvh.pick(p, n, v, e, pmf)) return false;
    out = {m_bvh.entry(e).light, m_bvh.entry(e).slot, float(m_tree_share * pmf)};
    return out.prob > 0;
  }
  if (m_prob.empty()) return false;
  if (m_prob.size() == 1) {
    out = {0, -1, m_prob[0]};
    return true;
  }
  float pdf;
  size_t cell;
  m_dist.sample(u, pdf, cell);
  out = {uint32_t(cell), -1, m_prob[cell]};
  return true;
}

float LightSampler::probability(uint32_t i, int32_t slot, Vec3 p, Vec3 n) const {
  if (m_mode == LightSelection::kAll) return 1;
  if (m_mode != LightSelection::kBvh) return i < m_prob.size() ? m_prob[i] : 0;
  if (m_single >= 0) return i == uint32_t(m_single) && (m_single_slot < 0 || slot == m_single_slot) ? 1.0f : 0.0f;
  if (i >= m_first_entry.size()) return 0;
  if (std::find(m_infinite.begin(), m_infinite.end(), i) != m_infinite.end()) return m_infinite_each;
  const uint32_t e = m_first_entry[i] + (per_triangle(i) ? uint32_t(std::max(slot, 0)) : 0);
  if (e >= m_bvh.size() || m_bvh.entry(e).light != i) return 0;
  return float(m_tree_share * m_bvh.pmf(p, n, e));
}

float LightSampler::surface_pdf_general(const std::vector<Light>& lights, uint32_t i, uint32_t tri, Vec3 ref, Vec3 ref_n, Vec3 p,
                                Vec3 n) const {
  const Light& l = lights[i];
  int32_t slot = -1;
  if (per_triangle(i))
    if (auto* m = std::get_if<MeshLight>(&l)) slot = m->slot_of(tri);
  return probability(i, slot, ref, ref_n) * surface_pdf_li(l, slot, ref, p, n);
}

}  // namespace tray
