cmake_minimum_required(VERSION 3.22)
project(formsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The modules are static libraries that also go into libformsim.so (src/api).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(FORMSIM_WERROR "Treat warnings as errors" OFF)
option(FORMSIM_BUILD_TESTS "Build the tests" ON)
option(FORMSIM_BUILD_BENCHMARKS "Build the benchmarks" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Warnings for our own targets only (third-party headers are included as SYSTEM).
add_library(formsim_warnings INTERFACE)
target_compile_options(formsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                  -Wno-sign-conversion)
if(FORMSIM_WERROR)
  target_compile_options(formsim_warnings INTERFACE -Werror)
endif()

# Sanitizers (scripts/ci-sanitizers): e.g. -DFORMSIM_SANITIZE=address,undefined adds them to the
# compile and link of every target built here (the project's libraries, tests, app, benchmarks).
# UB is fatal, so that a finding fails the test that hit it instead of scrolling by.
set(FORMSIM_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list (e.g. address,undefined)")
if(FORMSIM_SANITIZE)
  add_compile_options(-fsanitize=${FORMSIM_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${FORMSIM_SANITIZE})
  # GCC 12 with ASan gives false -Wmaybe-uninitialized inside libstdc++'s <regex> (GCC's manual:
  # sanitizers can make that warning wrong), which FORMSIM_WERROR would make fatal.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

# libFuzzer targets under fuzz/ (scripts/ci-fuzz); needs clang (CC=clang CXX=clang++). The
# libraries get coverage instrumentation and ASan+UBSan; each fuzzer links libFuzzer's main.
option(FORMSIM_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
if(FORMSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FORMSIM_FUZZ=ON needs clang: CC=clang CXX=clang++ cmake ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Bullet REQUIRED)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/FormsimOpenCV.cmake)
find_package(assimp REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(yaml-cpp REQUIRED)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Where the binaries find the project's data (models, worlds) when run from the build tree.
set(FORMSIM_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(src)
add_subdirectory(python)

if(FORMSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(FORMSIM_FUZZ)
  add_subdirectory(fuzz)
endif()

if(FORMSIM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/FormsimInstall.cmake)
