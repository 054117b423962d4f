// Partial film / checkpoint bytes -> read_film, as tray merge and tray render --resume read them.
#include "core/error.h"
#include "fuzz_input.h"
#include "io/film_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string path = tray::fuzz::write_file("fuzz.exr", tray::fuzz::as_text(data, size));
  tray::is_film_file(path);
  try {
    tray::FilmInfo info;
    tray::AovFilm accounts;
    tray::Film film = tray::read_film(path, info, &accounts);
    if (film.pixels().size() != size_t(film.width()) * size_t(film.height())) std::abort();
    if (info.accounts != !accounts.empty()) std::abort();
    if (info.accounts && accounts.sums().size() != film.pixels().size() * tray::AovFilm::kChannels) std::abort();
    film.mean_rgb();
  } catch (const tray::InputError&) {
  }
  return 0;
}
