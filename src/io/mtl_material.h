// The materials of OBJ files: how an MTL material (Kd, Ks, Ns, illum, Ni, Pr, Pm) becomes a
// tray material, a linear combination of BRDFs. docs/scene-format.md gives the table:
//
//   illum 4, 6, 7, 9 (refraction)   glass of index Ni (1.5 when Ni is 1 or less); rough glass
//                                   (RoughDielectric) of roughness Pr when Pr > 0
//   illum 3, 5, 8 (mirror)          Kd Lambertian + a Ks mirror, or with Pr > 0 a rough
//                                   conductor of normal-incidence reflectance Ks
//   illum 0, 1                      Kd Lambertian (these models have no highlight)
//   any other illum                 Kd Lambertian + Ks normalised Phong of exponent Ns
//   Pm > 0 (metalness)              that material with weight 1 - Pm, plus with weight Pm a
//                                   rough conductor of reflectance Ks (Kd when Ks is black) and
//                                   roughness Pr
//   map_Ks                          the colour of the Phong lobe or the smooth mirror at
//                                   every hit, times Ks (which the lobe's weight carries)
//   map_Pr                          the roughness of the rough lobes above at every hit, in
//                                   place of Pr (which then only decides that they exist: a
//                                   map without Pr > 0 counts as Pr 0.5)
//   d (or 1 - Tr) in (0, 1), map_d  the opacity of a cut-out (Material::set_alpha), except
//                                   for glass; an emitter sends light where it is opaque;
//                                   d 0 without map_d is taken as opaque (a note), as the
//                                   exporters that write it mean
//
// Roughness follows tray's convention (alpha = sqrt(roughness), as pbrt-v4's remapped
// roughness). Where Kd + Ks exceeds 1 in a channel (common in MTL files), both are scaled by
// the same factor so that the material reflects at most the light it receives; that is a note.
#pragma once
#include <string>
#include <vector>

#include "io/obj.h"
#include "materials/material.h"

namespace tray {

struct MtlMaterial {
  Material material;
  // The component whose Lambertian albedo a map_Kd texture sets (its weight carries Kd, which
  // the texture multiplies), or -1 when the material has none.
  int diffuse = -1;
  // The component whose colour a map_Ks texture sets (its weight carries Ks), and which
  // colour: Phong's specular or the mirror's reflectance; -1 when there is none.
  int specular = -1;
  TextureBinding::Param specular_param = TextureBinding::kSpecular;
  // The components whose microfacet roughness a map_Pr texture sets.
  std::vector<int> rough;
  // Whether a map_d mask may cut the material out: not for glass (transparent by its BRDF)
  // and not for emitters. A partial d has already set the material's alpha.
  bool cut_out = false;
  // What could not be carried over, one sentence each, for warnings.
  std::vector<std::string> notes;
};

// `textured` says that map_Kd will be bound to the diffuse component.
// `roughness_map`: the material's map_Pr texture will be bound to the components in `rough`.
// `specular_map`: its map_Ks texture will be bound to `specular`.
MtlMaterial mtl_material(const ObjMaterial& m, bool textured = false, bool roughness_map = false, bool specular_map = false);

}  // namespace tray
