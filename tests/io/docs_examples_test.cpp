// Every JSON example in the user documentation (docs/scene-format.md, docs/materials.md,
// docs/rendering.md) is a scene, a material, a shape, a camera or render settings that tray accepts: whole scenes are loaded as they are,
// the others within a small scene; the files they name are made beside them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "io/image_io.h"
#include "io/nanovdb_test_util.h"
#include "io/scene_json.h"
#include "io/tensor_writer.h"
#include "materials/measured_test_util.h"
#include "test_util.h"

namespace tray {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The ```json blocks of a Markdown file.
std::vector<std::string> json_blocks(const std::string& md) {
  std::vector<std::string> blocks;
  std::istringstream in(md);
  std::string line, block;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside && line.rfind("```json", 0) == 0) {
      inside = true;
      block.clear();
    } else if (inside && line.rfind("```", 0) == 0) {
      inside = false;
      blocks.push_back(block);
    } else if (inside) {
      block += line + "\n";
    }
  }
  return blocks;
}

// The JSON values of a block: one document, several objects one after another, or lines of
// "key": value members (each becomes an object of one member).
std::vector<json> values_of(const std::string& block) {
  std::vector<json> out;
  size_t start = block.find_first_not_of(" \n");
  if (start != std::string::npos && block[start] == '"') {
    std::istringstream in(block);
    std::string line;
    while (std::getline(in, line))
      if (line.find_first_not_of(' ') != std::string::npos) out.push_back(json::parse("{" + line + "}"));
    return out;
  }
  int depth = 0;
  size_t begin = 0;
  bool in_string = false;
  for (size_t i = 0; i < block.size(); ++i) {
    char c = block[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{') {
      if (depth++ == 0) begin = i;
    } else if (c == '}' && --depth == 0) {
      out.push_back(json::parse(block.substr(begin, i - begin + 1)));
    }
  }
  return out;
}

// Makes every "file" the value names, in dir: meshes of one triangle, NanoVDB grids, measured
// BRDFs, 2x2 images.
void make_files(const json& j, const fs::path& dir) {
  if (j.is_object() || j.is_array())
    for (const auto& [key, v] : j.items()) {
      if (key == "lens" && v.is_string()) {  // the lens file of the realistic camera's example
        fs::path p = dir / v.get<std::string>();
        fs::create_directories(p.parent_path());
        std::ofstream(p) << "# radius thickness index diameter\n0 2 0 10\n50 5 1.5 20\n-50 0 1 20\n";
      } else if (key == "file" && v.is_string()) {
        fs::path p = dir / v.get<std::string>();
        fs::create_directories(p.parent_path());
        std::string ext = p.extension().string();
        if (ext == ".ply")
          std::ofstream(p) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                              "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
        else if (ext == ".obj")
          std::ofstream(p) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        else if (ext == ".nvdb")
          test::write_nanovdb(p, test::make_nanovdb_grid("density", false));
        else if (ext == ".bsdf")
          tensor_test::write(p.string(), measured_test::Ggx{}.file());
        else
          write_image(p.string(), Image{2, 2, std::vector<float>(12, 0.5f)});
      } else {
        make_files(v, dir);
      }
    }
}

const char* kBase = R"({
  "render": {"resolution": [4, 3], "spp": 1},
  "camera": {"fov": 40, "look_at": {"eye": [0, 1, 4], "target": [0, 0, 0]}},
  "materials": [{"name": "base", "type": "lambertian"}],
  "shapes": [{"type": "quad", "corner": [-1, 0, 1], "edge_u": [2, 0, 0], "edge_v": [0, 0, -2], "material": "base"}],
  "lights": [{"type": "infinite", "radiance": 1}]
})";

TEST(DocsExamples, EveryJsonExampleIsAccepted) {
  auto dir = test::temp_dir("docs-examples");
  int scenes = 0, materials = 0, cameras = 0, shapes = 0, settings = 0, objects = 0, media = 0;
  auto is_shape = [](const json& v) {
    const std::string type = v.value("type", "");
    return type == "sphere" || type == "disc" || type == "quad" || type == "triangle" || type == "mesh" || type == "curves";
  };
  for (const char* doc : {"docs/scene-format.md", "docs/materials.md", "docs/rendering.md"}) {
    const auto blocks = json_blocks(read(fs::path(TRAY_SOURCE_DIR) / doc));
    ASSERT_FALSE(blocks.empty()) << doc;
    for (const std::string& block : blocks) {
      std::vector<json> values;
      try {
        values = values_of(block);
      } catch (const json::exception& e) {
        ADD_FAILURE() << doc << ": not JSON: " << e.what() << "\n" << block;
        continue;
      }
      EXPECT_FALSE(values.empty()) << doc << "\n" << block;
      for (const json& v : values) {
        json scene;
        if (v.contains("camera") && v.contains("shapes")) {
          scene = v;
          ++scenes;
        } else if (v.contains("objects")) {
          // Objects and their instances: the objects' shapes take the base material.
          scene = json::parse(kBase);
          scene["objects"] = v["objects"];
          for (auto& o : scene["objects"])
            for (auto& sh : o["shapes"])
              if (sh.contains("material")) sh["material"] = "base";
          for (const auto& sh : v["shapes"]) scene["shapes"].push_back(sh);
          ++objects;
        } else if (is_shape(v)) {
          scene = json::parse(kBase);
          scene["shapes"].push_back(v);
          if (v.contains("material")) scene["shapes"].back()["material"] = "base";  // the example's own is not defined here
          ++shapes;
        } else if (v.contains("render")) {
          scene = json::parse(kBase);
          for (const auto& [key, value] : v["render"].items()) scene["render"][key] = value;
          ++settings;
        } else if (v.contains("camera")) {
          scene = json::parse(kBase);
          scene["camera"] = v["camera"];
          ++cameras;
        } else if ((v.contains("grid") || v.contains("sigma_s") || v.contains("sigma_a")) && v.value("type", "") != "hair") {
          // A medium: the camera's (a fibre's absorption is a material's).
          scene = json::parse(kBase);
          scene["media"] = json::array({v});
          scene["camera"]["medium"] = v.value("name", "");
          ++media;
        } else {
          scene = json::parse(kBase);
          scene["materials"].push_back(v);
          scene["shapes"][0]["material"] = v.value("name", "");
          ++materials;
        }
        make_files(scene, dir);
        const std::string file = (dir / "example.json").string();
        try {
          Scene s = parse_scene_json(scene.dump(), file);
          s.prepare();
          if (v.contains("render") && v["render"].contains("filter")) {  // what the example names is what is set
            const json& f = v["render"]["filter"];
            EXPECT_EQ(filter_name(s.settings.filter.kind), f.is_string() ? f.get<std::string>() : f["type"].get<std::string>());
          }
        } catch (const InputError& e) {
          ADD_FAILURE() << doc << ": " << e.what() << "\n" << v.dump();
        }
      }
    }
  }
  EXPECT_GE(scenes, 1);
  EXPECT_GE(materials, 10);
  EXPECT_GE(cameras, 2);
  EXPECT_GE(shapes, 1);
  EXPECT_GE(settings, 3);
  EXPECT_GE(objects, 1);
  EXPECT_GE(media, 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tray
