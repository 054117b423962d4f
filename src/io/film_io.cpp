#include "io/film_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <fmt/core.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "io/atomic_file.h"
#include "io/image_io.h"

namespace tray {

namespace {

// Version 2 keeps the squared-luminance sum exact; version 1 films (a double) are still read.
constexpr const char* kFormat = "tray-film 2";
constexpr const char* kFormatV1 = "tray-film 1";
// Per pixel: 4 sums (RGB, squared luminance) x 4 words, the count as 2 words. Version 1: the
// squared-luminance sum was a double's bits, 2 words after the count.
constexpr int kWords = 18, kWordsV1 = 16;
// The separate accounts (render/aov_film.h), when the film keeps them: 4 words a sum.
constexpr int kAccountWords = 4 * AovFilm::kChannels;
// The largest film (as the largest render), and the most pixels a byte of the file may hold:
// read_film allocates at most 8 bytes for every byte a pixel takes in the file before
// compression (72 bytes of sums and counts, 304 more with the accounts), and deflate packs at
// most 1032 bytes into one.
constexpr long kMaxSide = 16384, kMaxPixels = 1l << 27, kMaxPixelsPerByte = 64, kMaxPixelsPerByteWithAccounts = 4;

std::string word_channel(int w) { return fmt::format("tray.w{:02}", w); }
std::string account_channel(int w) { return fmt::format("tray.a{:02}", w); }

// Adds `count` UINT channels, named by `name(k)`, to a frame buffer whose pixels hold `count`
// interleaved words each, rows of `width` pixels.
template <typename Name>
void insert_words(Imf::FrameBuffer& fb, std::vector<uint32_t>& words, int count, long width, Name name) {
  char* base = reinterpret_cast<char*>(words.data());
  const size_t stride = size_t(count) * sizeof(uint32_t);
  for (int k = 0; k < count; ++k) fb.insert(name(k), Imf::Slice(Imf::UINT, base + k * sizeof(uint32_t), stride, stride * size_t(width)));
}

void pack_sum(const ExactSum& s, uint32_t* out) {
  uint128_t v = static_cast<uint128_t>(s.v);
  for (int k = 0; k < 4; ++k) out[k] = uint32_t(v >> (32 * k));
}

ExactSum unpack_sum(const uint32_t* in) {
  uint128_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 32) | in[k];
  return ExactSum{static_cast<int128_t>(v)};
}

void pack(const FilmPixel& p, uint32_t* out) {
  for (int c = 0; c < 3; ++c) pack_sum(p.sum[c], out + 4 * c);
  out[12] = uint32_t(p.count);
  out[13] = uint32_t(p.count >> 32);
  pack_sum(p.sum_sq, out + 14);
}

// False when a version 1 film's squared-luminance sum is not a finite number >= 0.
bool unpack(const uint32_t* in, bool v1, FilmPixel& p) {
  for (int c = 0; c < 3; ++c) p.sum[c] = unpack_sum(in + 4 * c);
  p.count = uint64_t(in[12]) | (uint64_t(in[13]) << 32);
  if (!v1) {
    p.sum_sq = unpack_sum(in + 14);
    return true;
  }
  uint64_t bits = uint64_t(in[14]) | (uint64_t(in[15]) << 32);
  double sq;
  std::memcpy(&sq, &bits, 8);
  if (!std::isfinite(sq) || sq < 0) return false;
  // Samples beyond the exact sum's range are clamped, as a render now clamps them.
  sq = std::min(sq, double(p.count) * ExactSum::kMaxValue);
  p.sum_sq.v = int128_t(std::nearbyint(sq * ExactSum::kScale));
  return true;
}

// The checksum finds damage, not a film made to hold sums no render makes, which merging or
// resuming would overflow: a render gives a pixel at most 2^24 samples, each adding at most
// ExactSum::kMaxValue in magnitude to each sum.
bool within(const ExactSum& s, uint64_t count) {
  const int128_t bound = int128_t(count) * int128_t(ExactSum::kMaxValue * ExactSum::kScale + 1);
  return s.v <= bound && s.v >= -bound;
}

bool plausible(const FilmPixel& p) {
  if (p.count > kMaxFilmSamples || p.sum_sq.v < 0 || !within(p.sum_sq, p.count)) return false;
  for (const ExactSum& s : p.sum)
    if (!within(s, p.count)) return false;
  return true;
}

uint64_t checksum(const std::vector<uint32_t>& words, uint64_t h = 0x7261797472617931ull) {
  for (size_t i = 0; i < words.size(); i += 2)
    h = hash_combine(h, uint64_t(words[i]) | (i + 1 < words.size() ? uint64_t(words[i + 1]) << 32 : 0));
  return h;
}

std::string attr(const Imf::Header& h, const char* name, const std::string& file) {
  const auto* a = h.findTypedAttribute<Imf::StringAttribute>(name);
  if (!a) throw InputError(located(file, 0, fmt::format("not a tray film: the attribute {} is missing", name)));
  return a->value();
}

uint64_t to_u64(const std::string& s, const char* name, const std::string& file) {
  try {
    size_t n;
    unsigned long long v = std::stoull(s, &n, 16);
    if (n != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::logic_error&) {
    throw InputError(located(file, 0, fmt::format("the attribute {} is not a number: \"{}\"", name, s)));
  }
}

}  // namespace

void write_film(const std::string& path, const Film& film, const FilmInfo& info, const AovFilm* accounts) {
  const int w = film.width(), h = film.height();
  const size_t n = size_t(w) * h;
  std::vector<uint32_t> words(n * kWords);
  for (size_t i = 0; i < n; ++i) pack(film.pixels()[i], &words[i * kWords]);
  std::vector<uint32_t> account_words;
  if (accounts) {
    if (accounts->width() != w || accounts->height() != h) throw std::invalid_argument("write_film: the accounts' size differs from the film's");
    account_words.resize(n * kAccountWords);
    for (size_t i = 0; i < n * AovFilm::kChannels; ++i) pack_sum(accounts->sums()[i], &account_words[4 * i]);
  }
  std::vector<float> rgb = film.mean_rgb();

  Imf::Header header(w, h);
  header.compression() = Imf::ZIP_COMPRESSION;
  header.insert("tray.format", Imf::StringAttribute(kFormat));
  header.insert("tray.scene", Imf::StringAttribute(info.scene));
  header.insert("tray.scene_hash", Imf::StringAttribute(fmt::format("{:x}", info.scene_hash)));
  header.insert("tray.seed", Imf::StringAttribute(fmt::format("{:x}", info.seed)));
  header.insert("tray.sample_begin", Imf::StringAttribute(fmt::format("{:x}", info.sample_begin)));
  header.insert("tray.sample_end", Imf::StringAttribute(fmt::format("{:x}", info.sample_end)));
  header.insert("tray.settings", Imf::StringAttribute(info.settings));
  // A crop's place in its image; the pixels themselves start at (0, 0) of the file.
  if (film.is_crop() || film.x0() != 0 || film.y0() != 0)
    header.insert("tray.window", Imf::StringAttribute(fmt::format("{} {} {} {}", film.x0(), film.y0(), film.full_width(), film.full_height())));
  header.insert("tray.checksum", Imf::StringAttribute(fmt::format("{:x}", checksum(account_words, checksum(words)))));
  const char* names[3] = {"R", "G", "B"};
  for (const char* c : names) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
  for (int k = 0; k < kWords; ++k) header.channels().insert(word_channel(k), Imf::Channel(Imf::UINT));
  if (accounts)
    for (int k = 0; k < kAccountWords; ++k) header.channels().insert(account_channel(k), Imf::Channel(Imf::UINT));

  std::string tmp = temp_path_for(path);
  try {
    Imf::OutputFile file(tmp.c_str(), header);
    Imf::FrameBuffer fb;
    char* base = reinterpret_cast<char*>(rgb.data());
    for (int c = 0; c < 3; ++c)
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), 3 * sizeof(float), 3 * sizeof(float) * size_t(w)));
    insert_words(fb, words, kWords, w, word_channel);
    if (accounts) insert_words(fb, account_words, kAccountWords, w, account_channel);
    file.setFrameBuffer(fb);
    file.writePixels(h);
  } catch (const std::exception& e) {
    discard_file(tmp);
    throw std::runtime_error(fmt::format("{}: cannot write: {}", path, e.what()));
  }
  commit_file(tmp, path);
}

bool is_film_file(const std::string& path) {
  try {
    check_exr_header(path, kMaxSide, kMaxPixels, kMaxPixelsPerByte);
    Imf::InputFile file(path.c_str());
    return file.header().findTypedAttribute<Imf::StringAttribute>("tray.format") != nullptr;
  } catch (const std::exception&) {
    return false;
  }
}

Film read_film(const std::string& path, FilmInfo& info, AovFilm* accounts) {
  check_exr_header(path, kMaxSide, kMaxPixels, kMaxPixelsPerByte);
  try {
    Imf::InputFile file(path.c_str());
    const Imf::Header& hd = file.header();
    const std::string format = attr(hd, "tray.format", path);
    if (format != kFormat && format != kFormatV1)
      throw InputError(located(path, 0, "not a tray film of a version this tray reads"));
    const bool v1 = format == kFormatV1;
    const int nwords = v1 ? kWordsV1 : kWords;
    Imath::Box2i dw = hd.dataWindow();
    long w = long(dw.max.x) - dw.min.x + 1, h = long(dw.max.y) - dw.min.y + 1;
    if (dw.min.x != 0 || dw.min.y != 0 || w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide || w * h > kMaxPixels)
      throw InputError(located(path, 0, fmt::format("the film's size {}x{} is out of range", w, h)));
    info.scene = attr(hd, "tray.scene", path);
    info.scene_hash = to_u64(attr(hd, "tray.scene_hash", path), "tray.scene_hash", path);
    info.seed = to_u64(attr(hd, "tray.seed", path), "tray.seed", path);
    info.sample_begin = to_u64(attr(hd, "tray.sample_begin", path), "tray.sample_begin", path);
    info.sample_end = to_u64(attr(hd, "tray.sample_end", path), "tray.sample_end", path);
    info.settings = attr(hd, "tray.settings", path);
    uint64_t expected = to_u64(attr(hd, "tray.checksum", path), "tray.checksum", path);
    for (int k = 0; k < nwords; ++k) {
      const Imf::Channel* ch = hd.channels().findChannel(word_channel(k));
      if (!ch || ch->type != Imf::UINT) throw InputError(located(path, 0, "not a tray film: its sum channels are missing"));
    }
    // The accounts are there whole or not at all.
    int account_channels = 0;
    for (int k = 0; k < kAccountWords; ++k) {
      const Imf::Channel* ch = hd.channels().findChannel(account_channel(k));
      account_channels += ch && ch->type == Imf::UINT;
    }
    if (account_channels != 0 && (account_channels != kAccountWords || v1))
      throw InputError(located(path, 0, "the film is damaged: some of its account channels are missing"));
    info.accounts = account_channels != 0;
    const bool read_accounts = info.accounts;  // the checksum covers them: read whole either way
    size_t n = size_t(w) * size_t(h);
    if (read_accounts && n > uint64_t(kMaxPixelsPerByteWithAccounts) * std::filesystem::file_size(path))
      throw InputError(located(path, 0, fmt::format("a file of {} bytes cannot hold a {}x{} film with its accounts (is it truncated?)",
                                                    std::filesystem::file_size(path), w, h)));
    std::vector<uint32_t> words(n * size_t(nwords)), account_words(read_accounts ? n * kAccountWords : 0);
    Imf::FrameBuffer fb;
    insert_words(fb, words, nwords, w, word_channel);
    if (read_accounts) insert_words(fb, account_words, kAccountWords, w, account_channel);
    file.setFrameBuffer(fb);
    file.readPixels(0, int(h) - 1);
    if (checksum(account_words, checksum(words)) != expected)
      throw InputError(located(path, 0, "the film is damaged (its checksum does not match)"));
    Film film{int(w), int(h)};
    if (const auto* win = hd.findTypedAttribute<Imf::StringAttribute>("tray.window")) {
      const std::string& text = win->value();
      long v[4] = {-1, -1, -1, -1};
      const char *p = text.data(), *end = p + text.size();
      for (int k = 0; k < 4 && p < end; ++k) {
        auto r = std::from_chars(p, end, v[k]);
        if (r.ec != std::errc() || v[k] < 0 || v[k] > kMaxSide) v[k] = -1;
        p = r.ptr;
        if (k < 3 && p < end && *p == ' ') ++p;
      }
      const long x0 = v[0], y0 = v[1], fw = v[2], fh = v[3];
      if (p != end || x0 < 0 || y0 < 0 || fw < 0 || fh < 0 || fw * fh > kMaxPixels || x0 + w > fw || y0 + h > fh)
        throw InputError(located(path, 0, fmt::format("the film's window \"{}\" does not hold its {}x{} pixels", win->value(), w, h)));
      film.set_window(int(x0), int(y0), int(fw), int(fh));
    }
    auto damaged = [&](size_t i) {
      return InputError(located(path, 0, fmt::format("the film is damaged: pixel ({}, {}) holds sums that no render makes", i % size_t(w), i / size_t(w))));
    };
    for (size_t i = 0; i < n; ++i) {
      FilmPixel& p = film.pixels()[i];
      if (!unpack(&words[i * size_t(nwords)], v1, p) || !plausible(p)) throw damaged(i);
    }
    if (accounts) *accounts = AovFilm();
    if (read_accounts && accounts) {
      *accounts = AovFilm(int(w), int(h));
      for (size_t i = 0; i < n; ++i) {
        ExactSum* s = &accounts->sums()[i * AovFilm::kChannels];
        for (int c = 0; c < AovFilm::kChannels; ++c) {
          s[c] = unpack_sum(&account_words[i * kAccountWords + 4 * size_t(c)]);
          if (!within(s[c], film.pixels()[i].count)) throw damaged(i);
        }
      }
    }
    return film;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(located(path, 0, std::string("cannot read the film: ") + e.what()));
  }
}

}  // namespace tray
