// Reading BRDF models from JSON material descriptions (docs/scene-format.md, "materials").
#pragma once
#include <functional>
#include <string>

#include "io/json_reader.h"
#include "materials/brdf.h"

namespace tray {

// The BRDF of a material or mix component of the given type, reading its fields from `o`.
// Throws InputError (with o's path) for an unknown type or a bad field. `resolve` turns a file
// named in the material (a measured BRDF's) into a path.
using ResolvePath = std::function<std::string(const std::string&)>;
Brdf read_brdf(JsonObject& o, const std::string& type, const ResolvePath& resolve = {});

}  // namespace tray
