cmake_minimum_required(VERSION 3.20)
project(walkthrough VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Floating point as written: no fused multiply-add contraction (GCC contracts by default
# wherever the ISA has FMA), so that every build gives the same frames, whatever ISA it
# targets.
add_compile_options(-ffp-contract=off)
# The machine's own ISA (tools/setup.sh turns it on; off for portable packages). With
# contraction off the frames are bit for bit those of a baseline x86-64 build.
option(WT_NATIVE "Build for the CPU of this machine (-march=native)" OFF)
if(WT_NATIVE)
  add_compile_options(-march=native)
endif()
option(WT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# GCC 12 reports a false -Wrestrict inside std::string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
if(WT_SANITIZE)
  # Undefined behaviour aborts the test, as an address error does. GCC's
  # -Wmaybe-uninitialized misfires inside the standard library under the sanitizers.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()
option(WT_TSAN "Build with ThreadSanitizer (the stream's tests: tools/run-tsan-tests.sh)" OFF)
if(WT_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -Wno-tsan)
  add_link_options(-fsanitize=thread)
endif()

find_package(embree 3 REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)

# Every library shares the project root as include root: #include "engine/scene/camera.hpp".
function(wt_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

add_subdirectory(budgets)
add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(tools)

option(WT_BUILD_TESTS "Build the GoogleTest suites" ON)
if(WT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# libFuzzer targets for the readers (tools/fuzz); not part of the default build. Needs
# clang and libclang-rt-14-dev: CC=clang CXX=clang++ cmake -DWT_FUZZ=ON -B build-fuzz
option(WT_FUZZ "Build the libFuzzer targets in tools/fuzz (clang only)" OFF)
if(WT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WT_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  add_subdirectory(tools/fuzz)
endif()
