#include "scene/scene.h"

namespace tray {

void Scene::prepare() {
  camera = Camera(camera_desc, settings.width, settings.height);
  geometry = SceneGeometry(shapes, meshes, materials, textures);
  accel.build(geometry, settings.accel);
  Bounds3 b = geometry.bounds();
  float radius = b.empty() ? 1.0f : 0.5f * length(b.extent());
  for (Light& l : lights) {
    if (auto* m = std::get_if<MeshLight>(&l)) {
      m->finish(meshes[m->mesh]);
      m->textures = &textures;
    }
    if (auto* a = std::get_if<AreaLight>(&l)) a->emission = a->texture >= 0 ? &textures[size_t(a->texture)] : nullptr;
  }
  infinite_lights.clear();
  for (uint32_t i = 0; i < lights.size(); ++i) {
    if (auto* inf = std::get_if<ConstantInfiniteLight>(&lights[i])) inf->scene_radius = radius;
    if (auto* env = std::get_if<EnvironmentLight>(&lights[i])) env->scene_radius = radius;
    if (auto* dir = std::get_if<DirectionalLight>(&lights[i])) dir->scene_radius = radius;
    if (std::holds_alternative<ConstantInfiniteLight>(lights[i]) || std::holds_alternative<EnvironmentLight>(lights[i]))
      infinite_lights.push_back(i);
  }
  light_sampler.build(lights, settings.light_selection);
}

}  // namespace tray
