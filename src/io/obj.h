// Reads Wavefront OBJ meshes and their MTL materials, through tinyobjloader.
//
// Polygons are triangulated. OBJ indexes positions, normals and uvs separately; each distinct
// (v, vt, vn) corner becomes one vertex of the TriangleMesh. Normals (or uvs) are kept only when
// every face corner has one; otherwise they are dropped with a warning. Before tinyobjloader
// sees the file, a pass of our own checks every v/vt/vn number and every face index, because
// tinyobjloader reads a bad number as 0 and an out-of-range index without an error; so errors
// name the line: "FILE:LINE: error: what". A missing .mtl file is a warning.
#pragma once
#include <string>
#include <vector>

#include "core/vec.h"
#include "geometry/triangle_mesh.h"

namespace tray {

// One MTL material, with the parameters of the classic illumination models and of the common
// PBR extension (Pr, Pm). io/mtl_material.h turns it into a tray material.
struct ObjMaterial {
  std::string name;
  Rgb kd{0.5f};  // diffuse reflectance (Kd)
  Rgb ks{0};     // specular reflectance (Ks)
  float ns = 0;  // Phong exponent (Ns)
  Rgb ke{0};     // emitted radiance (Ke)
  int illum = 0;         // illumination model (illum)
  float ior = 1;         // index of refraction (Ni)
  float dissolve = 1;    // opacity (d, or 1 - Tr)
  Rgb tf{0};             // transmission filter (Tf)
  float roughness = 0;   // PBR roughness (Pr), in [0, 1]
  float metallic = 0;    // PBR metalness (Pm), in [0, 1]
  std::string map_kd;    // diffuse texture (map_Kd), a path relative to the MTL file's folder
  Vec2 map_kd_scale{1, 1}, map_kd_offset{0, 0};  // its -s and -o options: uv * scale + offset
  bool map_kd_linear = false;                    // its -colorspace linear option (else sRGB)
  std::string map_d;     // cut-out mask (map_d): the image's alpha, or its grey value, is the opacity
  Vec2 map_d_scale{1, 1}, map_d_offset{0, 0};    // its -s and -o options
  std::string norm;      // tangent-space normal map (norm), read as data
  Vec2 norm_scale{1, 1}, norm_offset{0, 0};      // its -s and -o options
  // bump (or map_bump): a height map in the MTL standard, but often a normal map; used when it
  // looks like one (docs/scene-format.md)
  std::string bump;
  Vec2 bump_scale{1, 1}, bump_offset{0, 0};      // its -s and -o options
  std::string map_pr;    // roughness map (map_Pr, the PBR extension), read as data: replaces Pr
  Vec2 map_pr_scale{1, 1}, map_pr_offset{0, 0};  // its -s and -o options
  std::string map_ks;    // specular map (map_Ks), decoded from sRGB: multiplies Ks
  Vec2 map_ks_scale{1, 1}, map_ks_offset{0, 0};  // its -s and -o options
  std::string map_ke;    // emission map (map_Ke), decoded from sRGB: multiplies Ke
  Vec2 map_ke_scale{1, 1}, map_ke_offset{0, 0};  // its -s and -o options
  std::string mtl_file;  // the library that defined the material
  long line = 0;         // its newmtl line there (0 when not known)
  // The other texture maps the material names (map_Ks, bump, ...), which tray does not
  // use; map_Ka is left out, as tray has no ambient term to miss.
  std::vector<std::string> unused_maps;
};

// A loaded OBJ: the triangles, with mesh.face_material indexing `materials` (-1: none).
struct ObjMesh {
  TriangleMesh mesh;
  std::vector<ObjMaterial> materials;
};

// Loads the OBJ file at `path`, reading material libraries from the OBJ's folder.
ObjMesh load_obj(const std::string& path);

}  // namespace tray
