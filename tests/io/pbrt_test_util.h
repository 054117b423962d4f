// Helpers for the pbrt loader tests: scenes written to a temporary folder and loaded, and the
// message of the error a scene raises.
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "io/scene_pbrt.h"
#include "test_util.h"

namespace tray::test {

struct PbrtFixture : ::testing::Test {
  std::filesystem::path dir = temp_dir("pbrt");

  std::string path(const std::string& name) const { return (dir / name).string(); }
  void write(const std::string& name, const std::string& text) const {
    std::filesystem::create_directories((dir / name).parent_path());
    std::ofstream(dir / name, std::ios::binary) << text;
  }
  // Loads `text` as scene.pbrt in the folder, without printing warnings.
  PbrtLoad load(const std::string& text) const { return parse_scene_pbrt(text, path("scene.pbrt"), false); }
  // The InputError message of a scene that must fail (empty if it loads).
  std::string error(const std::string& text) const {
    return test::input_error_of([&] { load(text); });
  }
  // The first warning that contains `part` (empty if none).
  static std::string warning(const PbrtLoad& l, const std::string& part) {
    for (const auto& w : l.warnings)
      if (w.find(part) != std::string::npos) return w;
    return "";
  }
};

}  // namespace tray::test
