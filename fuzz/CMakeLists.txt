# libFuzzer harnesses, one per parser, over the tray library built with the same sanitizers.
# A project of its own because it needs clang (-fsanitize=fuzzer); scripts/fuzz configures it:
#   CXX=clang++ cmake -S fuzz -B build-fuzz -G Ninja && cmake --build build-fuzz
cmake_minimum_required(VERSION 3.20)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/../CMakeLists.txt tray_project_line REGEX "^project\\(tray ")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" tray_version "${tray_project_line}")
project(tray_fuzz VERSION ${tray_version} LANGUAGES CXX)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang (libFuzzer): configure with CXX=clang++")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# The library as the main build makes it, with the sanitizers on and the coverage
# instrumentation libFuzzer steers by; no tests, benchmarks or Embree.
set(TRAY_SANITIZE "address,undefined" CACHE STRING "Sanitizers to build with")
set(TRAY_WITH_EMBREE OFF CACHE BOOL "Build the Embree accelerator when Embree 3 is found")
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/../cmake)
include(Options)
target_compile_options(tray_options INTERFACE -fsanitize=fuzzer-no-link)

find_package(TBB REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(ZLIB REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_path(NANOVDB_INCLUDE_DIR nanovdb/NanoVDB.h REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../src ${CMAKE_CURRENT_BINARY_DIR}/src)

# scene_json.cpp spells an internal key "\x01default", whose hex escape runs on into "defa":
# GCC warns and keeps the low byte, clang refuses to compile it. Until the source spells it
# "\x01" "default", the fuzz build compiles a copy of it that does.
set(scene_json_cpp ${CMAKE_CURRENT_SOURCE_DIR}/../src/io/scene_json.cpp)
file(READ ${scene_json_cpp} scene_json_text)
string(FIND "${scene_json_text}" "\\x01default" bad_escape)
if(bad_escape GREATER -1)
  string(REPLACE "\\x01default" "\\x01\" \"default" scene_json_text "${scene_json_text}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/scene_json_fixed.cpp.in "${scene_json_text}")
  configure_file(${CMAKE_CURRENT_BINARY_DIR}/scene_json_fixed.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/scene_json_fixed.cpp COPYONLY)
  get_target_property(tray_sources tray_lib SOURCES)
  list(TRANSFORM tray_sources REPLACE ".*/io/scene_json\\.cpp$" ${CMAKE_CURRENT_BINARY_DIR}/scene_json_fixed.cpp)
  set_property(TARGET tray_lib PROPERTY SOURCES ${tray_sources})
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${scene_json_cpp})

# fuzz_<name> from <name>_fuzz.cpp; its seed corpus is corpus/<name>/.
set(TRAY_FUZZERS scene_json obj ply gzip image film vol nvdb tensor)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../src/io/scene_pbrt.h)
  list(APPEND TRAY_FUZZERS scene_pbrt)
endif()
foreach(name ${TRAY_FUZZERS})
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_link_libraries(fuzz_${name} PRIVATE tray_lib)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE TRAY_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
endforeach()
