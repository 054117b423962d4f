#include "integrators/ambient_occlusion.h"

#include "core/frame.h"
#include "core/warp.h"
#include "integrators/path_common.h"

namespace tray {

template <typename S>
Rgb ambient_occlusion_li(const Scene& scene, Ray ray, S& sampler, PathStats& stats, PathAovs* aovs) {
  if (aovs) *aovs = PathAovs{};
  Hit hit;
  Scene::HitInfo info;
  float distance = 0;  // from the camera, across the interfaces passed
  for (int crossings = 0;; ++crossings) {
    ++stats.rays;
    if (!scene.intersect(ray, hit)) return Rgb(0.0f);
    info = scene.resolve(ray, hit);
    distance += hit.t * length(ray.d);
    if (!scene.materials[info.material].is_interface() || crossings == kMaxCrossings) break;
    ray = spawn_ray(info.sp.p, info.sp.ng, ray.d);
  }
  const SurfacePoint& sp = info.sp;
  // The geometric normal on the camera's side (pbrt-v4 faces it to the ray).
  const Vec3 n = dot(sp.ng, ray.d) > 0 ? -sp.ng : sp.ng;
  if (aovs) {
    aovs->normal = n;
    aovs->depth = distance;
    aovs->albedo = Rgb(1.0f);
  }
  // With cosine-distributed directions the estimator cos / (pi pdf) is 1 for each open one.
  const Vec3 wi = Frame::from_normal(n).to_world(square_to_cosine_hemisphere(sampler.get_2d()));
  Ray probe = spawn_ray(sp.p, n, wi);
  probe.t_max = scene.settings.ao_distance;
  ++stats.rays;
  if (scene.occluded(probe)) return Rgb(0.0f);
  if (aovs) aovs->direct = Rgb(1.0f);
  return Rgb(1.0f);
}

template Rgb ambient_occlusion_li<IndependentSampler>(const Scene&, Ray, IndependentSampler&, PathStats&, PathAovs*);
template Rgb ambient_occlusion_li<StratifiedSampler>(const Scene&, Ray, StratifiedSampler&, PathStats&, PathAovs*);

}  // namespace tray
