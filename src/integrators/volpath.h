// The path tracer of integrators/path.h, extended to participating media (pbrt-v4 ch. 14,
// "Light Transport II: Volume Rendering"): homogeneous media in closed form, grid media by
// delta and ratio tracking through their majorant grids (media/tracking.h).
//
// A path knows the medium it travels in: the camera's at first, then the one on the side of
// each surface that it leaves toward (MediumInterface). Along a segment in a medium, a distance
// is sampled with density sigma_t e^(-sigma_t s) of the path's hero channel, one of the three
// colour channels chosen uniformly for the whole path. Each contribution is divided by the mean
// over the channels of their densities of the path's distances relative to the hero's: the
// one-sample balance heuristic over the three channels (hero-wavelength sampling, Wilkie et al.
// 2014, as pbrt-v4's volumetric path tracer does), so that chromatic media stay unbiased and
// their weights bounded. A distance short of the next surface is a scattering event: a vertex
// with the medium's phase function in place of a BRDF, which samples lights and a new direction
// as a surface vertex does and counts as a bounce for max_depth and Russian roulette; its light
// samples leave out the point and spot lights, whose light scattered along each segment is
// sampled by equiangular sampling instead. Otherwise the path reaches the surface, weighted by
// the segment's transmittance over its probability. Surfaces with the interface material only
// change the medium: paths and shadow rays pass through them. A shadow ray carries the
// transmittance of every medium it crosses (exact for homogeneous media), and stops at any
// other surface. Emission that a sampled direction finds is weighted against light sampling by
// the power heuristic of the two directional densities, as in path_li. A homogeneous medium's
// emission along a segment is added in closed form, a grid medium's at its tentative
// collisions. Russian roulette spares a path that still carries all its light.
#pragma once
#include "integrators/path.h"

namespace tray {

// Radiance arriving at the camera along `ray`, as path_li, in a scene with media.
template <typename S>
Rgb volpath_li(const Scene& scene, Ray ray, S& sampler, PathStats& stats, PathAovs* aovs = nullptr);

extern template Rgb volpath_li<IndependentSampler>(const Scene&, Ray, IndependentSampler&, PathStats&, PathAovs*);
extern template Rgb volpath_li<StratifiedSampler>(const Scene&, Ray, StratifiedSampler&, PathStats&, PathAovs*);

}  // namespace tray
