cmake_minimum_required(VERSION 3.22)
project(formsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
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

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Bullet REQUIRED)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/FormsimOpenCV.cmake)
find_package(assimp REQUIRED)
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

if(FORMSIM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
