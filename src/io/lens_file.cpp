#include "io/lens_file.h"

#include <fmt/core.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "io/image_io.h"

namespace tray {

namespace {
constexpr uintmax_t kMaxBytes = 1 << 20;
constexpr size_t kMaxSurfaces = 64;  // a camera lens has a few dozen; each costs time in the pupil bounds

// "lens.dat:4: what": the scene that names the lens quotes it after its own place.
std::string at(const std::string& path, long line, const std::string& what) {
  return line > 0 ? fmt::format("{}:{}: {}", path, line, what) : fmt::format("{}: {}", path, what);
}
}  // namespace

LensFile read_lens_file(const std::string& path, double aperture_diameter) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(at(path, 0, "cannot read the lens file"));
  if (std::filesystem::file_size(path, ec) > kMaxBytes)
    throw InputError(at(path, 0, fmt::format("a lens file of more than {} bytes is not a lens", kMaxBytes)));
  std::ifstream in(path);
  if (!in) throw InputError(at(path, 0, "cannot read the lens file"));
  LensFile lens;
  std::vector<double> row;
  std::string text;
  long line = 0;
  uintmax_t read = 0;
  while (std::getline(in, text)) {
    ++line;
    // Files whose size the system does not know (pipes, /proc) are held to the same limit.
    read += text.size() + 1;
    if (read > kMaxBytes) throw InputError(at(path, line, fmt::format("a lens file of more than {} bytes is not a lens", kMaxBytes)));
    text = text.substr(0, text.find('#'));
    const char* p = text.data();
    const char* end = p + text.size();
    for (;;) {
      while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
      if (p == end) break;
      double v;
      auto [next, err] = std::from_chars(p, end, v);
      if (err != std::errc() || !std::isfinite(v))
        throw InputError(at(path, line, fmt::format("expected a number, not \"{}\"", std::string(p, std::min<size_t>(size_t(end - p), 20)))));
      p = next;
      row.push_back(v);
      if (row.size() < 4) continue;
      const double radius = row[0], thickness = row[1], eta = row[2];
      double diameter = row[3];
      row.clear();
      if (lens.interfaces.size() >= kMaxSurfaces) throw InputError(at(path, line, fmt::format("a lens has at most {} surfaces", kMaxSurfaces)));
      if (thickness < 0) throw InputError(at(path, line, fmt::format("the thickness {} mm is negative", thickness)));
      if (!(diameter > 0)) throw InputError(at(path, line, fmt::format("the aperture diameter {} mm is not positive", diameter)));
      const bool stop = radius == 0;
      if (!stop && !(eta > 0)) throw InputError(at(path, line, fmt::format("the index of refraction {} is not positive", eta)));
      if (stop) {
        if (aperture_diameter > diameter) lens.stop_clamped = true;
        else diameter = aperture_diameter;
        lens.stop_diameter = diameter;
      }
      lens.interfaces.push_back({radius * 0.001, thickness * 0.001, stop ? 0.0 : eta, diameter * 0.001 / 2});
    }
  }
  if (!row.empty())
    throw InputError(at(path, line, fmt::format("{} numbers after the last surface: each surface takes 4 (radius, thickness, index, diameter)", row.size())));
  if (lens.interfaces.empty()) throw InputError(at(path, 0, "the lens file describes no surface"));
  return lens;
}

std::optional<Aperture> read_aperture(const std::string& name, const std::function<std::string(const std::string&)>& resolve) {
  if (name.empty() || name == "circle" || name == "circular") return std::nullopt;
  if (auto shape = Aperture::builtin(name)) return shape;
  const std::string path = resolve(name);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(fmt::format("{}: error: no such image, and \"{}\" is not a shape of the stop (circle, gaussian, square, pentagon or star)", path, name));
  const Image img = read_image(path);
  try {
    return Aperture::from_image(img.width, img.height, img.rgb);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: error: {}", path, e.what()));
  }
}

}  // namespace tray
