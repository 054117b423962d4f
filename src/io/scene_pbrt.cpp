#include "io/scene_pbrt.h"

#include <filesystem>

#include "io/pbrt_builder.h"
#include "io/scene_json.h"

namespace fs = std::filesystem;

namespace tray {

PbrtLoad parse_scene_pbrt(const std::string& text, const std::string& path, bool print_warnings) {
  PbrtDiagnostics diag(print_warnings);
  PbrtBuilder builder(fs::path(path).parent_path().string(), diag);
  PbrtParser parser(builder, diag);
  parser.parse_text(text, path);
  PbrtLoad out;
  out.scene = builder.finish(FileLoc{parser.intern(path), 0, 0});
  out.scene.source = path;
  diag.finish();
  out.warnings = diag.warnings();
  out.text = parser.take_all_text();  // a large scene's text is worth not copying
  return out;
}

Scene load_scene_pbrt(const std::string& path, std::string* text) {
  PbrtLoad r = parse_scene_pbrt(read_text_file(path), path);
  if (text) *text = std::move(r.text);
  return std::move(r.scene);
}

bool is_pbrt_scene(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".pbrt";
}

}  // namespace tray
