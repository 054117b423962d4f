// tray: a physically based Monte Carlo path tracer. The path of a ray, from here to the film:
// main -> run_render (app/render_command.cpp) -> load_scene_json (io/scene_json.cpp)
// -> render (render/renderer.cpp: tiles, one generator per pixel sample) -> Camera::generate_ray
// -> path_li (integrators/path.cpp) -> Scene::intersect (accel/) -> Film::add_sample
// -> write_image (io/image_io.cpp).
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cstdlib>

#include "render/distributed.h"
#include "compare_command.h"
#include "converge_command.h"
#include "convert_command.h"
#include "info_command.h"
#include "render_command.h"

static int run(int argc, char** argv, const tray::Distributed& dist);

int main(int argc, char** argv) {
  // Under mpirun every rank runs this program; rank 0 alone talks to the user.
  bool under_mpi = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  tray::Distributed dist = under_mpi ? tray::distributed_init(&argc, &argv) : tray::Distributed{};
  int status = run(argc, argv, dist);
  if (under_mpi) tray::distributed_finalize();
  return status;
}

static int run(int argc, char** argv, const tray::Distributed& dist) {
  CLI::App app{"tray: a physically based Monte Carlo path tracer"};
  app.set_version_flag("--version", std::string("tray ") + TRAY_VERSION);
  app.require_subcommand(1);

  tray::RenderArgs ra;
  auto* render = app.add_subcommand("render", "Render a scene file to one or more images");
  render->add_option("scene", ra.scene, "Scene file (.json or .pbrt), or a mesh (.obj, .ply, .ply.gz) to see in a default scene; optional with --resume");
  render->add_option("-o,--output", ra.outputs, "Output image(s): .exr, .hdr or .pfm (linear), .png or .jpg (sRGB); default SCENE.exr");
  render->add_option("--spp", ra.spp, "Samples per pixel")->check(CLI::Range(1, 1 << 24));
  render->add_option("--threads", ra.threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 4096));
  render->add_option("--seed", ra.seed, "Random seed");
  render->add_option("--max-depth", ra.max_depth, "Maximum number of bounces (1 = direct light only)")->check(CLI::Range(0, 1024));
  render->add_option("--resolution", ra.resolution, "Image size WxH, e.g. 640x480");
  render->add_option("--crop-window", ra.crop_window, "Render only this part of the image, x0,x1,y0,y1 in fractions of it (0,1,0,1 is all), e.g. 0.25,0.75,0,0.5");
  render->add_option("--pixel-bounds", ra.pixel_bounds, "Render only the pixels x0..x1-1, y0..y1-1 of the image, given as x0,x1,y0,y1");
  render->add_option("--up", ra.up, "For a mesh on its own: its axis that points up, y (default), z, x, -y, -z or -x");
  render->add_option("--accel", ra.accel, "Accelerator: bvh (default), lbvh, embree or brute");
  render->add_option("--sampler", ra.sampler, "Sampler: independent, stratified, lhs or sobol (default)");
  render->add_option("--light-selection", ra.light_selection,
                     "How each shadow ray picks its light: bvh (default), power, uniform or all");
  render->add_option("--spp-range", ra.spp_range, "Render sample indices A..B-1 only, as a partial film (.exr) for tray merge");
  render->add_option("--checkpoint", ra.checkpoint, "Save the render's state to this file periodically and at the end (under mpirun, one file per rank: FILE.rankN.exr)");
  render->add_option("--checkpoint-every", ra.checkpoint_every, "Checkpoint interval (default 60s)");
  render->add_option("--resume", ra.resume, "Continue the render saved in this checkpoint (under mpirun, the set's name FILE.exr)");
  render->add_option("--time", ra.time_budget, "Render whole passes until this much time has passed (90s, 5m, 1h)");
  render->add_option("--noise", ra.noise, "Adaptive sampling: stop sampling pixels whose estimated relative error is below this (e.g. 0.01); --spp is the most any pixel gets");
  render->add_option("--preview-every", ra.preview_every, "Rewrite the output images with the samples so far this often");
  render->add_option("--aovs", ra.aovs, "Also write the separate accounts (direct, indirect, albedo, normal, ...) to this multi-layer .exr (or PREFIX.LAYER.pfm files)");
  render->add_option("--denoise", ra.denoise, "Noise filter: none (default), jensen or atrous; the unfiltered image goes to OUT.noisy.EXT");
  render->add_option("--exposure", ra.exposure, "Exposure of the .png and .jpg outputs in stops (+1 doubles the brightness; linear outputs keep the radiance); replaces the scene's render.exposure (default 0)");
  render->add_option("--tonemap", ra.tonemap, "Tone curve of the .png and .jpg outputs: clamp, reinhard or aces; replaces the scene's render.tonemap (default clamp)");
  render->add_option("--color-space", ra.color_space, "Primaries of the linear outputs (.exr, .hdr, .pfm): srgb (default), rec2020, dci-p3, aces2065-1 or acescg; replaces the scene's render.color_space");
  render->add_flag("--exr-float", ra.exr_float32, "Write 32-bit float EXR instead of half");
  render->add_flag("-q,--quiet", ra.quiet, "No progress bar");

  tray::MergeArgs ma;
  auto* merge = app.add_subcommand("merge", "Add partial renders (--spp-range) of one scene into one image, stitching crops of it side by side");
  merge->add_option("parts", ma.parts, "Partial films (.exr)")->required();
  merge->add_option("-o,--output", ma.outputs, "Output image(s): .exr, .hdr, .pfm, .png or .jpg")->required();
  merge->add_option("--aovs", ma.aovs, "Also write the merged separate accounts (parts rendered with --aovs) to this .exr (or PREFIX.LAYER.pfm files)");
  merge->add_option("--denoise", ma.denoise, "Noise filter of the merged image: none (default), jensen or atrous (parts rendered with --aovs)");
  merge->add_option("--exposure", ma.exposure, "Exposure of the .png and .jpg outputs in stops, as for render");
  merge->add_option("--tonemap", ma.tonemap, "Tone curve of the .png and .jpg outputs: clamp (default), reinhard or aces");
  merge->add_option("--color-space", ma.color_space, "Primaries of the linear outputs, as for render (default srgb)");
  merge->add_flag("--exr-float", ma.exr_float32, "Write 32-bit float EXR instead of half");

  tray::ConvertArgs va;
  auto* convert = app.add_subcommand("convert", "Write an image in other formats, the .png and .jpg ones with an exposure and a tone curve");
  convert->add_option("image", va.input, "Image to convert (.exr, .hdr, .pfm, .png or .jpg)")->required();
  convert->add_option("-o,--output", va.outputs, "Output image(s): .exr, .hdr, .pfm, .png or .jpg")->required();
  convert->add_option("--exposure", va.exposure, "Exposure of the .png and .jpg outputs in stops");
  convert->add_option("--tonemap", va.tonemap, "Tone curve of the .png and .jpg outputs: clamp (default), reinhard or aces");
  convert->add_option("--color-space", va.color_space, "Primaries of the linear outputs, as for render (default srgb); the input is read as linear sRGB (an EXR by its chromaticities)");
  convert->add_flag("--exr-float", va.exr_float32, "Write 32-bit float EXR instead of half");

  std::string compare_a, compare_b;
  std::optional<std::string> compare_error;
  auto* compare = app.add_subcommand("compare", "Error of image A against the reference B: MSE, RMSE, relMSE, MAE, largest difference");
  compare->add_option("image", compare_a, "Image to measure (.exr, .hdr, .pfm, .png or .jpg)")->required();
  compare->add_option("reference", compare_b, "Reference image of the same size")->required();
  compare->add_option("--error-image", compare_error, "Write the per-pixel relative error in false colour (.png, .jpg, .exr, ...)");

  tray::ConvergeArgs ca;
  auto* converge = app.add_subcommand("converge", "Error against a reference versus time, at 1, 2, 4, ... spp, per sampler and denoiser");
  converge->add_option("scene", ca.scene, "Scene file (.json or .pbrt), or a mesh (.obj, .ply, .ply.gz) in the default scene of render")->required();
  converge->add_option("--ref", ca.reference, "Reference image (.exr, .hdr, .pfm, .png or .jpg); the renders take its size")->required();
  converge->add_option("--sampler", ca.samplers, "Samplers, comma-separated: independent, stratified, lhs, sobol")->delimiter(',');
  converge->add_option("--denoise", ca.denoisers, "Denoisers, comma-separated: none, jensen, atrous")->delimiter(',');
  converge->add_option("--max-spp", ca.max_spp, "Largest sample count (default 64)")->check(CLI::Range(1, 1 << 24));
  converge->add_option("--csv", ca.csv, "Write the measurements as CSV (sampler,denoiser,spp,seconds,relmse,rmse)");
  converge->add_option("--plot", ca.plot, "Write the relMSE-versus-time log-log plot as SVG");
  converge->add_option("--up", ca.up, "For a mesh on its own: its axis that points up, as for render");
  converge->add_option("--threads", ca.threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 4096));
  converge->add_option("--repeat", ca.repeat, "Render each measurement this many times and keep the fastest time (default 1)")->check(CLI::Range(1, 1000));
  converge->add_flag("--cpu-time", ca.cpu_time, "Measure the process's CPU time (all threads) instead of the wall clock: steadier on a shared machine");
  converge->add_flag("-q,--quiet", ca.quiet, "No messages besides the table");

  tray::InfoArgs ia;
  auto* info = app.add_subcommand("info", "What a scene holds (image, camera, geometry, materials, lights, media), without rendering it");
  info->add_option("scene", ia.scene, "Scene file (.json or .pbrt), or a mesh (.obj, .ply, .ply.gz) in the default scene of render")->required();
  info->add_option("--up", ia.up, "For a mesh on its own: its axis that points up, as for render");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*render) return tray::run_render(ra, dist);
  if (*merge) return tray::run_merge(ma);
  if (*convert) return tray::run_convert(va);
  if (*compare) return tray::run_compare(compare_a, compare_b, compare_error);
  if (*converge) return tray::run_converge(ca);
  if (*info) return tray::run_info(ia);
  return 2;
}
