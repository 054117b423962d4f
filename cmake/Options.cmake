# Build options shared by every target of tray.
option(TRAY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TRAY_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(TRAY_SIMD "Build for the x86-64-v3 (AVX2/FMA) baseline; OFF gives the portable scalar build" ON)
set(TRAY_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

add_library(tray_options INTERFACE)
target_compile_options(tray_options INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
# No silent fused multiply-adds: the watertight triangle test needs its edge functions rounded
# the same way for both triangles of an edge, and the x86-64-v3 and scalar builds then give the
# same bits.
target_compile_options(tray_options INTERFACE -ffp-contract=off)
# tray never reads errno: square roots and the like compile to single instructions.
target_compile_options(tray_options INTERFACE -fno-math-errno)
if(TRAY_SIMD AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  # The release baseline: x86-64-v3 (Haswell and later). Never -march=native.
  target_compile_options(tray_options INTERFACE -march=x86-64-v3)
  target_compile_definitions(tray_options INTERFACE TRAY_SIMD_AVX2=1)
endif()
# Profile-guided optimisation, in two builds of the same directory (scripts/release): an
# instrumented build ("generate") whose runs write a profile to TRAY_PGO_DIR, then the release
# ("use") compiled with it. The profile only moves code and decides inlining and unrolling;
# floating point is untouched (no contraction, above), so the images are the same bits.
set(TRAY_PGO "" CACHE STRING "Profile-guided optimisation: generate or use (scripts/release runs both)")
set(TRAY_PGO_DIR "${CMAKE_BINARY_DIR}/pgo-profile" CACHE PATH "Where the PGO profile is written and read")
if(TRAY_PGO STREQUAL "generate")
  # Atomic counters: the scene's preparation (the BVH's build, for one) runs on every core
  # whatever the render's --threads, and counters raced on by two threads make a profile that
  # the "use" build rejects as inconsistent.
  target_compile_options(tray_options INTERFACE -fprofile-generate -fprofile-update=atomic "-fprofile-dir=${TRAY_PGO_DIR}")
  target_link_options(tray_options INTERFACE -fprofile-generate)
elseif(TRAY_PGO STREQUAL "use")
  # Code the training never ran is optimised as usual, not for size; files without a profile
  # (the tests, say) are no reason to warn.
  target_compile_options(tray_options INTERFACE -fprofile-use "-fprofile-dir=${TRAY_PGO_DIR}"
                         -fprofile-partial-training -Wno-missing-profile)
elseif(NOT TRAY_PGO STREQUAL "")
  message(FATAL_ERROR "TRAY_PGO is '${TRAY_PGO}': expected generate, use or nothing")
endif()
if(TRAY_SANITIZE)
  target_compile_options(tray_options INTERFACE -fsanitize=${TRAY_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(tray_options INTERFACE -fsanitize=${TRAY_SANITIZE})
endif()

# Intel Embree 3 as an optional accelerator ("embree"): used when found, skipped otherwise.
option(TRAY_WITH_EMBREE "Build the Embree accelerator when Embree 3 is found" ON)
set(TRAY_HAVE_EMBREE OFF)
if(TRAY_WITH_EMBREE)
  find_package(embree 3 CONFIG QUIET)
  if(embree_FOUND)
    set(TRAY_HAVE_EMBREE ON)
    message(STATUS "Embree ${embree_VERSION}: the embree accelerator is built")
  else()
    message(STATUS "Embree 3 not found: the embree accelerator is left out")
  endif()
endif()
