// A mesh file given to `tray render` on its own (`tray render bunny.ply`): the mesh in a default
// scene made to look at it. docs/scene-format.md ("Meshes on their own") describes the scene.
#pragma once
#include <string>

#include "scene/scene.h"

namespace tray {

// Whether the path names a mesh file (.obj, .ply, .ply.gz) rather than a scene.
bool is_mesh_file(const std::string& path);

// The scene: the mesh (with the OBJ's own materials when it has an MTL library, else a grey
// diffuse one) on a floor under its lowest point, a sky and a sun, and a camera that frames its
// bounding sphere from the front right, above. `up` names the mesh's axis that points up: "y"
// (the default), "z", "x", "-y", "-z" or "-x"; the mesh is turned so that it points to +y.
// `text` receives the JSON scene it was made from (the scene's identity for checkpoints), its
// camera included.
Scene mesh_preview_scene(const std::string& path, std::string* text = nullptr, const std::string& up = "y");

}  // namespace tray
