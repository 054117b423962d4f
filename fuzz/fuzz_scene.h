// What the two scene harnesses share: the files their seed scenes name, and the rest of tray's
// path from a parsed scene to pixels, so that values a parser lets through cannot crash the
// renderer.
#pragma once
#include <algorithm>
#include <exception>

#include "fuzz_input.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace tray::fuzz {

// Puts t.png, e.hdr, e.exr, m.ply, m.obj and l.dat (a lens) in the scratch folder, beside the scene.
inline void add_scene_files() {
  copy_seed("image/rgb.png", "t.png");
  copy_seed("image/flat.hdr", "e.hdr");
  copy_seed("image/half.exr", "e.exr");
  copy_seed("ply/le.ply", "m.ply");
  copy_seed("obj/plain.obj", "m.obj");
  copy_seed("lens/singlet.dat", "l.dat");
}

// Scene::prepare (accelerator, light sampling), then one sample of at most 4x3 pixels (or the
// scene's crop of them) with at most 4 bounces on one thread.
inline void render_a_little(Scene& scene) {
  RenderSettings& s = scene.settings;
  s.width = std::min(s.width, 4);
  s.height = std::min(s.height, 3);
  s.max_depth = std::min(s.max_depth, 4);
  try {
    scene.prepare();
  } catch (const std::exception&) {
    return;  // an accelerator this build lacks, or too many primitives: exit status 1 in tray
  }
  PixelBounds b;
  try {
    b = render_bounds(s);  // the crop, which the smaller image may have left without pixels
  } catch (const std::exception&) {
    return;
  }
  Film film(b.width(), b.height());
  film.set_window(b.x0, b.y0, s.width, s.height);
  RenderOptions opt;
  opt.threads = 1;
  opt.sample_end = 1;
  render(scene, film, opt);
}

}  // namespace tray::fuzz
