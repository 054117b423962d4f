// Rendering on several processes with MPI (when tray is built with Open MPI): every rank loads
// the scene and renders a disjoint block of every pixel's sample indices; the exact sums of
// all ranks are added on rank 0 (render/exact_sum.h makes the result independent of the
// number of ranks), which writes every output. Without MPI the functions describe one process.
#pragma once
#include <cstdint>
#include <string>

#include "render/aov_film.h"
#include "render/film.h"

namespace tray {

struct Distributed {
  int rank = 0, size = 1;
  bool active() const { return size > 1; }
};

// Initialises MPI if tray was built with it and the program was started by mpirun (or always,
// when built with MPI); returns this process's rank and the number of ranks.
Distributed distributed_init(int* argc, char*** argv);
void distributed_finalize();
bool built_with_mpi();

// The block of [begin, end) that `rank` of `size` renders: the blocks are contiguous, in rank
// order, and differ in length by at most one sample.
void split_samples(uint64_t begin, uint64_t end, int rank, int size, uint64_t& my_begin, uint64_t& my_end);

// Called once by every rank when its set-up has ended, well (ok) or not: kStart when every
// rank's set-up succeeded and all passed the same value (a scene hash, say), kFailed when one
// failed (it reports why), kDiffer when the values differ. Being the only collective call
// before rendering, it lets ranks that fail alone (a damaged checkpoint of their own) stop
// every rank instead of leaving them waiting. A rank that failed passes a hash of its error
// message as `error`; *same_as_rank0 then tells whether rank 0 failed with the same message,
// so that an error common to every rank is printed once, by rank 0.
enum class Agreement { kStart, kFailed, kDiffer };
Agreement agree_to_start(const Distributed& d, bool ok, uint64_t value, uint64_t error = 0, bool* same_as_rank0 = nullptr);

// Ends the processes of every rank with `status`: for a failure on one rank once the others
// have gone on to where they wait for it.
[[noreturn]] void abort_all_ranks(int status);

// The file of `rank` in a set of per-rank files named after `path`: "ck.exr" -> "ck.rank2.exr".
std::string rank_file(const std::string& path, int rank);
// The set's name when `path` names a rank's file ("ck.rank2.exr" -> "ck.exr"), else empty.
std::string rank_set_of(const std::string& path);

// Adds every rank's film (and, when given, its separate accounts) into rank 0's; other ranks'
// films are left as they were.
void reduce_films(const Distributed& d, Film& film, AovFilm* accounts = nullptr);

// Sums a counter over the ranks (to rank 0).
uint64_t reduce_sum(const Distributed& d, uint64_t v);

}  // namespace tray
