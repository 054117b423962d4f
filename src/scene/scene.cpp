#include "scene/scene.h"

#include <fmt/core.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.h"

namespace tray {

PixelBounds render_bounds(const RenderSettings& s) {
  PixelBounds b;
  if (s.pixel_bounds) {
    b = *s.pixel_bounds;
    b.x0 = std::clamp(b.x0, 0, s.width);
    b.x1 = std::clamp(b.x1, 0, s.width);
    b.y0 = std::clamp(b.y0, 0, s.height);
    b.y1 = std::clamp(b.y1, 0, s.height);
  } else {
    const auto& c = s.crop_window;
    auto edge = [](int n, double f) { return int(std::clamp(std::ceil(double(n) * f), 0.0, double(n))); };
    b = {edge(s.width, c[0]), edge(s.width, c[1]), edge(s.height, c[2]), edge(s.height, c[3])};
  }
  if (b.width() <= 0 || b.height() <= 0) {
    const PixelBounds& p = s.pixel_bounds ? *s.pixel_bounds : PixelBounds{};
    throw InputError(s.pixel_bounds ? fmt::format("the pixel bounds [{} {} {} {}] hold no pixel of the {}x{} image", p.x0, p.x1, p.y0, p.y1, s.width, s.height)
                                    : fmt::format("the crop window [{} {} {} {}] holds no pixel of the {}x{} image", s.crop_window[0],
                                                  s.crop_window[1], s.crop_window[2], s.crop_window[3], s.width, s.height));
  }
  return b;
}

// Fibres on surfaces that are not fibre tubes (ribbons, other shapes) take their offset across
// the fibre from each hit's v, as pbrt-v4 does on every shape (materials/hair.h): those
// surfaces get a copy of their material that binds it, made once per material.
void Scene::bind_fibre_offsets() {
  auto has_offset = [](const Material& m) {
    for (int i = 0; i < m.binding_count(); ++i)
      if (m.binding(i).param == TextureBinding::kFibreOffset) return true;
    return false;
  };
  std::vector<int64_t> variant(materials.size(), -1);
  auto remap = [&](uint32_t& index) {
    if (index >= variant.size() || !materials[index].is_fibre() || has_offset(materials[index])) return;
    if (variant[index] < 0) {
      Material v = materials[index];
      for (int c = 0; c < v.size(); ++c)
        if (std::holds_alternative<Hair>(v.component(c).brdf) && v.binding_count() < Material::kMaxBindings)
          v.bind(TextureBinding{uint8_t(c), TextureBinding::kFibreOffset, 0});
      if (!has_offset(v)) return;  // its textures fill every binding: h from the normal
      materials.push_back(v);
      variant[index] = int64_t(materials.size() - 1);
    }
    index = uint32_t(variant[index]);
  };
  auto survey = [&](std::vector<Shape>& ss, std::vector<Mesh>& ms) {
    for (Shape& s : ss) remap(s.material);
    for (Mesh& m : ms) {
      if (m.geom.fibres) continue;
      remap(m.material);
      for (uint32_t& f : m.face_material) remap(f);
    }
  };
  survey(shapes, meshes);
  for (Object& o : objects) survey(o.shapes, o.meshes);
}

void Scene::prepare() {
  bind_fibre_offsets();
  camera = Camera(camera_desc, settings.width, settings.height);
  pixel_filter = PixelFilter(settings.filter);
  // Triangle shapes' unit normals, computed once rather than at every hit. Meshes' are not
  // stored: the extra load of a large mesh's normal cost more than the arithmetic it saved.
  auto cache_normals = [](std::vector<Shape>& ss) {
    for (Shape& s : ss)
      if (auto* t = std::get_if<Triangle>(&s.geometry)) t->cache_normal();
  };
  cache_normals(shapes);
  for (Object& o : objects) cache_normals(o.shapes);
  // The objects' accelerators first: the scene's sees each instance through its object's.
  tbb::parallel_for(size_t(0), objects.size(), [&](size_t i) {
    Object& o = objects[i];
    o.geometry = SceneGeometry(o.shapes, o.meshes, materials, textures);
    o.accel.build(o.geometry, settings.accel);
  });
  for (const Instance& in : instances)
    if (in.object >= objects.size()) throw std::logic_error("an instance names an object the scene does not have");
  geometry = SceneGeometry(shapes, meshes, materials, textures, instances, objects);
  // Which surfaces bound media or let rays through: only those decide how paths are traced.
  auto check = [&](int32_t m) {
    if (m < -1 || m >= int32_t(media.size())) throw std::logic_error("a medium index is out of range");
  };
  check(camera_medium);
  for (Medium& m : media) m.prepare();
  interfaces = false;
  bool transitions = false;
  auto survey = [&](const std::vector<Shape>& ss, const std::vector<Mesh>& ms) {
    auto is_interface = [&](uint32_t m) { return m < materials.size() && materials[m].is_interface(); };
    auto bounds = [&](const MediumInterface& mi) {
      check(mi.inside);
      check(mi.outside);
      transitions = transitions || mi.transition();
    };
    for (const Shape& s : ss) {
      bounds(s.media);
      interfaces = interfaces || is_interface(s.material);
    }
    for (const Mesh& m : ms) {
      bounds(m.media);
      interfaces = interfaces || is_interface(m.material) || std::any_of(m.face_material.begin(), m.face_material.end(), is_interface);
    }
  };
  survey(shapes, meshes);
  for (const Object& o : objects) survey(o.shapes, o.meshes);
  volumetric = camera_medium >= 0 || interfaces || transitions;
  accel.build(geometry, settings.accel);
  Bounds3 b = geometry.bounds();
  float radius = b.empty() ? 1.0f : 0.5f * length(b.extent());
  const bool cut_outs = std::any_of(materials.begin(), materials.end(), [](const Material& m) { return m.has_alpha(); });
  mean_opacity.clear();
  if (cut_outs) {
    // Each mask's mean once: many cut-out materials may share one large image.
    std::vector<float> texture_alpha(textures.size(), -1.0f);
    for (const Material& m : materials) {
      float a = m.alpha();
      if (m.alpha_texture() >= 0) {
        float& t = texture_alpha[size_t(m.alpha_texture())];
        if (t < 0) t = texture_alpha_mean(textures[size_t(m.alpha_texture())]);
        a *= t;
      }
      mean_opacity.push_back(a);
    }
  }
  for (Light& l : lights) {
    if (auto* m = std::get_if<MeshLight>(&l)) {
      m->textures = &textures;
      m->cut_outs = cut_outs ? &materials : nullptr;
      m->mean_opacity = cut_outs ? &mean_opacity : nullptr;
      m->finish(meshes[m->mesh]);
    }
    if (auto* a = std::get_if<AreaLight>(&l)) {
      a->emission = a->texture >= 0 ? &textures[size_t(a->texture)] : nullptr;
      const bool cut_out = a->material >= 0 && size_t(a->material) < materials.size() && materials[size_t(a->material)].has_alpha();
      a->cut_out = cut_out ? &materials[size_t(a->material)] : nullptr;
      a->mean_opacity = cut_out ? mean_opacity[size_t(a->material)] : 1.0f;
      a->textures = textures;
      if (auto* t = std::get_if<Triangle>(&a->shape)) t->cache_normal();  // its own copy of the shape
    }
  }
  infinite_lights.clear();
  positional_lights.clear();
  for (uint32_t i = 0; i < lights.size(); ++i) {
    if (std::holds_alternative<PointLight>(lights[i]) || std::holds_alternative<SpotLight>(lights[i]) ||
        std::holds_alternative<ImagePointLight>(lights[i]))
      positional_lights.push_back(i);
    if (auto* inf = std::get_if<ConstantInfiniteLight>(&lights[i])) inf->scene_radius = radius;
    if (auto* env = std::get_if<EnvironmentLight>(&lights[i])) env->scene_radius = radius;
    if (auto* dir = std::get_if<DirectionalLight>(&lights[i])) dir->scene_radius = radius;
    if (std::holds_alternative<ConstantInfiniteLight>(lights[i]) || std::holds_alternative<EnvironmentLight>(lights[i]))
      infinite_lights.push_back(i);
  }
  // The power of each point, spot and image light (a spot light's over its cone, taking the
  // falloff as halfway), uniform when none has any.
  std::vector<float> power;
  for (uint32_t i : positional_lights) {
    if (const auto* pl = std::get_if<PointLight>(&lights[i])) {
      power.push_back(4 * kPi * pl->intensity.average());
    } else if (const auto* il = std::get_if<ImagePointLight>(&lights[i])) {
      power.push_back(float(il->power()));
    } else {
      const SpotLight& sl = std::get<SpotLight>(lights[i]);
      power.push_back(2 * kPi * sl.intensity.average() * (1 - 0.5f * (sl.cos_falloff_start + sl.cos_total_width)));
    }
  }
  if (std::none_of(power.begin(), power.end(), [](float w) { return w > 0; })) std::fill(power.begin(), power.end(), 1.0f);
  positional_power = power.empty() ? Distribution1D() : Distribution1D(power);
  light_sampler.build(lights, settings.light_selection);
}

}  // namespace tray
