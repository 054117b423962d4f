// Loads tray's JSON scene format (docs/scene-format.md) into a Scene.
#pragma once
#include <string>

#include "scene/scene.h"

namespace tray {

// Reads and validates the scene file at `path`. Throws InputError naming the file and the JSON
// path of the first problem. The scene is not yet prepared (see Scene::prepare).
Scene load_scene_json(const std::string& path);

// The same from text already in memory; `file` names it in errors.
Scene parse_scene_json(const std::string& text, const std::string& file);

// Reads a whole file with a size limit; throws InputError when it is missing or too large. With
// max_line, a line longer than that (in bytes, without its end) is an InputError
// "FILE:LINE: error: ..." found as the file is read, before the rest of it.
std::string read_text_file(const std::string& path, size_t max_bytes = size_t(1) << 30, size_t max_line = 0);

}  // namespace tray
