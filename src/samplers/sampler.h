// Samplers hand out the random numbers of one pixel sample, dimension by dimension, in a fixed
// order (pixel 2D, lens 2D, then per bounce: for each shadow ray a light selection 1D, except
// with "all" lights, and a light point 2D; BRDF component 1D, BRDF 2D, roulette 1D from the
// roulette depth on; every bounce draws them all, whatever the surface), so that the
// stratification of each dimension lines up across the samples of a pixel. Every value is a pure function of (seed, pixel, sample index, dimension):
// renders do not depend on scheduling.
//
//   independent  uniform random numbers
//   stratified   jittered strata: each 2D dimension pair on a kx x ky grid with kx * ky = spp
//                (the most square factorisation; a prime spp gives 1 x spp strips), each 1D
//                dimension in spp strata; strata are shuffled per pixel and dimension
//   lhs          Latin hypercube: every dimension stratified into spp rows independently, so
//                that any projection (1D, 2D, 4D) has one sample per row (as the t-ray report)
//   sobol        the first two dimensions of Sobol's (0,2)-sequence for every dimension pair,
//                each pair with its own shuffle of the sample indices and its own Owen
//                scrambling (pbrt-v4's padded Sobol sampler); a (0,2)-net when spp is a power
//                of two
#pragma once
#include <string>
#include <variant>

#include "samplers/independent.h"
#include "samplers/stratified.h"

namespace tray {

enum class SamplerKind { kIndependent, kStratified, kLatinHypercube, kSobol };

// Parses "independent", "stratified", "lhs" or "sobol"; throws std::invalid_argument otherwise.
SamplerKind parse_sampler_kind(const std::string& s);
const char* sampler_name(SamplerKind k);

using Sampler = std::variant<IndependentSampler, StratifiedSampler>;

// A sampler for renders of spp samples per pixel.
Sampler make_sampler(SamplerKind kind, uint64_t seed, uint32_t spp);

}  // namespace tray
