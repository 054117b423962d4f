#include "render/distributed.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#ifdef TRAY_HAVE_MPI
#include <mpi.h>
#endif

namespace tray {

std::string rank_file(const std::string& path, int rank) {
  std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + ".rank" + std::to_string(rank) + p.extension().string())).string();
}

std::string rank_set_of(const std::string& path) {
  std::filesystem::path p(path);
  const std::string stem = p.stem().string();
  const size_t dot = stem.rfind(".rank");
  if (dot == std::string::npos || dot + 5 == stem.size() || stem.find_first_not_of("0123456789", dot + 5) != std::string::npos)
    return "";
  return (p.parent_path() / (stem.substr(0, dot) + p.extension().string())).string();
}

void split_samples(uint64_t begin, uint64_t end, int rank, int size, uint64_t& b, uint64_t& e) {
  uint64_t n = end - begin, base = n / uint64_t(size), extra = n % uint64_t(size);
  uint64_t r = uint64_t(rank);
  b = begin + r * base + std::min(r, extra);
  e = b + base + (r < extra ? 1 : 0);
}

#ifdef TRAY_HAVE_MPI

namespace {
// Exact sums and counts travel as 128-bit integers, two 64-bit words each, and are added with
// wrap-around: two's complement gives the bits of the signed sums.
void add_words(void* in, void* inout, int* len, MPI_Datatype*) {
  auto* a = static_cast<const uint64_t*>(in);
  auto* b = static_cast<uint64_t*>(inout);
  for (int i = 0; i < *len; ++i) {
    uint128_t s = ((uint128_t(a[2 * i + 1]) << 64) | a[2 * i]) + ((uint128_t(b[2 * i + 1]) << 64) | b[2 * i]);
    b[2 * i] = uint64_t(s);
    b[2 * i + 1] = uint64_t(s >> 64);
  }
}

// Adds every rank's n values into rank 0's, in place. A 128-bit integer is, on x86-64, its low
// word then its high word: the layout add_words reads.
static_assert(std::endian::native == std::endian::little && sizeof(uint128_t) == 16 && sizeof(ExactSum) == 16);
void reduce_to_root(const Distributed& d, void* values, size_t n) {
  MPI_Datatype type;
  MPI_Type_contiguous(16, MPI_BYTE, &type);
  MPI_Type_commit(&type);
  MPI_Op op;
  MPI_Op_create(&add_words, /*commute=*/1, &op);
  // In chunks (64 MiB), so that no message exceeds an int's count and the receiving buffer
  // stays small.
  const size_t chunk = size_t(1) << 22;
  std::vector<uint64_t> recv(d.rank == 0 ? 2 * std::min(chunk, n) : 0);
  auto* words = static_cast<uint64_t*>(values);
  for (size_t off = 0; off < n; off += chunk) {
    const size_t len = std::min(chunk, n - off);
    MPI_Reduce(words + 2 * off, d.rank == 0 ? recv.data() : nullptr, int(len), type, op, 0, MPI_COMM_WORLD);
    if (d.rank == 0) std::memcpy(words + 2 * off, recv.data(), 16 * len);
  }
  MPI_Op_free(&op);
  MPI_Type_free(&type);
}
}  // namespace

bool built_with_mpi() { return true; }

Distributed distributed_init(int* argc, char*** argv) {
  int inited = 0;
  MPI_Initialized(&inited);
  if (!inited) MPI_Init(argc, argv);
  Distributed d;
  MPI_Comm_rank(MPI_COMM_WORLD, &d.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &d.size);
  return d;
}

void distributed_finalize() {
  int inited = 0, finalized = 0;
  MPI_Initialized(&inited);
  MPI_Finalized(&finalized);
  if (inited && !finalized) MPI_Finalize();
}

Agreement agree_to_start(const Distributed& d, bool ok, uint64_t value, uint64_t error, bool* same_as_rank0) {
  if (same_as_rank0) *same_as_rank0 = false;
  if (!d.active()) return ok ? Agreement::kStart : Agreement::kFailed;
  // MIN of (value, ok) and MAX of (value, !ok): a failure anywhere shows in the maximum.
  uint64_t lo[2] = {value, ok ? 1u : 0u}, hi[2] = {value, ok ? 0u : 1u}, mn[2], mx[2];
  MPI_Allreduce(lo, mn, 2, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(hi, mx, 2, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
  // Rank 0's outcome and error, for the others to compare with theirs.
  uint64_t first[2] = {ok ? 1u : 0u, error};
  MPI_Bcast(first, 2, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  if (same_as_rank0) *same_as_rank0 = !ok && first[0] == 0 && first[1] == error;
  if (mx[1] != 0) return Agreement::kFailed;
  return mn[0] == mx[0] ? Agreement::kStart : Agreement::kDiffer;
}

void abort_all_ranks(int status) {
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, status);
  std::abort();  // MPI_Abort does not return
}

void reduce_films(const Distributed& d, Film& film, AovFilm* accounts) {
  if (!d.active()) return;
  // Per pixel: the three colour sums, the squared-luminance sum, the count.
  constexpr int kValues = 5;
  const size_t n = film.pixels().size();
  std::vector<uint128_t> values(n * kValues);
  for (size_t i = 0; i < n; ++i) {
    const FilmPixel& p = film.pixels()[i];
    for (int c = 0; c < 3; ++c) values[i * kValues + c] = uint128_t(p.sum[c].v);
    values[i * kValues + 3] = uint128_t(p.sum_sq.v);
    values[i * kValues + 4] = p.count;
  }
  reduce_to_root(d, values.data(), values.size());
  if (d.rank == 0) {
    for (size_t i = 0; i < n; ++i) {
      FilmPixel& p = film.pixels()[i];
      for (int c = 0; c < 3; ++c) p.sum[c].v = int128_t(values[i * kValues + c]);
      p.sum_sq.v = int128_t(values[i * kValues + 3]);
      p.count = uint64_t(values[i * kValues + 4]);
    }
  }
  // The accounts' sums are 128-bit integers already: reduced where they lie.
  if (accounts) reduce_to_root(d, accounts->sums().data(), accounts->sums().size());
}

uint64_t reduce_sum(const Distributed& d, uint64_t v) {
  if (!d.active()) return v;
  uint64_t s = 0;
  MPI_Reduce(&v, &s, 1, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
  return s;
}

#else

bool built_with_mpi() { return false; }
Distributed distributed_init(int*, char***) { return {}; }
void distributed_finalize() {}
Agreement agree_to_start(const Distributed&, bool ok, uint64_t, uint64_t, bool* same_as_rank0) {
  if (same_as_rank0) *same_as_rank0 = false;
  return ok ? Agreement::kStart : Agreement::kFailed;
}
void abort_all_ranks(int status) { std::exit(status); }
void reduce_films(const Distributed&, Film&, AovFilm*) {}
uint64_t reduce_sum(const Distributed&, uint64_t v) { return v; }

#endif

}  // namespace tray
