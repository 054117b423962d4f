// The MTL illumination models and PBR parameters as tray materials (io/mtl_material.h).
#include "io/mtl_material.h"

#include <gtest/gtest.h>

#include <cmath>

#include "textures/texture.h"

namespace tray {
namespace {

ObjMaterial mtl(int illum, Rgb kd, Rgb ks = Rgb(0.0f), float ns = 0) {
  ObjMaterial m;
  m.name = std::string(1, 'm');  // not a literal: GCC 12 warns falsely (-Wrestrict) on assigning one here
  m.illum = illum;
  m.kd = kd;
  m.ks = ks;
  m.ns = ns;
  return m;
}

template <typename B>
const B& brdf(const Material& m, int i) {
  const B* b = std::get_if<B>(&m.component(i).brdf);
  EXPECT_NE(b, nullptr) << "component " << i << " is not the expected model";
  static const B fallback{};
  return b ? *b : fallback;
}

// The largest channel of sum_i w_i a_i, with a_i each model's normal-incidence albedo.
float peak_albedo(const Material& m) {
  Rgb a = m.albedo_estimate();
  return std::max({a.r, a.g, a.b});
}

// map_Ks: the Phong lobe's or the mirror's weight carries Ks and the texture sets its colour;
// a texture of 1 everywhere reflects as Ks alone does. Rough mirrors keep Ks (a note).
TEST(MtlMaterial, SpecularMapsColourTheHighlightOrTheMirror) {
  const std::vector<Texture> white = {ConstantTexture{Rgb(1.0f)}};
  const Vec3 wo = normalize(Vec3(0.2f, 0.1f, 1)), wi = normalize(Vec3(-0.25f, -0.1f, 1));
  MtlMaterial plain = mtl_material(mtl(2, Rgb(0.5f), Rgb(0.3f, 0.2f, 0.1f), 40));
  MtlMaterial mapped = mtl_material(mtl(2, Rgb(0.5f), Rgb(0.3f, 0.2f, 0.1f), 40), false, false, true);
  ASSERT_EQ(mapped.specular, 1);
  EXPECT_EQ(mapped.specular_param, TextureBinding::kSpecular);
  EXPECT_EQ(brdf<Phong>(mapped.material, 1).specular, Rgb(1.0f));
  mapped.material.bind({uint8_t(mapped.specular), mapped.specular_param, 0});
  const Rgb a = plain.material.eval(wo, wi), b = mapped.material.at(Vec2(0.5f, 0.5f), white).eval(wo, wi);
  EXPECT_NEAR(a.r, b.r, 1e-5f * a.r);
  EXPECT_NEAR(a.b, b.b, 1e-5f * a.b);
  MtlMaterial mirror = mtl_material(mtl(3, Rgb(0.2f), Rgb(0.7f)), false, false, true);
  ASSERT_GE(mirror.specular, 0);
  EXPECT_EQ(mirror.specular_param, TextureBinding::kReflectance);
  EXPECT_EQ(brdf<Mirror>(mirror.material, mirror.specular).reflectance, Rgb(1.0f));
  EXPECT_EQ(mirror.material.component(mirror.specular).weight, Rgb(0.7f));
  ObjMaterial rough = mtl(3, Rgb(0.2f), Rgb(0.7f));
  rough.roughness = 0.3f;
  MtlMaterial r = mtl_material(rough, false, false, true);
  EXPECT_EQ(r.specular, -1);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.back().find("map_Ks does not apply to rough mirrors"), std::string::npos);
  EXPECT_EQ(mtl_material(mtl(1, Rgb(0.5f)), false, false, true).specular, -1);
}

TEST(MtlMaterial, DiffuseOnlyIsTheLambertianOfKd) {
  for (int illum : {0, 1, 2}) {
    MtlMaterial r = mtl_material(mtl(illum, Rgb(0.6f, 0.5f, 0.4f)));
    ASSERT_EQ(r.material.size(), 1);
    EXPECT_EQ(brdf<Lambertian>(r.material, 0).albedo, Rgb(0.6f, 0.5f, 0.4f));
    EXPECT_EQ(r.material.component(0).weight, Rgb(1.0f));
    EXPECT_EQ(r.diffuse, 0);
    EXPECT_TRUE(r.notes.empty());
  }
}

TEST(MtlMaterial, HighlightsAreANormalisedPhongLobe) {
  MtlMaterial r = mtl_material(mtl(2, Rgb(0.5f), Rgb(0.3f, 0.2f, 0.1f), 40));
  ASSERT_EQ(r.material.size(), 2);
  EXPECT_EQ(r.diffuse, 0);
  EXPECT_EQ(r.material.component(0).weight, Rgb(0.5f));
  EXPECT_EQ(brdf<Lambertian>(r.material, 0).albedo, Rgb(1.0f));
  const Phong& p = brdf<Phong>(r.material, 1);
  EXPECT_EQ(p.specular, Rgb(0.3f, 0.2f, 0.1f));
  EXPECT_EQ(p.exponent, 40.0f);
  EXPECT_TRUE(r.notes.empty());
  // illum 1 has no highlight: Ks is not used, and that is the model, not a loss.
  MtlMaterial flat = mtl_material(mtl(1, Rgb(0.5f), Rgb(0.3f), 40));
  EXPECT_EQ(flat.material.size(), 1);
  EXPECT_TRUE(flat.notes.empty());
}

TEST(MtlMaterial, KdPlusKsAboveOneIsScaledToConserveEnergy) {
  // McGuire's glossy Cornell box: Kd 0.486 0.631 0.663, Ks 0.9, Ns 40.
  MtlMaterial r = mtl_material(mtl(2, Rgb(0.486f, 0.631f, 0.663f), Rgb(0.9f), 40));
  ASSERT_EQ(r.material.size(), 2);
  EXPECT_NEAR(peak_albedo(r.material), 1.0f, 1e-5f);
  // The ratio of diffuse to specular is kept.
  float s = 1 / (0.663f + 0.9f);
  EXPECT_NEAR(r.material.component(0).weight.b, 0.663f * s, 1e-6f);
  EXPECT_NEAR(r.material.component(1).weight.b * brdf<Phong>(r.material, 1).specular.b, 0.9f * s, 1e-6f);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("scaled"), std::string::npos) << r.notes[0];
}

TEST(MtlMaterial, RefractionModelsAreGlassOfIndexNi) {
  for (int illum : {4, 6, 7, 9}) {
    ObjMaterial m = mtl(illum, Rgb(0.0f), Rgb(1.0f), 10);
    m.ior = 1.33f;
    MtlMaterial r = mtl_material(m);
    ASSERT_EQ(r.material.size(), 1);
    EXPECT_EQ(brdf<Dielectric>(r.material, 0).eta, 1.33f);
    EXPECT_TRUE(r.material.is_delta());
    EXPECT_TRUE(r.notes.empty());
  }
  ObjMaterial rough = mtl(7, Rgb(0.0f), Rgb(1.0f));
  rough.ior = 1.5f;
  rough.roughness = 0.16f;
  MtlMaterial r = mtl_material(rough);
  const RoughDielectric& d = brdf<RoughDielectric>(r.material, 0);
  EXPECT_EQ(d.eta, 1.5f);
  EXPECT_FLOAT_EQ(d.distribution.alpha_x, 0.4f);
  // Ni 1 (tinyobjloader's value when the file has none) would make the glass vanish.
  ObjMaterial no_ni = mtl(7, Rgb(0.0f), Rgb(1.0f));
  MtlMaterial g = mtl_material(no_ni);
  EXPECT_EQ(brdf<Dielectric>(g.material, 0).eta, 1.5f);
  EXPECT_EQ(g.notes.size(), 1u);
  ObjMaterial dense = mtl(7, Rgb(0.0f), Rgb(1.0f));
  dense.ior = 1e30f;
  MtlMaterial d10 = mtl_material(dense);
  EXPECT_EQ(brdf<Dielectric>(d10.material, 0).eta, 10.0f);
  EXPECT_EQ(d10.notes.size(), 1u);
}

TEST(MtlMaterial, ReflectionModelsAreAMirrorOrARoughConductor) {
  MtlMaterial r = mtl_material(mtl(3, Rgb(0.2f), Rgb(0.7f)));
  ASSERT_EQ(r.material.size(), 2);
  EXPECT_EQ(brdf<Mirror>(r.material, 1).reflectance, Rgb(0.7f));
  EXPECT_FALSE(r.material.is_delta());  // the Kd lobe still takes light samples
  ObjMaterial rough = mtl(5, Rgb(0.0f), Rgb(0.8f, 0.6f, 0.4f));
  rough.roughness = 0.25f;
  MtlMaterial c = mtl_material(rough);
  ASSERT_EQ(c.material.size(), 1);
  const Conductor& k = brdf<Conductor>(c.material, 0);
  EXPECT_FLOAT_EQ(k.distribution.alpha_x, 0.5f);
  // Its Fresnel reflectance at normal incidence is Ks.
  Rgb f0 = fresnel_conductor(1.0f, k.eta, k.k);
  EXPECT_NEAR(f0.r, 0.8f, 1e-4f);
  EXPECT_NEAR(f0.g, 0.6f, 1e-4f);
  EXPECT_NEAR(f0.b, 0.4f, 1e-4f);
}

TEST(MtlMaterial, MetalnessBlendsInAConductorOfTheBaseColour) {
  // A pure metal whose colour is Kd (Ks black), as PBR exporters write.
  ObjMaterial metal = mtl(2, Rgb(0.9f, 0.6f, 0.3f));
  metal.metallic = 1;
  metal.roughness = 0.09f;
  MtlMaterial r = mtl_material(metal);
  ASSERT_EQ(r.material.size(), 1);
  const Conductor& k = brdf<Conductor>(r.material, 0);
  EXPECT_FLOAT_EQ(k.distribution.alpha_x, 0.3f);
  EXPECT_NEAR(fresnel_conductor(1.0f, k.eta, k.k).g, 0.6f, 1e-4f);
  EXPECT_EQ(r.diffuse, -1);
  EXPECT_TRUE(r.notes.empty());
  // Half metal: the dielectric part and the conductor, each with weight one half.
  metal.metallic = 0.5f;
  MtlMaterial half = mtl_material(metal);
  ASSERT_EQ(half.material.size(), 2);
  EXPECT_EQ(half.material.component(0).weight, Rgb(0.9f, 0.6f, 0.3f) * 0.5f);
  EXPECT_EQ(half.material.component(1).weight, Rgb(0.5f));
  EXPECT_LE(peak_albedo(half.material), 1.0f);
}

TEST(MtlMaterial, WhatCannotBeCarriedOverIsANote) {
  // A partial d is a cut-out (no note); d 0 without map_d is taken as opaque, with a note.
  ObjMaterial m = mtl(2, Rgb(0.5f));
  m.dissolve = 0.5f;
  MtlMaterial half = mtl_material(m);
  EXPECT_TRUE(half.notes.empty());
  EXPECT_EQ(half.material.alpha(), 0.5f);
  m.dissolve = 0;
  MtlMaterial zero = mtl_material(m);
  EXPECT_EQ(zero.notes.size(), 1u);
  EXPECT_FALSE(zero.material.has_alpha());
  ObjMaterial no_ns = mtl(2, Rgb(0.5f), Rgb(0.5f), 0);
  MtlMaterial r = mtl_material(no_ns);
  EXPECT_EQ(r.material.size(), 1);
  EXPECT_EQ(r.notes.size(), 1u);
  ObjMaterial tinted = mtl(7, Rgb(0.0f), Rgb(1.0f));
  tinted.ior = 1.5f;
  tinted.tf = Rgb(0.5f, 1, 1);
  // Tf tints the glass's refractions (no note); a black Tf leaves it clear.
  MtlMaterial t = mtl_material(tinted);
  EXPECT_TRUE(t.notes.empty());
  EXPECT_EQ(std::get<Dielectric>(t.material.component(0).brdf).transmittance, Rgb(0.5f, 1, 1));
  tinted.roughness = 0.2f;
  EXPECT_EQ(std::get<RoughDielectric>(mtl_material(tinted).material.component(0).brdf).transmittance, Rgb(0.5f, 1, 1));
  tinted.roughness = 0;
  tinted.tf = Rgb(0.0f);
  EXPECT_EQ(std::get<Dielectric>(mtl_material(tinted).material.component(0).brdf).transmittance, Rgb(1.0f));
  ObjMaterial cutout = mtl(2, Rgb(0.5f));
  cutout.unused_maps = {"map_Ks", "bump"};
  MtlMaterial c = mtl_material(cutout);
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_NE(c.notes[0].find("map_Ks, bump are not supported"), std::string::npos) << c.notes[0];
}

TEST(MtlMaterial, ATexturedDiffuseKeepsKdInItsWeight) {
  MtlMaterial r = mtl_material(mtl(1, Rgb(0.8f, 0.7f, 0.6f)), true);
  ASSERT_EQ(r.diffuse, 0);
  EXPECT_EQ(r.material.component(0).weight, Rgb(0.8f, 0.7f, 0.6f));
  EXPECT_EQ(brdf<Lambertian>(r.material, 0).albedo, Rgb(1.0f));
}

}  // namespace
}  // namespace tray
