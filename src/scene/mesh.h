// A triangle mesh placed in the scene: world-space arrays, its material(s) and, when some of
// its triangles emit, the index of the one light they form together.
#pragma once
#include <cstdint>
#include <vector>

#include "geometry/surface.h"
#include "geometry/triangle.h"
#include "geometry/triangle_mesh.h"
#include "media/medium.h"

namespace tray {

struct Mesh {
  TriangleMesh geom;                     // in world space
  uint32_t material = 0;                 // for every triangle, unless face_material is set
  std::vector<uint32_t> face_material;   // empty, or a scene material per triangle
  int32_t light = -1;                    // the MeshLight of its emissive triangles, if any
  MediumInterface media{};               // the media on its two sides

  void vertices(uint32_t tri, Vec3& a, Vec3& b, Vec3& c) const {
    const uint32_t* i = &geom.indices[3 * size_t(tri)];
    a = geom.positions[i[0]];
    b = geom.positions[i[1]];
    c = geom.positions[i[2]];
  }
  uint32_t material_of(uint32_t tri) const { return face_material.empty() ? material : face_material[tri]; }

  // The surface point at barycentrics (b1, b2) of triangle tri: smooth shading normal when the
  // mesh has vertex normals, whose side then also defines the front of the geometric normal.
  SurfacePoint surface(uint32_t tri, Vec2 b) const {
    const uint32_t* i = &geom.indices[3 * size_t(tri)];
    float b0 = 1 - b.x - b.y;
    Vec3 p0 = geom.positions[i[0]], p1 = geom.positions[i[1]], p2 = geom.positions[i[2]];
    SurfacePoint s;
    s.p = p0 * b0 + p1 * b.x + p2 * b.y;
    s.ng = normalize(cross(p1 - p0, p2 - p0));
    s.ns = s.ng;
    shade(tri, b, s.ng, s.ns);
    s.uv = uv(tri, b);
    return s;
  }
  // The unit normal of triangle tri's winding (surface's ng before shade turns it).
  Vec3 winding_normal(uint32_t tri) const {
    Vec3 p0, p1, p2;
    vertices(tri, p0, p1, p2);
    return normalize(cross(p1 - p0, p2 - p0));
  }
  // With vertex normals: sets ns to the smooth shading normal at barycentrics b, and turns ng
  // to its side. Without them, leaves both as they are.
  void shade(uint32_t tri, Vec2 b, Vec3& ng, Vec3& ns) const {
    if (geom.normals.empty()) return;
    const uint32_t* i = &geom.indices[3 * size_t(tri)];
    float b0 = 1 - b.x - b.y;
    Vec3 n = geom.normals[i[0]] * b0 + geom.normals[i[1]] * b.x + geom.normals[i[2]] * b.y;
    float l = length(n);
    if (l > 0) {
      ns = n / l;
      if (dot(ns, ng) < 0) ng = -ng;
    }
  }
  // The texture coordinates at barycentrics b (b itself when the mesh has none).
  Vec2 uv(uint32_t tri, Vec2 b) const {
    if (geom.uvs.empty()) return b;
    const uint32_t* i = &geom.indices[3 * size_t(tri)];
    float b0 = 1 - b.x - b.y;
    return geom.uvs[i[0]] * b0 + geom.uvs[i[1]] * b.x + geom.uvs[i[2]] * b.y;
  }
  // dp/du of triangle tri from the texture coordinates (the barycentrics when there are none).
  Vec3 dpdu(uint32_t tri) const {
    const uint32_t* i = &geom.indices[3 * size_t(tri)];
    const Vec3 p0 = geom.positions[i[0]], p1 = geom.positions[i[1]], p2 = geom.positions[i[2]];
    if (geom.uvs.empty()) return p1 - p0;
    return triangle_dpdu(p0, p1, p2, geom.uvs[i[0]], geom.uvs[i[1]], geom.uvs[i[2]]);
  }
  Vec3 dpdv(uint32_t tri) const {
    const uint32_t* i = &geom.indices[3 * size_t(tri)];
    const Vec3 p0 = geom.positions[i[0]], p1 = geom.positions[i[1]], p2 = geom.positions[i[2]];
    if (geom.uvs.empty()) return p2 - p0;
    return triangle_dpdv(p0, p1, p2, geom.uvs[i[0]], geom.uvs[i[1]], geom.uvs[i[2]]);
  }
};

}  // namespace tray
