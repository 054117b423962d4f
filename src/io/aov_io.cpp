#include "io/aov_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "io/atomic_file.h"

namespace fs = std::filesystem;

namespace tray {

void write_pfm(const std::string& path, int w, int h, int channels, const std::vector<float>& data) {
  std::string tmp = temp_path_for(path);
  {
    std::ofstream f(tmp, std::ios::binary);
    f << (channels == 3 ? "PF" : "Pf") << "\n" << w << " " << h << "\n-1.0\n";  // negative scale: little-endian
    for (int y = h - 1; y >= 0; --y)
      f.write(reinterpret_cast<const char*>(&data[size_t(y) * w * channels]), std::streamsize(sizeof(float) * w * channels));
    f.flush();
    if (!f) {
      discard_file(tmp);
      throw std::runtime_error(fmt::format("{}: cannot write", path));
    }
  }
  commit_file(tmp, path);
}

void write_aovs(const std::string& path, const AovImages& a) {
  std::string ext = fs::path(path).extension().string();
  if (ext == ".pfm" || ext == ".PFM") {
    fs::path p(path);
    std::string prefix = (p.parent_path() / p.stem()).string();
    for (const auto& l : a.layers()) write_pfm(prefix + "." + l.name + ".pfm", a.width, a.height, l.channels, *l.data);
    return;
  }
  const Imath::Box2i data(Imath::V2i(a.x0, a.y0), Imath::V2i(a.x0 + a.width - 1, a.y0 + a.height - 1));
  const Imath::Box2i display = a.full_width > 0 ? Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(a.full_width - 1, a.full_height - 1)) : data;
  Imf::Header header(display, data);
  header.compression() = Imf::ZIP_COMPRESSION;
  const char* rgb[3] = {"R", "G", "B"};
  std::vector<std::string> names;
  for (const auto& l : a.layers())
    for (int c = 0; c < l.channels; ++c) {
      std::string name = l.channels == 3 ? std::string(l.name) + "." + rgb[c] : std::string(l.name) + ".Y";
      if (std::string(l.name) == "beauty") name = rgb[c];  // the beauty image is the default layer
      header.channels().insert(name, Imf::Channel(Imf::FLOAT));
      names.push_back(name);
    }
  std::string tmp = temp_path_for(path);
  try {
    Imf::OutputFile file(tmp.c_str(), header);
    Imf::FrameBuffer fb;
    size_t k = 0;
    for (const auto& l : a.layers())
      for (int c = 0; c < l.channels; ++c) {
        const float* base = l.data->data() + c;
        fb.insert(names[k++], Imf::Slice::Make(Imf::FLOAT, base, data, l.channels * sizeof(float), l.channels * sizeof(float) * size_t(a.width)));
      }
    file.setFrameBuffer(fb);
    file.writePixels(a.height);
  } catch (const std::exception& e) {
    discard_file(tmp);
    throw std::runtime_error(fmt::format("{}: cannot write: {}", path, e.what()));
  }
  commit_file(tmp, path);
}

}  // namespace tray
