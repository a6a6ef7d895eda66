cmake_minimum_required(VERSION 3.25)
# The version lives here and only here; core/version.h is generated from it.
project(RheoShape VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Shape control of rheological objects by multiple manipulators")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(RHEOSHAPE_WERROR "Treat warnings as errors" OFF)
option(RHEOSHAPE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(RHEOSHAPE_GUI "Build the Qt application" ON)
option(RHEOSHAPE_TESTS "Build the QtTest suite" ON)
option(RHEOSHAPE_BENCH "Build the Google Benchmark programs" ON)
option(RHEOSHAPE_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang++)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(RheoShapeWarnings)

if(RHEOSHAPE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt 2.7 REQUIRED CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
find_package(box2d 2.4 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(SUNDIALS 6 REQUIRED CONFIG)
# CAMD (SuiteSparse, beside KLU): the constrained ordering of core/split_lu.cpp's halves.
find_library(RHEOSHAPE_CAMD_LIBRARY NAMES camd REQUIRED)
find_package(Threads REQUIRED)  # core/split_lu.cpp factors two halves at once

configure_file(core/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/rheoshape/version.h @ONLY)

# Qt first: app/ links the ui library, whose icon resource needs Qt's imported targets in app/'s scope.
if(RHEOSHAPE_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Charts Svg SvgWidgets)
endif()
add_subdirectory(core)
add_subdirectory(app)
if(RHEOSHAPE_GUI)
  add_subdirectory(ui)
endif()
if(RHEOSHAPE_TESTS)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Test)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RHEOSHAPE_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
if(RHEOSHAPE_FUZZ)
  add_subdirectory(fuzz)
endif()
add_subdirectory(packaging)
