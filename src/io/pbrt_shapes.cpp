// Shape: pbrt's shapes as tray's spheres, discs, quads, triangles and meshes, in world space.
//
// Orientation follows pbrt. A triangle's front is the side of cross(p1 - p0, p2 - p0) of its
// object-space winding (pbrt flips the world-space normal when the transform swaps handedness,
// which undoes the mirror), or the side of its vertex normals when it has them;
// ReverseOrientation turns it over. For spheres, discs and the other quadrics pbrt flips the
// transformed object normal both for ReverseOrientation and for a mirroring transform.
//
// Spheres and discs stay analytic under similarity transforms; other transforms, partial
// spheres and discs, annuli and cylinders become triangle meshes with smooth normals, and so
// do curves (geometry/curve.h).
#include <fmt/core.h>

#include <cmath>
#include <limits>

#include "core/math.h"
#include "geometry/curve.h"
#include "io/pbrt_builder.h"
#include "io/pbrt_loop_subdiv.h"
#include "io/ply.h"

namespace tray {

namespace {

// A patch of a sphere of radius r between heights zmin and zmax and azimuths [0, phimax]:
// outward normals, counter-clockwise seen from outside.
TriangleMesh tessellate_sphere(float r, float zmin, float zmax, float phimax) {
  TriangleMesh m;
  int nphi = std::max(4, int(std::ceil(64 * phimax / (2 * kPi))));
  float th0 = std::acos(std::clamp(zmax / r, -1.0f, 1.0f)), th1 = std::acos(std::clamp(zmin / r, -1.0f, 1.0f));
  int nth = std::max(2, int(std::ceil(32 * (th1 - th0) / kPi)));
  for (int i = 0; i <= nth; ++i)
    for (int j = 0; j <= nphi; ++j) {
      float th = th0 + (th1 - th0) * float(i) / float(nth), ph = phimax * float(j) / float(nphi);
      Vec3 n(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      m.positions.push_back(n * r);
      m.normals.push_back(n);
      m.uvs.emplace_back(float(j) / float(nphi), float(i) / float(nth));
    }
  for (int i = 0; i < nth; ++i)
    for (int j = 0; j < nphi; ++j) {
      uint32_t a = uint32_t(i * (nphi + 1) + j), b = a + uint32_t(nphi + 1), c = a + 1, d = b + 1;
      for (uint32_t k : {a, b, c, c, b, d}) m.indices.push_back(k);
    }
  return m;
}

// An annulus between radii ri and r at height h, azimuths [0, phimax]; normal +z.
TriangleMesh tessellate_disk(float h, float r, float ri, float phimax) {
  TriangleMesh m;
  int nphi = std::max(4, int(std::ceil(64 * phimax / (2 * kPi)))), nr = 4;
  for (int i = 0; i <= nr; ++i)
    for (int j = 0; j <= nphi; ++j) {
      float rho = ri + (r - ri) * float(i) / float(nr), ph = phimax * float(j) / float(nphi);
      m.positions.emplace_back(rho * std::cos(ph), rho * std::sin(ph), h);
      m.normals.emplace_back(0.0f, 0.0f, 1.0f);
      m.uvs.emplace_back(float(j) / float(nphi), float(i) / float(nr));
    }
  for (int i = 0; i < nr; ++i)
    for (int j = 0; j < nphi; ++j) {
      uint32_t a = uint32_t(i * (nphi + 1) + j), b = a + uint32_t(nphi + 1), c = a + 1, d = b + 1;
      for (uint32_t k : {a, b, c, c, b, d}) m.indices.push_back(k);
    }
  return m;
}

// The side of a cylinder of radius r from zmin to zmax, azimuths [0, phimax]; outward normals.
TriangleMesh tessellate_cylinder(float r, float zmin, float zmax, float phimax) {
  TriangleMesh m;
  int nphi = std::max(4, int(std::ceil(64 * phimax / (2 * kPi))));
  for (int i = 0; i <= 1; ++i)
    for (int j = 0; j <= nphi; ++j) {
      float ph = phimax * float(j) / float(nphi);
      m.positions.emplace_back(r * std::cos(ph), r * std::sin(ph), i ? zmax : zmin);
      m.normals.emplace_back(std::cos(ph), std::sin(ph), 0.0f);
      m.uvs.emplace_back(float(j) / float(nphi), float(i));
    }
  for (int j = 0; j < nphi; ++j) {
    uint32_t a = uint32_t(j), b = a + 1, c = a + uint32_t(nphi + 1), d = c + 1;
    for (uint32_t k : {a, b, c, c, b, d}) m.indices.push_back(k);
  }
  return m;
}

// Moves an object-space mesh to world space: flip reverses every triangle's winding, negate
// turns the vertex normals around.
void to_world(TriangleMesh& m, const Transform& t, bool flip, bool negate) {
  for (Vec3& p : m.positions) p = t.point(p);
  for (Vec3& n : m.normals) {
    n = t.normal(n);
    float l = length(n);
    n = l > 0 ? n / l : n;
    if (negate) n = -n;
  }
  if (flip)
    for (size_t i = 0; i + 2 < m.indices.size(); i += 3) std::swap(m.indices[i + 1], m.indices[i + 2]);
}

float triangle_area(const TriangleMesh& m, size_t f) {
  Vec3 a = m.positions[m.indices[3 * f]], b = m.positions[m.indices[3 * f + 1]], c = m.positions[m.indices[3 * f + 2]];
  return 0.5f * length(cross(b - a, c - a));
}

// pbrt's "power" counts the emission image's mean luminance (1 without an image).
float power_norm(const PbrtAreaLight& a) {
  const float y = a.texture_mean.luminance();
  return a.texture >= 0 && y > 0 ? y : 1.0f;
}

constexpr size_t kMaxPrimitives = size_t(1) << 27;
// Loop subdivision keeps its topology in hash maps: a few hundred bytes a triangle.
constexpr size_t kMaxSubdividedTriangles = size_t(1) << 22;

}  // namespace

void PbrtBuilder::count_primitives(size_t n, const FileLoc& loc) {
  m_primitives += n;
  if (m_primitives > kMaxPrimitives)
    pbrt_error(loc, fmt::format("the scene has more than {} shapes and triangles (2^27, the BVH's limit)", kMaxPrimitives));
}

void PbrtBuilder::shape(Directive& d) {
  auto at = m_gs.attributes.find("shape");
  d.params.defaults = at == m_gs.attributes.end() ? nullptr : &at->second;
  if (m_current_object) {
    if (m_gs.area_light)
      m_diag.warn(d.loc, "area lights in object instances are not supported (as in pbrt); the instanced shape does not emit");
    m_objects[*m_current_object]->shapes.push_back(RecordedShape{d, m_gs});
    return;
  }
  build_shape(d, m_gs, m_gs.ctm, false);
}

void PbrtBuilder::add_geometry(const ShapeGeometry& g, float area, const ShapeTarget& t, const FileLoc& loc) {
  Bounds3 box = std::visit([](const auto& x) { return x.bounds(); }, g);
  if (!within_coordinate_limit(box)) pbrt_error(loc, "the shape reaches beyond the coordinate limit of 1e30");
  count_primitives(1, loc);
  Shape s{g, t.material, -1, t.media};
  if (t.light) {
    // The sampling density is one over the area, and the power (radiance times area) weighs
    // the choice among lights: both must be finite.
    if (!t.light->L.is_black() && !(area >= std::numeric_limits<float>::min()))
      pbrt_error(loc, fmt::format("the area light has zero area ({})", area));
    const PbrtAreaLight& a = *t.light;
    Rgb Le = a.L;
    if (a.power > 0) Le = Le * (a.power / ((a.two_sided ? 2 : 1) * area * kPi * power_norm(a)));
    if (!Le.is_finite() || !std::isfinite((Le * a.texture_max).max() * area * 2 * kPi))
      pbrt_error(a.loc, "AreaLightSource: the emitted light is beyond the range of 32-bit floats for this shape");
    if (!(Le * a.texture_max).is_black()) {
      s.light = int32_t(m_scene.lights.size());
      AreaLight light{g, Le, a.two_sided, a.texture, a.texture_mean};
      light.material = int32_t(t.material);
      m_scene.lights.push_back(std::move(light));
    }
  }
  m_scene.shapes.push_back(s);
}

void PbrtBuilder::add_mesh(TriangleMesh m, std::vector<float> power_area, const ShapeTarget& t, const FileLoc& loc,
                           const std::string& what) {
  // With vertex normals, a triangle's front is the normals' side (pbrt turns the geometric
  // normal toward the shading normal); the winding is made to agree, for the light's sampling.
  if (!m.normals.empty())
    for (size_t f = 0; f < m.triangle_count(); ++f) {
      uint32_t* i = &m.indices[3 * f];
      Vec3 ng = cross(m.positions[i[1]] - m.positions[i[0]], m.positions[i[2]] - m.positions[i[0]]);
      if (dot(ng, m.normals[i[0]] + m.normals[i[1]] + m.normals[i[2]]) < 0) std::swap(i[1], i[2]);
    }
  Bounds3 box;
  for (Vec3 p : m.positions) box.expand(p);
  if (!m.positions.empty() && !within_coordinate_limit(box))
    pbrt_error(loc, fmt::format("{}: the mesh reaches beyond the coordinate limit of 1e30", what));
  // Drop the triangles that cannot be rendered, keeping power_area in step.
  size_t kept = 0, n = m.triangle_count();
  DroppedTriangles dropped;
  for (size_t f = 0; f < n; ++f) {
    const uint32_t* i = &m.indices[3 * f];
    TriangleFault fault = triangle_fault(m.positions[i[0]], m.positions[i[1]], m.positions[i[2]]);
    dropped.add(fault);
    if (fault != TriangleFault::kNone) continue;
    for (int k = 0; k < 3; ++k) m.indices[3 * kept + size_t(k)] = m.indices[3 * f + size_t(k)];
    if (!power_area.empty()) power_area[kept] = power_area[f];
    ++kept;
  }
  m.indices.resize(3 * kept);
  if (!power_area.empty()) power_area.resize(kept);
  if (kept < n) m_diag.warn(loc, fmt::format("{}: {} skipped", what, dropped.describe()));
  if (kept == 0) return;
  count_primitives(kept, loc);

  Mesh mesh;
  mesh.material = t.material;
  uint32_t index = uint32_t(m_scene.meshes.size());
  if (t.light) {
    MeshLight light;
    light.mesh = index;
    light.two_sided = t.light->two_sided;
    for (uint32_t f = 0; f < kept; ++f) {
      Rgb Le = t.light->L;
      if (t.light->power > 0) {
        float a = power_area.empty() ? triangle_area(m, f) : power_area[f];
        Le = Le * (t.light->power / ((t.light->two_sided ? 2 : 1) * a * kPi * power_norm(*t.light)));
      }
      if (!Le.is_finite() || !std::isfinite((Le * t.light->texture_max).max() * triangle_area(m, f) * 2 * kPi))
        pbrt_error(t.light->loc, fmt::format("AreaLightSource: the emitted light is beyond the range of 32-bit floats for triangle {} of the {} at {}",
                                             f, what, loc.str()));
      light.triangles.push_back(f);
      light.radiance.push_back(Le);
      if (t.light->texture >= 0) {
        light.texture.push_back(t.light->texture);
        light.texture_mean.push_back(t.light->texture_mean);
      }
    }
    if (!(t.light->L * t.light->texture_max).is_black()) {
      mesh.light = int32_t(m_scene.lights.size());
      m_scene.lights.push_back(std::move(light));
    }
  }
  mesh.geom = std::move(m);
  mesh.media = t.media;
  m_scene.meshes.push_back(std::move(mesh));
}

void PbrtBuilder::build_shape(Directive& d, const PbrtGraphicsState& gs, const Transform& ctm, bool in_instance) {
  const std::string& type = d.strings[0];
  const ParamList& p = d.params;
  const std::string what = fmt::format("Shape \"{}\"", type);
  if (!in_instance && gs.ctm.matrix().m != gs.ctm_end.matrix().m)
    m_diag.warn(d.loc, fmt::format("{}: motion blur is not supported; the shape stays at its start transform", what));
  // A cut-out: "alpha", a float or a float texture (an image or checkerboard is kept as a
  // texture, other textures become their average).
  float alpha = 1;
  int32_t alpha_texture = -1;
  const Param* alpha_param = p.find("alpha");
  if (alpha_param) {
    auto named = alpha_param->type == ParamType::kTexture ? m_float_textures.find(alpha_param->strings.at(0)) : m_float_textures.end();
    if (named != m_float_textures.end() && named->second.scene_texture >= 0)
      alpha_texture = named->second.scene_texture;
    else
      alpha = float_value(p, "alpha", what).value_or(1.0f);
    if (alpha <= 0) {
      m_diag.warn(alpha_param->loc, fmt::format("{}: alpha 0 makes the shape invisible; it was left out", what));
      for (const Param& q : p.params) q.used = true;
      return;
    }
  }
  for (const char* ignored : {"emissionfilename", "displacement", "edgelength"})
    if (const Param* q = p.find(ignored)) m_diag.warn(q->loc, fmt::format("{}: \"{}\" is not supported and was ignored", what, ignored));

  const PbrtAreaLight* light = in_instance || !gs.area_light ? nullptr : &*gs.area_light;
  PbrtMaterialRef ref = gs.material;
  ShapeTarget target{0, light, MediumInterface{gs.inside_medium, gs.outside_medium}};
  if (ref.interface && (light || target.media.transition())) {
    // The boundary of media, which rays pass through; with an area light, a glowing surface that
    // rays pass through (pbrt-v4 counts its emission, then skips the intersection).
    if (m_interface_material == UINT32_MAX) {
      m_interface_material = uint32_t(m_scene.materials.size());
      m_scene.materials.push_back(Material::interface());
    }
    target.material = m_interface_material;
  } else if (ref.interface) {
    m_diag.warn(d.loc, fmt::format("{}: a shape with the \"interface\" material and the same medium on both sides "
                                   "changes nothing; the shape was left out", what));
    for (const Param& q : p.params) q.used = true;
    return;
  } else {
    target.material = material_index(ref);
    if (ref.interior_medium >= 0) target.media.inside = ref.interior_medium;  // subsurface: the medium inside
  }
  if (alpha < 1 || alpha_texture >= 0) target.material = cut_out_material(target.material, std::min(alpha, 1.0f), alpha_texture);

  const bool ro = gs.reverse_orientation, swaps = ctm.swaps_handedness();
  double sim = 0;
  const bool similar = ctm.is_similarity(sim, 1e-4);
  // Quadrics tessellated in object space: the normal of the transformed quadric, turned over
  // for a mirror or ReverseOrientation; the winding follows ReverseOrientation alone.
  auto add_quadric = [&](TriangleMesh m, float area, const char* why) {
    m_diag.warn(d.loc, fmt::format("{}: {}; it is approximated by {} triangles", what, why, m.triangle_count()));
    to_world(m, ctm, ro, ro != swaps);
    std::vector<float> pa(m.triangle_count(), area);
    add_mesh(std::move(m), std::move(pa), target, d.loc, what);
  };
  // Triangle meshes: the winding is reversed when exactly one of ReverseOrientation and a
  // mirroring transform applies; vertex normals turn with ReverseOrientation.
  auto add_triangles = [&](TriangleMesh m, std::vector<float> power_area) {
    to_world(m, ctm, ro != swaps, ro);
    add_mesh(std::move(m), std::move(power_area), target, d.loc, what);
  };

  if (type == "sphere") {
    float r = float(p.get_float("radius", 1));
    if (!(r > 0)) pbrt_error(d.loc, fmt::format("{}: the radius must be positive", what));
    float zmin = std::clamp(float(p.get_float("zmin", -r)), -r, r), zmax = std::clamp(float(p.get_float("zmax", r)), -r, r);
    float phimax = radians(std::clamp(float(p.get_float("phimax", 360)), 0.0f, 360.0f));
    if (zmin > zmax) std::swap(zmin, zmax);
    bool partial = zmin > -r || zmax < r || phimax < 2 * kPi;
    if (!partial && similar) {
      float rw = float(r * sim);
      add_geometry(Sphere{ctm.point(Vec3(0.0f)), rw, ro != swaps}, 4 * kPi * rw * rw, target, d.loc);
    } else {
      float area = phimax * r * (zmax - zmin) * float(sim > 0 ? sim * sim : 1);
      add_quadric(tessellate_sphere(r, zmin, zmax, phimax), area,
                  partial ? "partial spheres are not supported" : "the transform turns the sphere into an ellipsoid");
    }
  } else if (type == "disk") {
    float h = float(p.get_float("height", 0)), r = float(p.get_float("radius", 1)), ri = float(p.get_float("innerradius", 0));
    float phimax = radians(std::clamp(float(p.get_float("phimax", 360)), 0.0f, 360.0f));
    if (!(r > 0) || ri < 0 || ri >= r) pbrt_error(d.loc, fmt::format("{}: needs 0 <= innerradius < radius", what));
    if (ri == 0 && phimax >= 2 * kPi && similar) {
      Vec3 n = normalize(ctm.normal(Vec3(0, 0, 1)));
      float rw = float(r * sim);
      add_geometry(Disc(ctm.point(Vec3(0, 0, h)), ro != swaps ? -n : n, rw), kPi * rw * rw, target, d.loc);
    } else {
      float area = 0.5f * phimax * (r * r - ri * ri) * float(sim > 0 ? sim * sim : 1);
      add_quadric(tessellate_disk(h, r, ri, phimax), area,
                  similar ? "annuli and partial discs are not supported" : "the transform turns the disc into an ellipse");
    }
  } else if (type == "cylinder") {
    float r = float(p.get_float("radius", 1)), zmin = float(p.get_float("zmin", -1)), zmax = float(p.get_float("zmax", 1));
    float phimax = radians(std::clamp(float(p.get_float("phimax", 360)), 0.0f, 360.0f));
    if (!(r > 0)) pbrt_error(d.loc, fmt::format("{}: the radius must be positive", what));
    if (zmin > zmax) std::swap(zmin, zmax);
    float area = (zmax - zmin) * r * phimax * float(sim > 0 ? sim * sim : 1);
    add_quadric(tessellate_cylinder(r, zmin, zmax, phimax), area, "tray has no cylinders");
  } else if (type == "trianglemesh" || type == "bilinearmesh" || type == "loopsubdiv") {
    const bool bilinear = type == "bilinearmesh";
    const size_t per = bilinear ? 4 : 3;
    TriangleMesh m;
    m.positions = p.get_vec3s("P");
    if (m.positions.empty()) pbrt_error(d.loc, fmt::format("{}: \"point3 P\" is required", what));
    std::vector<int> idx = p.get_ints("indices");
    const Param* ip = p.find("indices");
    if (idx.empty()) {
      if (m.positions.size() != per || type == "loopsubdiv")
        pbrt_error(d.loc, fmt::format("{}: \"integer indices\" is required unless there are exactly {} points", what, per));
      for (size_t i = 0; i < per; ++i) idx.push_back(int(i));
    }
    if (idx.size() % per != 0)
      pbrt_error(ip->loc, fmt::format("{}: the number of indices ({}) is not a multiple of {}", what, idx.size(), per));
    for (int i : idx)
      if (i < 0 || size_t(i) >= m.positions.size())
        pbrt_error(ip ? ip->loc : d.loc, fmt::format("{}: index {} is out of range (there are {} points)", what, i, m.positions.size()));
    if (type != "loopsubdiv") {
      m.normals = p.get_vec3s("N");
      m.uvs = p.get_vec2s("uv");
      if (m.uvs.empty()) m.uvs = p.get_vec2s("st");  // pbrt-v3
      if (!m.normals.empty() && m.normals.size() != m.positions.size()) {
        m_diag.warn(p.find("N")->loc, fmt::format("{}: the number of normals does not match the number of points; normals ignored", what));
        m.normals.clear();
      }
      if (!m.uvs.empty() && m.uvs.size() != m.positions.size()) {
        m_diag.warn(d.loc, fmt::format("{}: the number of uvs does not match the number of points; uvs ignored", what));
        m.uvs.clear();
      }
      if (const Param* s = p.find("S"))
        m_diag.warn(s->loc, fmt::format("{}: tangents \"S\" are not supported and were ignored", what));
      p.find("faceIndices");  // only used by Ptex textures
    }
    if (type == "loopsubdiv") {
      int levels = p.get_int("levels", 3);
      if (levels < 0 || levels > 8) pbrt_error(d.loc, fmt::format("{}: levels must be in 0..8", what));
      // Each level makes four triangles of one.
      if ((idx.size() / 3) << (2 * levels) > kMaxSubdividedTriangles)
        pbrt_error(d.loc, fmt::format("{}: {} levels would make {} triangles of {}, more than the {} allowed", what, levels,
                                      (idx.size() / 3) << (2 * levels), idx.size() / 3, kMaxSubdividedTriangles));
      std::vector<uint32_t> tri(idx.begin(), idx.end());
      auto sub = loop_subdivide(m.positions, tri, levels);
      if (!sub) {
        m_diag.warn(d.loc, fmt::format("{}: the control mesh is not a manifold; it is used without subdivision", what));
        m.indices = tri;
      } else {
        m = std::move(*sub);
      }
      add_triangles(std::move(m), {});
    } else if (bilinear) {
      // Each patch (p00, p10, p01, p11): a parallelogram alone stays a quad, anything else
      // becomes two triangles.
      size_t patches = idx.size() / 4;
      if (patches == 1 && m.normals.empty()) {
        Vec3 q[4];
        for (int k = 0; k < 4; ++k) q[k] = ctm.point(m.positions[size_t(idx[size_t(k)])]);
        Vec3 eu = q[1] - q[0], ev = q[2] - q[0];
        float size = std::max(length(eu), length(ev));
        Quad quad = ro != swaps ? Quad(q[0], ev, eu) : Quad(q[0], eu, ev);
        if (length(q[0] + q[3] - q[1] - q[2]) <= 1e-5f * size && quad.area() > 0 && std::isfinite(quad.area())) {
          add_geometry(quad, quad.area(), target, d.loc);
          p.report_unused(m_diag, what);
          return;
        }
      }
      std::vector<float> pa;
      for (size_t k = 0; k < patches; ++k) {
        uint32_t a = uint32_t(idx[4 * k]), b = uint32_t(idx[4 * k + 1]), c = uint32_t(idx[4 * k + 2]), e = uint32_t(idx[4 * k + 3]);
        for (uint32_t i : {a, b, e, a, e, c}) m.indices.push_back(i);
      }
      // pbrt's patch area, shared by its two triangles (in world space).
      TriangleMesh w = m;
      to_world(w, ctm, false, false);
      for (size_t k = 0; k < patches; ++k) {
        float area = triangle_area(w, 2 * k) + triangle_area(w, 2 * k + 1);
        pa.push_back(area);
        pa.push_back(area);
      }
      add_triangles(std::move(m), std::move(pa));
    } else {
      m.indices.assign(idx.begin(), idx.end());
      if (m.triangle_count() == 1) {
        // A single triangle is a shape of its own.
        TriangleMesh w = m;
        to_world(w, ctm, ro != swaps, ro);
        Triangle t;
        for (int k = 0; k < 3; ++k) {
          uint32_t i = w.indices[size_t(k)];
          t.p[k] = w.positions[i];
          if (!w.normals.empty()) t.n[k] = w.normals[i];
          if (!w.uvs.empty()) t.t[k] = w.uvs[i];
        }
        t.has_normals = !w.normals.empty();
        if (t.has_normals && dot(t.face_normal(), t.n[0] + t.n[1] + t.n[2]) < 0) {
          std::swap(t.p[1], t.p[2]);
          std::swap(t.n[1], t.n[2]);
          std::swap(t.t[1], t.t[2]);
        }
        if (TriangleFault fault = triangle_fault(t.p[0], t.p[1], t.p[2]); fault != TriangleFault::kNone) {
          m_diag.warn(d.loc, fmt::format("{}: the triangle is {} and was skipped", what,
                                         fault == TriangleFault::kDegenerate ? "degenerate" : "too large for single precision (edges beyond about 4e9)"));
        } else {
          add_geometry(t, t.area(), target, d.loc);
        }
      } else {
        add_triangles(std::move(m), {});
      }
    }
  } else if (type == "curve") {
    add_curve(d, target, ctm, ro);
  } else if (type == "plymesh") {
    std::string file = p.get_string("filename", "");
    if (file.empty()) pbrt_error(d.loc, fmt::format("{}: \"string filename\" is required", what));
    TriangleMesh m = load_ply(resolve_path(file, p.find("filename")->loc));
    m.face_material.clear();
    add_triangles(std::move(m), {});
  } else {
    for (const Param& q : p.params) q.used = true;
    m_diag.warn(d.loc, fmt::format("{} is not supported and was left out", what));
    return;
  }
  p.report_unused(m_diag, what);
}

void PbrtBuilder::add_curve(Directive& d, const ShapeTarget& t, const Transform& ctm, bool reverse) {
  const ParamList& p = d.params;
  const std::string what = "Shape \"curve\"";
  auto fail_at = [&](const char* name, const std::string& msg) {
    const Param* q = p.find(name);
    pbrt_error(q ? q->loc : d.loc, fmt::format("{}: {}", what, msg));
  };
  const std::vector<Vec3> points = p.get_vec3s("P");
  if (points.empty()) pbrt_error(d.loc, fmt::format("{}: \"point3 P\" is required", what));
  const std::string basis = p.get_string("basis", "bezier"), type = p.get_string("type", "flat");
  if (basis != "bezier" && basis != "bspline") fail_at("basis", fmt::format("unknown basis \"{}\" (expected \"bezier\" or \"bspline\")", basis));
  if (type != "flat" && type != "ribbon" && type != "cylinder")
    fail_at("type", fmt::format("unknown type \"{}\" (expected \"flat\", \"ribbon\" or \"cylinder\")", type));
  const int degree = p.get_int("degree", 3);
  if (degree != 2 && degree != 3) fail_at("degree", fmt::format("degree {} is not supported (2 or 3)", degree));
  const bool bspline = basis == "bspline";
  const size_t segments = curve_segment_count(points.size(), bspline, degree);
  if (segments == 0)
    fail_at("P", bspline ? fmt::format("{} control points are too few for a B-spline of degree {} (at least {})", points.size(), degree, degree + 1)
                         : fmt::format("{} control points do not make Bézier segments of degree {} ({} + {} n are needed, n >= 1)",
                                       points.size(), degree, 1, degree));
  CurveDesc c;
  c.bezier = cubic_bezier_points(points, bspline, degree);
  const double width = p.get_float("width", 1);
  c.width0 = float(p.get_float("width0", width));
  c.width1 = float(p.get_float("width1", width));
  if (!(c.width0 > 0) || !(c.width1 > 0) || !std::isfinite(c.width0) || !std::isfinite(c.width1))
    fail_at(p.find("width0") ? "width0" : p.find("width1") ? "width1" : "width", "the widths must be positive");
  c.ribbon = type == "ribbon";
  std::vector<Vec3> normals = p.get_vec3s("N");
  if (c.ribbon) {
    if (normals.size() != segments + 1)
      fail_at("N", fmt::format("a ribbon of {} segments needs {} normals \"N\" (one at each end of each segment), not {}", segments, segments + 1,
                               normals.size()));
    for (Vec3& n : normals) {
      const float l = length(n);
      if (!(l > 0) || !std::isfinite(l)) fail_at("N", "a normal has no direction");
      n = n / l;
    }
    c.normals = std::move(normals);
  } else if (!normals.empty()) {
    m_diag.warn(p.find("N")->loc, fmt::format("{}: normals \"N\" only orient ribbons; ignored for type \"{}\"", what, type));
  }
  p.find("splitdepth");  // pbrt's refinement for its intersection test: no use to a mesh

  const std::vector<CurveRing> rings = curve_rings(c);
  const size_t triangles = curve_triangle_count(c, rings.size());
  count_primitives(triangles, d.loc);  // before the memory is taken
  m_diag.warn(d.loc, c.ribbon ? fmt::format("{}: tray has no curves; each ribbon becomes a strip of triangles", what)
                              : fmt::format("{}: tray has no curves; each {} curve becomes a tube of {} sides", what, type, kCurveTubeSides));
  TriangleMesh m = tessellate_curve(c, rings);
  // A tube's normals keep pointing out (its back faces are then its inside, which fibres pass):
  // pbrt's orientation matters only to the side an emitting curve lights.
  const bool turn = reverse && (c.ribbon || t.light);
  to_world(m, ctm, !c.ribbon && ctm.swaps_handedness(), turn);  // a tube's winding faces out too
  if (turn) m.fibres = false;
  if (t.light) {
    m_primitives -= triangles;  // add_mesh counts them
    add_mesh(std::move(m), {}, t, d.loc, what);
    return;
  }
  CurveBatch& batch = m_curves[{t.material, c.ribbon}];
  if (batch.mesh.positions.empty()) batch.loc = d.loc;
  batch.mesh.fibres = m.fibres;
  const uint32_t base = uint32_t(batch.mesh.positions.size());
  batch.mesh.positions.insert(batch.mesh.positions.end(), m.positions.begin(), m.positions.end());
  batch.mesh.normals.insert(batch.mesh.normals.end(), m.normals.begin(), m.normals.end());
  batch.mesh.uvs.insert(batch.mesh.uvs.end(), m.uvs.begin(), m.uvs.end());
  for (uint32_t i : m.indices) batch.mesh.indices.push_back(base + i);
}

void PbrtBuilder::flush_curves() {
  for (auto& [key, batch] : m_curves) {
    m_primitives -= batch.mesh.triangle_count();  // counted as each curve came; add_mesh counts them again
    add_mesh(std::move(batch.mesh), {}, ShapeTarget{key.first, nullptr}, batch.loc, "Shape \"curve\"");
  }
  m_curves.clear();
}

uint32_t PbrtBuilder::cut_out_material(uint32_t material, float alpha, int32_t texture) {
  auto key = std::make_tuple(material, alpha, texture);
  if (auto it = m_cut_out_materials.find(key); it != m_cut_out_materials.end()) return it->second;
  Material m = m_scene.materials[material];
  m.set_alpha(alpha, texture);
  m_scene.materials.push_back(m);
  return m_cut_out_materials[key] = uint32_t(m_scene.materials.size() - 1);
}

}  // namespace tray
