cmake_minimum_required(VERSION 3.25)
project(latent VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(LATENT_WERROR "Treat warnings as errors" OFF)
option(LATENT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(LATENT_BUILD_TESTS "Build the unit tests" ON)
option(LATENT_BUILD_BENCH "Build the benchmarks" OFF)
option(LATENT_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(LATENT_BUILD_EXAMPLES "Build the examples" ON)
option(LATENT_BUILD_PYTHON "Build the Python package (pybind11, Debian's /usr/bin/python3)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

include(LatentWarnings)
include(LatentPch)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Ceres REQUIRED)
find_package(OpenMP REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Boost REQUIRED)

# One static library per module, so that the dependency direction of ARCHITECTURE.md is enforced by
# the linker (a module can only use what it links), plus the umbrella target latent::latent.
function(latent_module name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp")
  add_library(latent_${name} STATIC ${srcs})
  add_library(latent::${name} ALIAS latent_${name})
  target_include_directories(latent_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(latent_${name} PUBLIC ${ARG_DEPS})
  latent_set_warnings(latent_${name})
  latent_pch(latent_${name} lib ${LATENT_PCH_STD_HEADERS} ${LATENT_PCH_EIGEN_HEADERS})
endfunction()

latent_module(core DEPS Eigen3::Eigen Boost::boost OpenMP::OpenMP_CXX)
# ROS bags (docs/data.md): SQLite for ROS 2 .db3, libbz2 and liblz4 (frame format) for ROS 1 chunks.
find_package(SQLite3 REQUIRED)
find_package(BZip2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
latent_module(io DEPS latent::core nlohmann_json::nlohmann_json yaml-cpp ZLIB::ZLIB
  SQLite::SQLite3 BZip2::BZip2 PkgConfig::LZ4)
latent_module(process DEPS latent::core)
latent_module(variance DEPS latent::core)
latent_module(gmwm DEPS latent::process latent::variance Ceres::ceres)
latent_module(statespace DEPS latent::process fmt::fmt)
latent_module(nav DEPS latent::statespace latent::io fmt::fmt)
latent_module(calibrate DEPS latent::gmwm latent::io fmt::fmt)
latent_module(regression DEPS latent::gmwm fmt::fmt)
latent_module(report DEPS latent::core nlohmann_json::nlohmann_json)

# The report inlines the pinned Vega, Vega-Lite and vega-embed builds (web/package-lock.json) and its
# own page script and style (web/report.*): they are built into the library by the assembler's
# .incbin (src/report/assets.cpp), so the binary needs nothing next to it at run time.
set(LATENT_REPORT_ASSETS
  VEGA "${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules/vega/build/vega.min.js"
  VEGA_LITE "${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules/vega-lite/build/vega-lite.min.js"
  VEGA_EMBED "${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules/vega-embed/build/vega-embed.min.js"
  PAGE_JS "${CMAKE_CURRENT_SOURCE_DIR}/web/report.js"
  PAGE_CSS "${CMAKE_CURRENT_SOURCE_DIR}/web/report.css")
set(asset_files "")
while(LATENT_REPORT_ASSETS)
  list(POP_FRONT LATENT_REPORT_ASSETS key file)
  if(NOT EXISTS "${file}")
    message(FATAL_ERROR "latent report: '${file}' is missing. The report embeds the pinned Vega "
      "builds from npm: run `npm ci --prefix web` (scripts/setup.sh does) and configure again.")
  endif()
  target_compile_definitions(latent_report PRIVATE "LATENT_REPORT_${key}_FILE=\"${file}\"")
  list(APPEND asset_files "${file}")
endwhile()
# The versions installed (node_modules/<package>/package.json), printed in every report.
foreach(pkg IN ITEMS vega vega-lite vega-embed)
  file(READ "${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules/${pkg}/package.json" pkg_json)
  string(JSON pkg_version GET "${pkg_json}" version)
  string(TOUPPER "${pkg}" key)
  string(REPLACE "-" "_" key "${key}")
  target_compile_definitions(latent_report PRIVATE "LATENT_REPORT_${key}_VERSION=\"${pkg_version}\"")
endforeach()
target_compile_definitions(latent_report PRIVATE
  "LATENT_REPORT_LATENT_VERSION=\"${PROJECT_VERSION}\"")
# .incbin is invisible to the compiler's dependency scan: name the files so that a new `npm ci`
# (or an edit of web/report.js) rebuilds the object.
set_source_files_properties(src/report/assets.cpp PROPERTIES OBJECT_DEPENDS "${asset_files}")

add_library(latent INTERFACE)
add_library(latent::latent ALIAS latent)
target_link_libraries(latent INTERFACE latent::core latent::io latent::process latent::variance
  latent::gmwm latent::statespace latent::nav latent::calibrate latent::regression latent::report)

add_subdirectory(apps/latent)
latent_pch(latent_cli_lib cli ${LATENT_PCH_STD_HEADERS} ${LATENT_PCH_EIGEN_HEADERS} <fmt/format.h>
  <CLI/CLI.hpp> <nlohmann/json.hpp>)

if(LATENT_BUILD_TESTS)
  enable_testing()
endif()

# Before examples and tests: Ninja starts ready jobs in the order of build.ninja, and
# statespace_benchmark.cpp is the longest compile of the Release build (about 100 s at -O3). Last,
# it ran alone at the end of the build while the other core idled.
if(LATENT_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(LATENT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(LATENT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(LATENT_BUILD_TESTS)
  add_subdirectory(tests)
endif()

if(LATENT_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
