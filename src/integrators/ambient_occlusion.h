// Ambient occlusion (pbrt-v4's "ambientocclusion" integrator): at the first surface a camera
// ray meets, the cosine-weighted fraction of the hemisphere above it that is open out to a
// distance (infinite by default), estimated with one cosine-distributed ray a sample. Open
// surfaces show 1, enclosed ones 0; lights and materials play no part, and camera rays pass
// through interfaces (boundaries of media), which still occlude, as in pbrt-v4.
#pragma once

#include "integrators/path.h"

namespace tray {

template <typename S>
Rgb ambient_occlusion_li(const Scene& scene, Ray ray, S& sampler, PathStats& stats, PathAovs* aovs = nullptr);

extern template Rgb ambient_occlusion_li<IndependentSampler>(const Scene&, Ray, IndependentSampler&, PathStats&, PathAovs*);
extern template Rgb ambient_occlusion_li<StratifiedSampler>(const Scene&, Ray, StratifiedSampler&, PathStats&, PathAovs*);

}  // namespace tray
