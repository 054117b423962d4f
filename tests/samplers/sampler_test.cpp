// Samplers: exact stratification properties, determinism, and error that falls at the expected
// rate and below independent sampling at equal sample counts.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <set>

#include "samplers/sampler.h"

namespace tray {
namespace {

// The values of `dims` 2D dimensions of every sample of one pixel.
std::vector<std::vector<Vec2>> draw_2d(SamplerKind kind, uint32_t spp, int dims, uint32_t px = 3, uint32_t py = 5,
                                       uint64_t seed = 1) {
  Sampler s = make_sampler(kind, seed, spp);
  std::vector<std::vector<Vec2>> out(static_cast<size_t>(dims));
  std::visit(
      [&](auto& smp) {
        for (uint32_t i = 0; i < spp; ++i) {
          smp.start_pixel_sample(px, py, i);
          for (int d = 0; d < dims; ++d) out[size_t(d)].push_back(smp.get_2d());
        }
      },
      s);
  return out;
}

TEST(Sampler, StratifiedHasOneSamplePerStratum) {
  for (uint32_t spp : {16u, 12u, 7u}) {
    uint32_t ky = uint32_t(std::sqrt(double(spp)));
    while (spp % ky) --ky;
    uint32_t kx = spp / ky;
    auto pts = draw_2d(SamplerKind::kStratified, spp, 5);
    for (auto& dim : pts) {
      std::set<uint32_t> strata;
      for (Vec2 p : dim) {
        ASSERT_GE(p.x, 0.0f);
        ASSERT_LT(p.x, 1.0f);
        strata.insert(uint32_t(p.y * float(ky)) * kx + uint32_t(p.x * float(kx)));
      }
      EXPECT_EQ(strata.size(), spp) << "spp " << spp;
    }
  }
}

TEST(Sampler, LatinHypercubeHasOneSamplePerRowInEveryDimension) {
  for (uint32_t spp : {16u, 13u}) {
    auto pts = draw_2d(SamplerKind::kLatinHypercube, spp, 4);
    for (auto& dim : pts) {
      std::set<uint32_t> xs, ys;
      for (Vec2 p : dim) {
        xs.insert(uint32_t(p.x * float(spp)));
        ys.insert(uint32_t(p.y * float(spp)));
      }
      EXPECT_EQ(xs.size(), spp);
      EXPECT_EQ(ys.size(), spp);
    }
    // 1D dimensions too.
    Sampler s = make_sampler(SamplerKind::kLatinHypercube, 4, spp);
    std::set<uint32_t> rows;
    std::visit(
        [&](auto& smp) {
          for (uint32_t i = 0; i < spp; ++i) {
            smp.start_pixel_sample(0, 0, i);
            smp.get_2d();
            rows.insert(uint32_t(smp.get_1d() * float(spp)));
          }
        },
        s);
    EXPECT_EQ(rows.size(), spp);
  }
}

TEST(Sampler, SobolPairsAreZeroTwoNets) {
  const uint32_t n = 64;
  auto pts = draw_2d(SamplerKind::kSobol, n, 6);
  for (auto& dim : pts)
    for (uint32_t bx = 1; bx <= n; bx *= 2) {
      uint32_t by = n / bx;
      std::set<uint32_t> cells;
      for (Vec2 p : dim) cells.insert(uint32_t(p.y * float(by)) * bx + uint32_t(p.x * float(bx)));
      EXPECT_EQ(cells.size(), n) << "elementary intervals " << bx << "x" << by;
    }
}

TEST(Sampler, ValuesArePureFunctionsOfSeedPixelIndexAndDimension) {
  for (SamplerKind k : {SamplerKind::kIndependent, SamplerKind::kStratified, SamplerKind::kLatinHypercube, SamplerKind::kSobol}) {
    auto a = draw_2d(k, 16, 3), b = draw_2d(k, 16, 3), other_pixel = draw_2d(k, 16, 3, 4, 5), other_seed = draw_2d(k, 16, 3, 3, 5, 2);
    EXPECT_EQ(a[2][7].x, b[2][7].x) << sampler_name(k);
    EXPECT_NE(a[2][7].x, other_pixel[2][7].x) << sampler_name(k);
    EXPECT_NE(a[2][7].x, other_seed[2][7].x) << sampler_name(k);
    // Dimensions are decorrelated: the same sample's dimensions differ.
    EXPECT_NE(a[0][5].x, a[1][5].x) << sampler_name(k);
  }
}

TEST(Sampler, BatchedDimensionsEqualOneByOneDraws) {
  // get_dims, mixed with single get_1d / get_2d draws, gives the bits of the scalar get_1d /
  // get_2d called in turn, for the SIMD code (blocks of sixteen dimensions) and the scalar code,
  // with spp of one (no shuffle), below and above 256 (one and four tables), and dimensions
  // well past the cached ones.
  std::vector<uint8_t> widths;
  for (int d = 0; d < 90; ++d) widths.push_back(uint8_t(d % 3 == 1 ? 1 : 2));
  for (SamplerKind k : {SamplerKind::kIndependent, SamplerKind::kStratified, SamplerKind::kLatinHypercube, SamplerKind::kSobol})
    for (uint32_t spp : {1u, 16u, 100u, 300u, 70000u})
      for (bool simd : {true, false}) {
        Sampler one = make_sampler(k, 9, spp), batch = make_sampler(k, 9, spp);
        std::visit(
            [&](auto& a) {
              auto& b = std::get<std::decay_t<decltype(a)>>(batch);
              a.use_simd(false);
              b.use_simd(simd);
              for (uint32_t i : {0u, 1u, spp / 2, spp - 1}) {
                for (uint32_t px : {2u, 3u}) {
                  a.start_pixel_sample(px, 7, i);
                  b.start_pixel_sample(px, 7, i);
                  std::vector<float> expected, got(200);
                  for (uint8_t w : widths) {
                    if (w == 1) {
                      expected.push_back(a.get_1d());
                    } else {
                      Vec2 v = a.get_2d();
                      expected.push_back(v.x);
                      expected.push_back(v.y);
                    }
                  }
                  // In uneven pieces, as a path draws them vertex by vertex, every third piece
                  // one dimension at a time, as the camera draws its own.
                  float* out = got.data();
                  for (size_t at = 0, piece = 1, turn = 0; at < widths.size(); at += piece, piece = piece % 11 + 2, ++turn) {
                    size_t n = std::min(piece, widths.size() - at);
                    if (turn % 3 == 2) {
                      for (size_t d = at; d < at + n; ++d)
                        if (widths[d] == 1) {
                          *out++ = b.get_1d();
                        } else {
                          Vec2 v = b.get_2d();
                          *out++ = v.x;
                          *out++ = v.y;
                        }
                      continue;
                    }
                    // Each array with just the slack get_dims asks for, so that a copy past it
                    // shows under AddressSanitizer.
                    std::vector<float> first(n + StratifiedSampler::kDimsSlack), second(n + StratifiedSampler::kDimsSlack);
                    b.get_dims(widths.data() + at, int(n), first.data(), second.data());
                    for (size_t d = at; d < at + n; ++d) {
                      *out++ = first[d - at];
                      if (widths[d] == 2) *out++ = second[d - at];
                    }
                  }
                  got.resize(expected.size());
                  for (size_t d = 0; d < expected.size(); ++d)
                    ASSERT_EQ(std::bit_cast<uint32_t>(got[d]), std::bit_cast<uint32_t>(expected[d]))
                        << sampler_name(k) << " spp " << spp << " simd " << simd << " sample " << i << " number " << d;
                }
              }
            },
            one);
      }
}

// RMSE of estimating the integral of f over [0,1]^(2*dims) with n samples, over many pixels
// (independent replicates of the estimator).
template <typename F>
double rmse(SamplerKind kind, uint32_t n, int dims, F&& f, double truth, int replicates = 400) {
  Sampler s = make_sampler(kind, 77, n);
  double se = 0;
  std::visit(
      [&](auto& smp) {
        for (int r = 0; r < replicates; ++r) {
          double sum = 0;
          for (uint32_t i = 0; i < n; ++i) {
            smp.start_pixel_sample(uint32_t(r), 1, i);
            Vec2 u[2];
            for (int d = 0; d < dims; ++d) u[d] = smp.get_2d();
            sum += f(u);
          }
          double e = sum / n - truth;
          se += e * e;
        }
      },
      s);
  return std::sqrt(se / replicates);
}

// Least-squares slope of log(rmse) against log(n).
template <typename F>
double slope(SamplerKind kind, int dims, F&& f, double truth, double* at64 = nullptr) {
  std::vector<double> lx, ly;
  for (uint32_t n : {16u, 64u, 256u, 1024u}) {
    double e = rmse(kind, n, dims, f, truth, n >= 1024 ? 150 : 400);
    if (n == 64 && at64) *at64 = e;
    lx.push_back(std::log(double(n)));
    ly.push_back(std::log(e));
  }
  double mx = 0, my = 0;
  for (size_t i = 0; i < lx.size(); ++i) mx += lx[i], my += ly[i];
  mx /= double(lx.size()), my /= double(ly.size());
  double num = 0, den = 0;
  for (size_t i = 0; i < lx.size(); ++i) num += (lx[i] - mx) * (ly[i] - my), den += (lx[i] - mx) * (lx[i] - mx);
  return num / den;
}

TEST(Sampler, ErrorFallsAtTheExpectedRates) {
  // Smooth: f = x * y (integral 1/4). Discontinuous: the disc x^2 + y^2 < 0.8 (integral 0.2 pi).
  auto smooth = [](const Vec2* u) { return double(u[0].x) * u[0].y; };
  auto disc = [](const Vec2* u) { return double(u[0].x * u[0].x + u[0].y * u[0].y < 0.8f); };
  // 4D, pixel and lens jointly: a smooth function coupling two dimension pairs.
  auto coupled = [](const Vec2* u) { return std::cos(double(u[0].x + u[1].y)) * (u[0].y + u[1].x); };
  double truth4 = [] {
    // integral of cos(a + d) (b + c) over [0,1]^4 = (integral of cos(a+d)) * 1
    double s = 2 * std::cos(1.0) - std::cos(2.0) - 1;  // integral over [0,1]^2 of cos(a + d)
    return s;
  }();
  double ind_smooth, ind_disc, ind_4d;
  double s_ind = slope(SamplerKind::kIndependent, 1, smooth, 0.25, &ind_smooth);
  slope(SamplerKind::kIndependent, 1, disc, 0.2 * M_PI, &ind_disc);
  slope(SamplerKind::kIndependent, 2, coupled, truth4, &ind_4d);
  EXPECT_NEAR(s_ind, -0.5, 0.12) << "independent sampling converges as n^-1/2";
  for (SamplerKind k : {SamplerKind::kStratified, SamplerKind::kSobol}) {
    double e_smooth, e_disc, e_4d;
    double s_smooth = slope(k, 1, smooth, 0.25, &e_smooth);
    double s_disc = slope(k, 1, disc, 0.2 * M_PI, &e_disc);
    slope(k, 2, coupled, truth4, &e_4d);
    // Jittered and (0,2) sampling: n^-1 for smooth 2D functions, n^-3/4 for 2D discontinuities.
    EXPECT_LT(s_smooth, -0.85) << sampler_name(k);
    EXPECT_LT(s_disc, -0.62) << sampler_name(k);
    EXPECT_LT(e_smooth, ind_smooth) << sampler_name(k);
    EXPECT_LT(e_disc, ind_disc) << sampler_name(k);
    EXPECT_LT(e_4d, ind_4d) << sampler_name(k);
  }
  double l_smooth, l_disc, l_4d;
  slope(SamplerKind::kLatinHypercube, 1, smooth, 0.25, &l_smooth);
  slope(SamplerKind::kLatinHypercube, 1, disc, 0.2 * M_PI, &l_disc);
  slope(SamplerKind::kLatinHypercube, 2, coupled, truth4, &l_4d);
  EXPECT_LT(l_smooth, ind_smooth);
  EXPECT_LT(l_disc, ind_disc);
  EXPECT_LT(l_4d, ind_4d);
}

}  // namespace
}  // namespace tray
