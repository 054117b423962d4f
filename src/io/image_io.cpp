#include "io/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>
#include <ImfStandardAttributes.h>
#include <fmt/core.h>
#include <unistd.h>

#include <stb_image.h>
#include <stb_image_write.h>
#include <turbojpeg.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <system_error>
#include <type_traits>

#include "core/error.h"
#include "io/aov_io.h"
#include "io/atomic_file.h"
#include "io/pbrt_spectrum.h"

namespace fs = std::filesystem;

namespace tray {

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// A device or a FIFO would block or never end: images are read from regular files only.
void require_regular_file(const std::string& path) {
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec)) throw InputError(fmt::format("{}: error: not a regular file", path));
}

// Whether the first n bytes of a file begin with `magic`.
bool has_magic(const unsigned char* head, size_t n, const char* magic) {
  const size_t len = std::strlen(magic);
  return n >= len && std::memcmp(head, magic, len) == 0;
}
bool is_jpeg(const unsigned char* head, size_t n) { return has_magic(head, n, "\xff\xd8\xff"); }

// The most pixels a byte of the file may hold in the format its first bytes name, with room to
// spare over the format's best compression: deflate packs 1032 bytes into one, so a 1-bit PNG
// about 8300 pixels; a JPEG block of 64 pixels takes a bit or more. The other formats tray
// reads through stb hold at most 64 pixels a byte (run-length TGA and HDR; BMP, PNM and flat
// HDR far fewer). A header that claims more describes data the file does not have, and stb
// would decode zeros past its end for them.
uint64_t max_pixels_per_byte(const unsigned char* head, size_t n) {
  if (has_magic(head, n, "\x89PNG")) return 16384;
  if (is_jpeg(head, n)) return 4096;
  return 128;
}

// A file read by stb through callbacks, which notice when the decoder asks for bytes past the end.
class StbFile {
 public:
  explicit StbFile(const std::string& path) {
    require_regular_file(path);
    m_file = std::fopen(path.c_str(), "rb");
    if (!m_file) throw InputError(fmt::format("{}: error: cannot open the image", path));
    std::error_code ec;
    m_size = std::filesystem::file_size(path, ec);
    if (ec) {
      std::fclose(m_file);
      throw InputError(fmt::format("{}: error: cannot read the image: {}", path, ec.message()));
    }
  }
  StbFile(const StbFile&) = delete;
  StbFile& operator=(const StbFile&) = delete;
  ~StbFile() { std::fclose(m_file); }

  uint64_t size() const { return m_size; }
  // Back to the first byte, for the next stb call; returns the callbacks' user pointer.
  void* rewind() {
    std::fseek(m_file, 0, SEEK_SET);
    m_past_end = false;
    return this;
  }
  bool read_past_end() const { return m_past_end; }
  FILE* file() const { return m_file; }

  static const stbi_io_callbacks kCallbacks;

 private:
  static int read(void* self, char* data, int size) {
    auto* f = static_cast<StbFile*>(self);
    size_t n = std::fread(data, 1, size_t(size), f->m_file);
    if (n == 0 && size > 0) f->m_past_end = true;  // stb then goes on with zeros
    return int(n);
  }
  static void skip(void* self, int n) { std::fseek(static_cast<StbFile*>(self)->m_file, n, SEEK_CUR); }
  static int eof(void* self) {
    auto* f = static_cast<StbFile*>(self);
    return std::ftell(f->m_file) >= long(f->m_size);
  }

  FILE* m_file = nullptr;
  uint64_t m_size = 0;
  bool m_past_end = false;
};

const stbi_io_callbacks StbFile::kCallbacks = {&StbFile::read, &StbFile::skip, &StbFile::eof};

// The primaries and white of an output space.
RgbColorSpace primaries_of(OutputSpace space) {
  if (space == OutputSpace::kAcesCg) return acescg_color_space();
  return *rgb_color_space(output_space_name(space));
}

// The image's pixels in another space than linear sRGB (io/tonemap.h).
Image in_space(const Image& img, OutputSpace space) {
  Image out = img;
  if (space == OutputSpace::kSrgb) return out;
  const std::array<float, 9> m = from_linear_srgb_matrix(primaries_of(space), false);
  for (size_t i = 0; i + 2 < out.rgb.size(); i += 3) {
    const float r = img.rgb[i], g = img.rgb[i + 1], b = img.rgb[i + 2];
    out.rgb[i] = m[0] * r + m[1] * g + m[2] * b;
    out.rgb[i + 1] = m[3] * r + m[4] * g + m[5] * b;
    out.rgb[i + 2] = m[6] * r + m[7] * g + m[8] * b;
  }
  return out;
}

void write_exr(const std::string& tmp, const Image& img, bool float32, OutputSpace space) {
  Imf::PixelType type = float32 ? Imf::FLOAT : Imf::HALF;
  Imath::Box2i data(Imath::V2i(img.x0, img.y0), Imath::V2i(img.x0 + img.width - 1, img.y0 + img.height - 1));
  Imath::Box2i display = data;
  if (img.full_width > 0) display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(img.full_width - 1, img.full_height - 1));
  Imf::Header header(display, data);
  header.compression() = Imf::ZIP_COMPRESSION;
  // What the colours are: by default linear sRGB (Rec. 709 primaries and D65 white, OpenEXR's
  // default, said explicitly so that every reader knows).
  const RgbColorSpace cs = primaries_of(space);
  Imf::addChromaticities(header, Imf::Chromaticities(Imath::V2f(cs.r.x, cs.r.y), Imath::V2f(cs.g.x, cs.g.y), Imath::V2f(cs.b.x, cs.b.y),
                                                     Imath::V2f(cs.white.x, cs.white.y)));
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(type));
  Imf::OutputFile file(tmp.c_str(), header);
  Imf::FrameBuffer fb;
  size_t xs = 3 * sizeof(float), ys = xs * img.width;
  std::vector<half> h;
  if (float32) {
    float* base = const_cast<float*>(img.rgb.data());
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, base + c, data, xs, ys));
  } else {
    h.resize(img.rgb.size());
    for (size_t i = 0; i < h.size(); ++i) h[i] = half(img.rgb[i]);
    size_t hx = 3 * sizeof(half), hy = hx * img.width;
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) fb.insert(names[c], Imf::Slice::Make(Imf::HALF, h.data() + c, data, hx, hy));
  }
  file.setFrameBuffer(fb);
  file.writePixels(img.height);
}

// The 8-bit sRGB encoding of an image, clamped to [0, 1].
std::vector<unsigned char> srgb8(const Image& img) {
  std::vector<unsigned char> px(size_t(img.width) * img.height * 3);
  for (size_t i = 0; i < px.size(); ++i) {
    float v = img.rgb[i];
    if (!(v > 0)) v = 0;  // also maps NaN to black
    px[i] = static_cast<unsigned char>(std::lround(255.0f * linear_to_srgb(std::min(v, 1.0f))));
  }
  return px;
}

// Runs an stb encoder that writes through a callback, then writes its bytes to the file.
template <typename Encode>
void write_encoded(const std::string& tmp, const char* format, Encode encode) {
  std::vector<unsigned char> bytes;
  auto sink = [](void* ctx, void* data, int size) {
    auto* out = static_cast<std::vector<unsigned char>*>(ctx);
    auto* d = static_cast<unsigned char*>(data);
    out->insert(out->end(), d, d + size);
  };
  if (!encode(+sink, &bytes)) throw std::runtime_error(fmt::format("{} encoding failed", format));
  std::ofstream f(tmp, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  f.flush();
  if (!f) throw std::runtime_error("write failed");
}

void write_png(const std::string& tmp, const Image& img) {
  const std::vector<unsigned char> px = srgb8(img);
  write_encoded(tmp, "PNG", [&](stbi_write_func* sink, void* ctx) {
    return stbi_write_png_to_func(sink, ctx, img.width, img.height, 3, px.data(), img.width * 3);
  });
}

void write_jpeg(const std::string& tmp, const Image& img) {
  const std::vector<unsigned char> px = srgb8(img);
  write_encoded(tmp, "JPEG", [&](stbi_write_func* sink, void* ctx) {
    return stbi_write_jpg_to_func(sink, ctx, img.width, img.height, 3, px.data(), 95);
  });
}

void write_hdr(const std::string& tmp, const Image& img) {
  std::vector<float> px(img.rgb.size());
  for (size_t i = 0; i < px.size(); ++i) px[i] = img.rgb[i] > 0 ? std::min(img.rgb[i], 3.0e38f) : 0.0f;  // NaN as 0 too
  write_encoded(tmp, "Radiance HDR", [&](stbi_write_func* sink, void* ctx) {
    return stbi_write_hdr_to_func(sink, ctx, img.width, img.height, 3, px.data());
  });
}

// stb_image (2.27) loops forever on a run-length count of 0 in a Radiance .hdr scanline, and
// reads zeros past the end of a file as such counts. This walks the scanlines as stb will,
// before it does, and refuses a count of 0 or runs that the file ends inside.
void check_hdr_runs(const std::string& path, int width, int height) {
  std::ifstream f(path, std::ios::binary);
  std::string b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}: error: {}", path, what)); };
  // The header: a signature line, lines up to an empty one, then the resolution line.
  size_t pos = 0;
  auto next_line = [&] {
    size_t nl = b.find('\n', pos);
    size_t begin = pos;
    pos = nl == std::string::npos ? b.size() : nl + 1;
    return nl == std::string::npos ? b.size() - begin : nl - begin;
  };
  next_line();
  while (pos < b.size() && next_line() > 0) {}
  next_line();
  if (width < 8 || width >= 32768) return;  // flat pixels only; the end of the file is checked while decoding
  auto byte = [&](const char* what) -> unsigned {
    if (pos >= b.size()) fail(fmt::format("the file ends inside {} (it is truncated)", what));
    return static_cast<unsigned char>(b[pos++]);
  };
  for (int y = 0; y < height; ++y) {
    unsigned c1 = byte("a scanline"), c2 = byte("a scanline"), hi = byte("a scanline");
    if (c1 != 2 || c2 != 2 || (hi & 0x80)) return;  // flat pixels from here on
    if (((hi << 8) | byte("a scanline")) != unsigned(width)) return;  // stb refuses it
    for (int channel = 0; channel < 4; ++channel)
      for (int x = 0; x < width;) {
        unsigned count = byte("a run");
        if (count == 0) fail(fmt::format("scanline {} has a run of length 0", y));
        if (count > 128) {
          count -= 128;
          byte("a run");
        } else if (count <= unsigned(width - x)) {
          if (count > b.size() - pos) fail("the file ends inside a run (it is truncated)");
          pos += count;
        }
        if (count > unsigned(width - x)) return;  // stb refuses it
        x += int(count);
      }
  }
}

// stb_image (2.27) reads the numbers of a binary PNM header (P5, P6) into an int without a
// bound, which overflows (undefined behaviour) on a long run of digits: such headers are
// refused first. Returns the header's maximum sample value, or 0 when the file is not a
// binary PNM.
long check_pnm_header(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  char magic[2] = {};
  if (!f.read(magic, 2) || magic[0] != 'P' || (magic[1] != '5' && magic[1] != '6')) return 0;
  long value[3] = {};  // width, height, maximum sample value
  // Read as stb reads it: the character that ends a number begins what follows, so a comment
  // may start right after a digit, and the file's last byte is never taken (stb stops at the
  // end of its input before it looks at the byte in hand). A file that ends inside the header
  // still has the numbers read so far checked: stb decodes such a header too.
  int c = f.get();
  auto last = [&] { return f.peek() == EOF; };
  for (long& v : value) {
    for (;;) {
      while (c != EOF && !last() && std::isspace(c)) c = f.get();
      if (c != '#' || last()) break;
      while (c != EOF && !last() && c != '\n' && c != '\r') c = f.get();
    }
    int digits = 0;
    for (; c != EOF && !last() && std::isdigit(c); c = f.get()) {
      if (++digits > 9) throw InputError(fmt::format("{}: error: a number in the PNM header is too large", path));
      v = 10 * v + (c - '0');
    }
  }
  if (value[2] == 0) throw InputError(fmt::format("{}: error: the PNM header's maximum sample value is 0", path));
  return value[2];
}

// Integer samples of 0 to max as linear values: decoded from sRGB for colour, divided by max
// for data (such as roughness). One entry per sample value.
std::vector<float> linear_table(long max, bool srgb) {
  std::vector<float> table(size_t(max) + 1);
  for (long v = 0; v <= max; ++v) table[size_t(v)] = srgb ? srgb_to_linear(float(v) / float(max)) : float(v) / float(max);
  return table;
}

// 8-bit samples (max 255) or 16-bit ones (max 65535) through linear_table.
template <typename T>
void samples_to_linear(const T* px, size_t n, bool srgb, std::vector<float>& out) {
  const std::vector<float> table = linear_table(long(std::numeric_limits<T>::max()), srgb);
  out.resize(n);
  for (size_t i = 0; i < n; ++i) out[i] = table[px[i]];
}

// The same for RGBA pixels: the colour to img.rgb, the alpha (never sRGB-encoded) to img.alpha,
// which stays empty when every alpha is the largest value.
template <typename T>
void rgba_to_linear(const T* px, size_t pixels, bool srgb, Image& img) {
  const std::vector<float> table = linear_table(long(std::numeric_limits<T>::max()), srgb);
  const float scale = 1.0f / float(std::numeric_limits<T>::max());
  img.rgb.resize(pixels * 3);
  bool opaque = true;
  for (size_t i = 0; i < pixels; ++i) {
    for (int c = 0; c < 3; ++c) img.rgb[3 * i + size_t(c)] = table[px[4 * i + size_t(c)]];
    opaque = opaque && px[4 * i + 3] == std::numeric_limits<T>::max();
  }
  if (opaque) return;
  img.alpha.resize(pixels);
  for (size_t i = 0; i < pixels; ++i) img.alpha[i] = float(px[4 * i + 3]) * scale;
}

// Whether stb hands out two-byte PNM samples in the file's byte order (most significant byte
// first) rather than as numbers, as stb 2.27 does: found out once, from a one-pixel image.
bool stb_pnm16_needs_swap() {
  static const bool swap = [] {
    const unsigned char pgm[] = {'P', '5', ' ', '1', ' ', '1', ' ', '6', '5', '5', '3', '5', '\n', 0x01, 0x02};
    int w = 0, h = 0, comp = 0;
    stbi_us* px = stbi_load_16_from_memory(pgm, int(sizeof pgm), &w, &h, &comp, 0);
    const bool swapped = px && px[0] == 0x0201;
    stbi_image_free(px);
    return swapped;
  }();
  return swap;
}

// PNM samples run from 0 to the header's maximum (1 to 65535), which stb neither divides by
// nor checks: they are converted here, from the one (grey) or three samples a pixel that the
// file holds. (stb's own conversion of two-byte grey samples to RGB reads past its buffer.)
template <typename T>
void pnm_to_linear(const std::string& path, const T* px, size_t pixels, int comp, long max, bool srgb, std::vector<float>& out) {
  const std::vector<float> table = linear_table(max, srgb);
  out.resize(pixels * 3);
  const bool swap = sizeof(T) == 2 && stb_pnm16_needs_swap();
  for (size_t i = 0; i < pixels * 3; ++i) {
    T v = px[comp == 3 ? i : i / 3];
    if (swap) v = T((v >> 8) | (v << 8));
    if (long(v) > max) throw InputError(fmt::format("{}: error: pixel {} has a sample of {}, above the header's maximum of {}", path, i / 3, long(v), max));
    out[i] = table[v];
  }
}

// stb reads the rows of an uncompressed true-colour or grey TGA image without checking that
// the file has them, leaving what is missing of the last row uninitialised. stb takes a file
// for a TGA when no other format's signature matches (TGA has none).
void check_tga_size(const std::string& path, const unsigned char* head, size_t n, uint64_t size) {
  for (const char* other : {"\x89PNG", "BM", "P5", "P6", "#?"})
    if (has_magic(head, n, other)) return;
  if (n < 18) return;
  const unsigned id_length = head[0], colour_map = head[1], type = head[2], bits = head[16];
  if (colour_map != 0 || (type != 2 && type != 3) || (bits != 8 && bits != 24 && bits != 32)) return;
  const uint64_t w = head[12] | unsigned(head[13]) << 8, h = head[14] | unsigned(head[15]) << 8;
  if (18 + id_length + w * h * (bits / 8) > size)
    throw InputError(fmt::format("{}: error: a file of {} bytes cannot hold a {}x{} image (is it truncated?)", path, size, w, h));
}

// stb takes the colours of a 1-, 4- or 8-bit BMP's pixels from a palette array it does not
// clear, so an index past the palette's colours would give a colour of uninitialised memory.
// The palette's size and the rows are found as stb finds them: the palette fills the space
// between the header and the pixel data, and each row is padded to 4 bytes.
void check_bmp_palette(const std::string& path, int width, int height) {
  std::ifstream f(path, std::ios::binary);
  unsigned char h[30] = {};
  if (!f.read(reinterpret_cast<char*>(h), sizeof h)) return;  // stb refuses it
  auto le = [&](int at, int bytes) {
    uint32_t v = 0;
    for (int k = bytes - 1; k >= 0; --k) v = v << 8 | h[at + k];
    return v;
  };
  const int64_t offset = int32_t(le(10, 4)), header = le(14, 4);
  const unsigned bits = header == 12 ? le(24, 2) : le(28, 2);
  if (bits != 1 && bits != 4 && bits != 8) return;
  const int64_t colours = header == 12 ? (offset - 14 - 24) / 3 : (offset - 14 - header) >> 2;
  // stb counts 4 colours too few in an OS/2 header (12 bytes), and takes a negative count as
  // no colours at all; it refuses a count of 0.
  if (colours == 0 || colours > 256 || colours >= (int64_t(1) << bits)) return;  // refused, or every index is in it
  const size_t row_bytes = bits == 8 ? size_t(width) : bits == 4 ? (size_t(width) + 1) / 2 : (size_t(width) + 7) / 8;
  std::vector<unsigned char> row(row_bytes + ((4 - row_bytes % 4) % 4));
  f.seekg(offset);
  for (int y = 0; y < height && f; ++y) {
    // stb decodes zeros past the end of the file (which is then refused as truncated).
    std::fill(row.begin(), row.end(), 0);
    f.read(reinterpret_cast<char*>(row.data()), std::streamsize(row.size()));
    for (int x = 0; x < width; ++x) {
      const unsigned byte = row[size_t(x) * bits / 8];
      const unsigned index = bits == 8 ? byte : bits == 4 ? (x % 2 ? byte & 15 : byte >> 4) : (byte >> (7 - x % 8)) & 1;
      if (index >= colours)
        throw InputError(fmt::format("{}: error: a pixel of row {} takes colour {} of a palette of {}", path, y, index, std::max<int64_t>(colours, 0)));
    }
  }
}

}  // namespace

float linear_to_srgb(float v) {
  if (v <= 0.0031308f) return 12.92f * v;
  return 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float v) {
  if (v <= 0.04045f) return v / 12.92f;
  return std::pow((v + 0.055f) / 1.055f, 2.4f);
}

namespace {

void check_image_size(const std::string& path, int64_t w, int64_t h) {
  if (w <= 0 || h <= 0 || w > 65536 || h > 65536 || w * h > (1l << 28))
    throw InputError(fmt::format("{}: error: the image's size {}x{} is out of range (at most 65536 a side, 2^28 pixels)", path, w, h));
}

// JPEG through libjpeg-turbo's TurboJPEG interface. Corrupt or missing data, which libjpeg
// would only warn about (and fill with grey), is an error, as is a progressive file of
// unreasonably many scans (a way to make decoding take minutes from a small file). CMYK and
// YCCK files are converted as Adobe writes them (inverted: R = C K / 255).
Image read_jpeg(const std::string& path, bool srgb8, uint64_t size) {
  if (size > (uint64_t(1) << 30)) throw InputError(fmt::format("{}: error: the JPEG file is larger than 1 GiB", path));
  std::vector<unsigned char> bytes(size);
  std::ifstream f(path, std::ios::binary);
  if (!f.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
    throw InputError(fmt::format("{}: error: cannot read the file", path));
  std::unique_ptr<void, int (*)(tjhandle)> tj(tjInitDecompress(), tjDestroy);
  if (!tj) throw std::runtime_error(fmt::format("{}: error: cannot start the JPEG decoder", path));
  auto fail = [&](const char* what) {
    throw InputError(fmt::format("{}: error: cannot {} the JPEG image ({})", path, what, tjGetErrorStr2(tj.get())));
  };
  int w = 0, h = 0, subsampling = 0, colourspace = 0;
  if (tjDecompressHeader3(tj.get(), bytes.data(), static_cast<unsigned long>(size), &w, &h, &subsampling, &colourspace) != 0) fail("read");
  if (w == 0 || h == 0) throw InputError(fmt::format("{}: error: the JPEG file has no image (it is truncated, or holds tables only)", path));
  check_image_size(path, w, h);
  if (uint64_t(w) * uint64_t(h) > max_pixels_per_byte(bytes.data(), bytes.size()) * size)
    throw InputError(fmt::format("{}: error: a file of {} bytes cannot hold a {}x{} image (is it truncated?)", path, size, w, h));
  const bool cmyk = colourspace == TJCS_CMYK || colourspace == TJCS_YCCK;
  const size_t pixels = size_t(w) * size_t(h);
  std::vector<unsigned char> px(pixels * (cmyk ? 4 : 3));
  if (tjDecompress2(tj.get(), bytes.data(), static_cast<unsigned long>(size), px.data(), w, 0, h, cmyk ? TJPF_CMYK : TJPF_RGB,
                    TJFLAG_ACCURATEDCT | TJFLAG_STOPONWARNING | TJFLAG_LIMITSCANS) != 0)
    fail("decode");
  if (cmyk) {
    for (size_t i = 0; i < pixels; ++i)
      for (int c = 0; c < 3; ++c) px[3 * i + c] = (unsigned char)((unsigned(px[4 * i + c]) * px[4 * i + 3] + 127) / 255);
    px.resize(pixels * 3);
  }
  Image img;
  img.width = w;
  img.height = h;
  samples_to_linear(px.data(), px.size(), srgb8, img.rgb);
  return img;
}

// PNG, Radiance HDR, TGA, BMP and PNM through stb_image; JPEG through read_jpeg.
Image read_stb_image(const std::string& path, bool srgb8) {
  StbFile in(path);
  if (in.size() == 0) throw InputError(fmt::format("{}: error: the image file is empty", path));
  // stb refuses a PNG of too many pixels, or of none, as an "unknown image type": the size in
  // its header is checked here first, to say what is wrong.
  unsigned char head[24];
  in.rewind();
  const size_t head_size = std::fread(head, 1, sizeof head, in.file());
  if (is_jpeg(head, head_size)) return read_jpeg(path, srgb8, in.size());
  if (head_size == sizeof head && has_magic(head, head_size, "\x89PNG\r\n\x1a\n") && std::memcmp(head + 12, "IHDR", 4) == 0) {
    auto be32 = [](const unsigned char* b) { return int64_t(b[0]) << 24 | int64_t(b[1]) << 16 | int64_t(b[2]) << 8 | b[3]; };
    check_image_size(path, be32(head + 16), be32(head + 20));
    // stb (2.27) grows its buffer of IDAT data to what a chunk's length declares before it reads
    // the chunk (up to 2 GiB from a few bytes), and copies an empty first IDAT chunk from a null
    // pointer (undefined behaviour): every chunk up to IEND must fit in the file.
    unsigned char chunk[8];
    bool first_idat = true;
    for (int64_t at = 8; at < int64_t(in.size()); at += 12 + be32(chunk)) {
      if (std::fseek(in.file(), long(at), SEEK_SET) != 0 || std::fread(chunk, 1, 8, in.file()) != 8 ||
          at + 12 + be32(chunk) > int64_t(in.size()))
        throw InputError(fmt::format("{}: error: the PNG chunk at byte {} runs past the end of the file (it is truncated)", path, at));
      if (std::memcmp(chunk + 4, "IEND", 4) == 0) break;
      if (std::memcmp(chunk + 4, "IDAT", 4) != 0) continue;
      if (first_idat && be32(chunk) == 0) throw InputError(fmt::format("{}: error: the PNG's first IDAT chunk is empty", path));
      first_idat = false;
    }
  }
  const long pnm_max = check_pnm_header(path);
  check_tga_size(path, head, head_size, in.size());
  int w, h, comp;
  if (!stbi_info_from_callbacks(&StbFile::kCallbacks, in.rewind(), &w, &h, &comp)) {
    const std::string reason = stbi_failure_reason();
    if (reason == "unknown image type")
      throw InputError(fmt::format("{}: error: not an image tray can read (it reads OpenEXR, Radiance HDR, PNG, JPEG, TGA, BMP and PPM/PGM)", path));
    throw InputError(fmt::format("{}: error: not an image tray can read ({})", path, reason));
  }
  // stb gives a BMP stored top row first the negative height of its header.
  const bool bmp = has_magic(head, head_size, "BM");
  if (bmp && h < 0 && h > -65537) h = -h;
  check_image_size(path, w, h);
  if (uint64_t(w) * uint64_t(h) > max_pixels_per_byte(head, head_size) * in.size())
    throw InputError(fmt::format("{}: error: a file of {} bytes cannot hold a {}x{} image (is it truncated?)", path, in.size(), w, h));
  if (bmp) check_bmp_palette(path, w, h);
  bool hdr = stbi_is_hdr_from_callbacks(&StbFile::kCallbacks, in.rewind());
  if (hdr) check_hdr_runs(path, w, h);
  Image img;
  img.width = w;
  img.height = h;
  const size_t n = size_t(w) * size_t(h) * 3;
  // Images with an alpha channel (grey + alpha, RGBA) keep it.
  const int channels = comp == 2 || comp == 4 ? 4 : 3;
  // The decoder's output comes first: a header's claim is paid for only once the file has the data.
  int lw = 0, lh = 0;
  if (hdr) {
    float* px = stbi_loadf_from_callbacks(&StbFile::kCallbacks, in.rewind(), &lw, &lh, &comp, 3);
    if (!px) throw InputError(fmt::format("{}: error: cannot decode the image ({})", path, stbi_failure_reason()));
    if (lw == w && lh == h) img.rgb.assign(px, px + n);
    stbi_image_free(px);
  } else if (pnm_max > 0) {
    std::unique_ptr<void, void (*)(void*)> px(pnm_max > 255 ? static_cast<void*>(stbi_load_16_from_callbacks(&StbFile::kCallbacks, in.rewind(), &lw, &lh, &comp, 0))
                                                            : static_cast<void*>(stbi_load_from_callbacks(&StbFile::kCallbacks, in.rewind(), &lw, &lh, &comp, 0)),
                                              stbi_image_free);
    if (!px) throw InputError(fmt::format("{}: error: cannot decode the image ({})", path, stbi_failure_reason()));
    if (in.read_past_end()) throw InputError(fmt::format("{}: error: the file ends before the image does (it is truncated)", path));
    if (lw == w && lh == h) {
      if (comp != 1 && comp != 3) throw InputError(fmt::format("{}: error: the PNM image has {} samples a pixel", path, comp));
      if (pnm_max > 255) pnm_to_linear(path, static_cast<const uint16_t*>(px.get()), size_t(w) * size_t(h), comp, pnm_max, srgb8, img.rgb);
      else pnm_to_linear(path, static_cast<const uint8_t*>(px.get()), size_t(w) * size_t(h), comp, pnm_max, srgb8, img.rgb);
    }
  } else if (stbi_is_16_bit_from_callbacks(&StbFile::kCallbacks, in.rewind())) {
    // Read at full precision: stb would otherwise keep only the high byte of each sample.
    unsigned short* px = stbi_load_16_from_callbacks(&StbFile::kCallbacks, in.rewind(), &lw, &lh, &comp, channels);
    if (!px) throw InputError(fmt::format("{}: error: cannot decode the image ({})", path, stbi_failure_reason()));
    if (lw == w && lh == h) channels == 4 ? rgba_to_linear(px, n / 3, srgb8, img) : samples_to_linear(px, n, srgb8, img.rgb);
    stbi_image_free(px);
  } else {
    unsigned char* px = stbi_load_from_callbacks(&StbFile::kCallbacks, in.rewind(), &lw, &lh, &comp, channels);
    if (!px) throw InputError(fmt::format("{}: error: cannot decode the image ({})", path, stbi_failure_reason()));
    if (lw == w && lh == h) channels == 4 ? rgba_to_linear(px, n / 3, srgb8, img) : samples_to_linear(px, n, srgb8, img.rgb);
    stbi_image_free(px);
  }
  if (lw != w || lh != h)
    throw InputError(fmt::format("{}: error: the image decodes to {}x{} pixels, but its header says {}x{}", path, lw, lh, w, h));
  // stb reads zeros past the end of a file without an error.
  if (in.read_past_end()) throw InputError(fmt::format("{}: error: the file ends before the image does (it is truncated)", path));
  return img;
}

}  // namespace

Image read_image(const std::string& path, bool srgb8) {
  Image img = lower_extension(path) == ".exr" ? read_exr(path) : read_stb_image(path, srgb8);
  for (float v : img.rgb)
    if (!std::isfinite(v)) throw InputError(fmt::format("{}: error: the image holds non-finite values", path));
  return img;
}

ImageFormat image_format_for(const std::string& path) {
  std::string ext = lower_extension(path);
  if (ext == ".exr") return ImageFormat::kExr;
  if (ext == ".png") return ImageFormat::kPng;
  if (ext == ".pfm") return ImageFormat::kPfm;
  if (ext == ".jpg" || ext == ".jpeg") return ImageFormat::kJpeg;
  if (ext == ".hdr") return ImageFormat::kHdr;
  if (ext.empty())
    throw InputError(fmt::format("{}: error: the file name has no extension to tell its image format (expected .exr, .png, .jpg, .hdr or .pfm)", path));
  throw InputError(fmt::format("{}: error: unsupported image format \"{}\" (expected .exr, .png, .jpg, .hdr or .pfm)", path, ext));
}

void write_image(const std::string& path, const Image& img, bool exr_float32, const Display& display) {
  ImageFormat format = image_format_for(path);
  // The linear outputs in the display's colour space.
  const bool convert = display.space != OutputSpace::kSrgb && (format == ImageFormat::kExr || format == ImageFormat::kHdr || format == ImageFormat::kPfm);
  const Image converted = convert ? in_space(img, display.space) : Image{};
  const Image& linear = convert ? converted : img;
  if (format == ImageFormat::kPfm) return write_pfm(path, linear.width, linear.height, 3, linear.rgb);
  // The 8-bit formats show the image through the display (the default clamps as they would).
  auto shown = [&]() -> Image {
    Image out = img;
    apply_display(display, out.rgb);
    return out;
  };
  std::string tmp = temp_path_for(path);
  try {
    switch (format) {
      case ImageFormat::kExr: write_exr(tmp, linear, exr_float32, display.space); break;
      case ImageFormat::kPng: display.identity() ? write_png(tmp, img) : write_png(tmp, shown()); break;
      case ImageFormat::kJpeg: display.identity() ? write_jpeg(tmp, img) : write_jpeg(tmp, shown()); break;
      case ImageFormat::kHdr: write_hdr(tmp, linear); break;
      case ImageFormat::kPfm: break;  // written above
    }
  } catch (const std::exception& e) {
    discard_file(tmp);
    throw std::runtime_error(fmt::format("{}: cannot write the image: {}", path, e.what()));
  }
  commit_file(tmp, path);
}

namespace {

// Reads the little-endian fields of a file's first bytes; its end is an InputError.
class FieldReader {
 public:
  FieldReader(const std::string& path) : m_path(path) {
    require_regular_file(path);
    m_in.open(path, std::ios::binary);
    std::error_code ec;
    m_size = fs::file_size(path, ec);
    if (!m_in || ec) throw InputError(fmt::format("{}: error: cannot open the image", path));
  }
  uint64_t size() const { return m_size; }
  uint64_t left() const { return m_size - m_pos; }
  template <class T>
  T get() {
    unsigned char b[sizeof(T)];
    bytes(b, sizeof b);
    std::make_unsigned_t<T> v = 0;
    for (size_t i = 0; i < sizeof b; ++i) v |= std::make_unsigned_t<T>(b[i]) << (8 * i);
    return T(v);
  }
  // A NUL-terminated string of at most 255 characters.
  std::string name() {
    std::string s;
    for (char c; (c = char(get<uint8_t>())) != 0;)
      if (s.size() == 255) fail("a header name is longer than 255 characters");
      else s += c;
    return s;
  }
  void skip(uint64_t n) {
    if (n > left()) fail("the header runs past the end of the file");
    m_in.seekg(std::streamoff(n), std::ios::cur);
    m_pos += n;
  }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(fmt::format("{}: error: not a valid OpenEXR file: {}", m_path, what)); }

 private:
  void bytes(unsigned char* out, size_t n) {
    if (n > left() || !m_in.read(reinterpret_cast<char*>(out), std::streamsize(n))) fail("the header runs past the end of the file");
    m_pos += n;
  }
  const std::string& m_path;
  std::ifstream m_in;
  uint64_t m_size = 0, m_pos = 0;
};

// A name from a file for a message: bytes outside printable ASCII as \xNN.
std::string printable(const std::string& s) {
  std::string out;
  for (unsigned char c : s) out += c >= 0x20 && c < 0x7f ? std::string(1, char(c)) : fmt::format("\\x{:02x}", c);
  return out;
}

// The bytes OpenEXR (3.1) reads for an attribute of a type of fixed size, or 0.
uint64_t exr_fixed_size(const std::string& type) {
  static constexpr std::pair<std::string_view, uint64_t> kSizes[] = {
      {"box2i", 16}, {"box2f", 16}, {"chromaticities", 32}, {"compression", 1}, {"double", 8},
      {"envmap", 1}, {"float", 4}, {"int", 4}, {"keycode", 28}, {"lineOrder", 1}, {"m33f", 36},
      {"m33d", 72}, {"m44f", 64}, {"m44d", 128}, {"rational", 8}, {"tiledesc", 9}, {"timecode", 8},
      {"v2i", 8}, {"v2f", 8}, {"v2d", 16}, {"v3i", 12}, {"v3f", 12}, {"v3d", 24}, {"deepImageState", 1}};
  for (auto [name, size] : kSizes)
    if (type == name) return size;
  return 0;
}

}  // namespace

void check_exr_header(const std::string& path, long max_side, long max_pixels, long max_pixels_per_byte) {
  FieldReader r(path);
  if (r.get<uint32_t>() != 20000630) r.fail("the magic number is missing");
  const uint32_t version = r.get<uint32_t>();
  const bool multipart = version & 0x1000, single_tiled = version & 0x200;
  for (int part = 0;; ++part) {
    std::string name = r.name();
    if (name.empty() && part > 0) break;  // the empty header that ends a multi-part file
    int32_t box[4] = {0, 0, -1, -1};
    uint32_t tile[2] = {0, 0};
    bool has_window = false, tiled = single_tiled;
    for (; !name.empty(); name = r.name()) {
      std::string type = r.name();
      int32_t size = r.get<int32_t>();
      if (size < 0 || uint64_t(size) > r.left())
        r.fail(fmt::format("the attribute \"{}\" claims {} bytes, more than the file has after it", printable(name), size));
      // OpenEXR reads a channel list up to its empty name and the types of fixed size by their
      // type, whatever the size says: the walk follows it, to stay where OpenEXR will be.
      if (type == "chlist") {
        while (!r.name().empty()) r.skip(16);
      } else if (name == "dataWindow" && type == "box2i") {
        for (int32_t& v : box) v = r.get<int32_t>();
        has_window = true;
      } else if (name == "tiles" && type == "tiledesc") {
        tile[0] = r.get<uint32_t>();
        tile[1] = r.get<uint32_t>();
        r.skip(1);
        tiled = true;
      } else if (name == "chunkCount" && type == "int") {
        int32_t chunks = r.get<int32_t>();
        if (chunks < 0 || uint64_t(chunks) * 8 > r.size()) r.fail(fmt::format("{} chunks do not fit in the file", chunks));
      } else {
        uint64_t fixed = exr_fixed_size(type);
        r.skip(fixed > 0 ? fixed : uint64_t(size));
      }
    }
    if (!has_window) r.fail("the header has no data window");
    int64_t w = int64_t(box[2]) - box[0] + 1, h = int64_t(box[3]) - box[1] + 1;
    if (w <= 0 || h <= 0 || w > max_side || h > max_side || w * h > max_pixels)
      throw InputError(fmt::format("{}: error: the image's size {}x{} is out of range (at most {} a side, {} pixels)", path, w, h, max_side, max_pixels));
    // OpenEXR allocates the image's chunk offsets, and its callers the pixels, from these sizes
    // alone; no lossless compression of OpenEXR packs more than about 1000 bytes into one.
    if (uint64_t(w * h) > uint64_t(max_pixels_per_byte) * r.size())
      throw InputError(fmt::format("{}: error: a file of {} bytes cannot hold a {}x{} image (is it truncated?)", path, r.size(), w, h));
    if (tiled) {
      if (tile[0] == 0 || tile[1] == 0) r.fail("a tile size is 0");
      uint64_t tiles = uint64_t((w + tile[0] - 1) / tile[0]) * uint64_t((h + tile[1] - 1) / tile[1]);
      if (tiles * 8 > r.size()) r.fail(fmt::format("the offsets of its {} tiles do not fit in the file", tiles));
    }
    if (!multipart) break;
  }
}

namespace {

// Alpha is a coverage: clamped to [0, 1] (NaN to 0), and dropped when it is 1 everywhere.
Image finish_alpha(Image img) {
  bool opaque = true;
  for (float& a : img.alpha) {
    a = a >= 1 ? 1.0f : a > 0 ? a : 0.0f;
    opaque = opaque && a == 1;
  }
  if (opaque) img.alpha.clear();
  return img;
}

// Luminance and subsampled chroma (Y, RY, BY: OpenEXR's "YC" images, always halves): OpenEXR's
// RGBA interface turns them back into RGB with the file's chromaticities, filtering the chroma.
void read_exr_luminance_chroma(const std::string& path, Image& img) {
  Imf::RgbaInputFile file(path.c_str());
  Imath::Box2i dw = file.dataWindow();
  const size_t w = size_t(img.width);
  std::vector<Imf::Rgba> px(w * size_t(img.height));
  // The buffer's origin is the data window's (0, 0): moved in integer arithmetic, as
  // Slice::Make does, since the window may start anywhere.
  const intptr_t origin = intptr_t(dw.min.x) + intptr_t(dw.min.y) * intptr_t(w);
  auto* base = reinterpret_cast<Imf::Rgba*>(reinterpret_cast<uintptr_t>(px.data()) - uintptr_t(origin) * sizeof(Imf::Rgba));
  file.setFrameBuffer(base, 1, w);
  file.readPixels(dw.min.y, dw.max.y);
  const bool has_alpha = file.channels() & Imf::WRITE_A;
  if (has_alpha) img.alpha.assign(px.size(), 1.0f);
  for (size_t i = 0; i < px.size(); ++i) {
    img.rgb[3 * i] = float(px[i].r);
    img.rgb[3 * i + 1] = float(px[i].g);
    img.rgb[3 * i + 2] = float(px[i].b);
    if (has_alpha) img.alpha[i] = float(px[i].a);
  }
}

// The colours of an image whose chromaticities attribute names other primaries or another white
// than sRGB's, as linear sRGB: through XYZ, the file's white adapted to D65 (Bradford), so that
// its white stays white, as a colour space's reflectances do (io/pbrt_spectrum.h). Y-only
// images are luminance, the same in every space.
void convert_chromaticities(const std::string& path, const Imf::Header& header, Image& img) {
  if (!Imf::hasChromaticities(header)) return;
  const Imf::Chromaticities& c = Imf::chromaticities(header);
  const Imf::Chromaticities srgb;
  auto near = [](const Imath::V2f& a, const Imath::V2f& b) { return std::fabs(a.x - b.x) < 1e-4f && std::fabs(a.y - b.y) < 1e-4f; };
  if (near(c.red, srgb.red) && near(c.green, srgb.green) && near(c.blue, srgb.blue) && near(c.white, srgb.white)) return;
  RgbColorSpace cs{{c.red.x, c.red.y}, {c.green.x, c.green.y}, {c.blue.x, c.blue.y}, {c.white.x, c.white.y}};
  for (Vec2 p : {cs.r, cs.g, cs.b, cs.white})
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !(p.y != 0))
      throw InputError(fmt::format("{}: error: the image's chromaticities are not a colour space", path));
  const std::array<float, 9> m = to_linear_srgb_matrix(cs, false);
  for (float v : m)
    if (!std::isfinite(v) || std::fabs(v) > 1e6f)
      throw InputError(fmt::format("{}: error: the image's chromaticities are not a colour space (its primaries are degenerate)", path));
  for (size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
    const float r = img.rgb[i], g = img.rgb[i + 1], b = img.rgb[i + 2];
    img.rgb[i] = m[0] * r + m[1] * g + m[2] * b;
    img.rgb[i + 1] = m[3] * r + m[4] * g + m[5] * b;
    img.rgb[i + 2] = m[6] * r + m[7] * g + m[8] * b;
  }
}

}  // namespace

Image read_exr(const std::string& path) {
  // A Y channel of halves at deflate's best (1032:1) packs about 500 pixels into a byte.
  check_exr_header(path, 65536, 1l << 28, 2048);
  try {
    Imf::InputFile file(path.c_str());
    Imath::Box2i dw = file.header().dataWindow();
    long w = long(dw.max.x) - dw.min.x + 1, h = long(dw.max.y) - dw.min.y + 1;
    Image img;
    img.width = int(w);
    img.height = int(h);
    img.rgb.assign(size_t(w * h * 3), 0.0f);
    const Imf::ChannelList& ch = file.header().channels();
    bool has_rgb = ch.findChannel("R") && ch.findChannel("G") && ch.findChannel("B");
    bool has_y = ch.findChannel("Y") != nullptr;
    if (!has_rgb && !has_y) throw InputError(fmt::format("{}: error: the image has no R, G, B or Y channels", path));
    if (!has_rgb && (ch.findChannel("RY") || ch.findChannel("BY"))) {
      read_exr_luminance_chroma(path, img);
      convert_chromaticities(path, file.header(), img);
      return finish_alpha(std::move(img));
    }
    Imf::FrameBuffer fb;
    size_t xs = 3 * sizeof(float), ys = xs * size_t(w);
    // Slice::Make shifts the buffer to the data window's origin in integer arithmetic: the
    // window may start anywhere, and a pointer moved outside its array is undefined behaviour.
    float* data = img.rgb.data();
    if (has_rgb) {
      const char* names[3] = {"R", "G", "B"};
      for (int c = 0; c < 3; ++c) fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, data + c, dw, xs, ys));
    } else {
      fb.insert("Y", Imf::Slice::Make(Imf::FLOAT, data, dw, xs, ys));
    }
    const bool has_alpha = ch.findChannel("A") != nullptr;
    if (has_alpha) {
      img.alpha.assign(size_t(w * h), 1.0f);
      fb.insert("A", Imf::Slice::Make(Imf::FLOAT, img.alpha.data(), dw, sizeof(float), sizeof(float) * size_t(w)));
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    if (!has_rgb)
      for (size_t i = 0; i < size_t(w * h); ++i) img.rgb[3 * i + 1] = img.rgb[3 * i + 2] = img.rgb[3 * i];
    else
      convert_chromaticities(path, file.header(), img);
    return finish_alpha(std::move(img));
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: error: cannot read the EXR image: {}", path, e.what()));
  }
}

}  // namespace tray
