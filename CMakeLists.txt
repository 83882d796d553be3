# heliguard: hybrid-automaton framework with reachability checks for drone detect-and-avoid.
cmake_minimum_required(VERSION 3.20)
project(heliguard VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HELIGUARD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HELIGUARD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HELIGUARD_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(HELIGUARD_BUILD_EXAMPLES "Build the example programs" ON)

include(GNUInstallDirs)
include(cmake/HeliguardTargets.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

option(HELIGUARD_FUZZ "Build only the decoders' libFuzzer targets (clang; see fuzz/)" OFF)

if(HELIGUARD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HELIGUARD_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Instrument everything built here for coverage and both sanitizers; the fuzz programs add
  # libFuzzer's main. Only the libraries the decoders need are built.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(common)
  add_subdirectory(dynamics)
  add_subdirectory(traffic)
  add_subdirectory(fuzz)
  return()
endif()

if(HELIGUARD_SANITIZE)
  # Applied to everything built here (tests and third-party test mains included), so that
  # the sanitizer runtime sees every allocation and every call.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # -O1 (after the build type's -O3, so it wins), as the sanitizers' documentation advises: it
  # halves the compile time of the CGAL translation units under the sanitizers (guarded_set.cc:
  # 52 s against 98 s), and the stack traces stay close to the source.
  add_compile_options(-O1)
endif()

# One folder a library, each using only those above it (see the README's layout).
add_subdirectory(common)
add_subdirectory(automaton)
add_subdirectory(dynamics)
add_subdirectory(control)
add_subdirectory(traffic)
add_subdirectory(reach)
add_subdirectory(safety)
add_subdirectory(live)
add_subdirectory(service)
add_subdirectory(sim)
add_subdirectory(wcert)
add_subdirectory(campaign)

if(HELIGUARD_BUILD_EXAMPLES)
  # The campaign program runs on MPI ranks when OpenMPI is there (make deps installs it).
  find_package(MPI COMPONENTS CXX)
  add_subdirectory(examples)
endif()

if(HELIGUARD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(HELIGUARD_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# --- install: find_package(heliguard) ---------------------------------------------------------
include(CMakePackageConfigHelpers)
install(EXPORT heliguardTargets
  NAMESPACE heliguard::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/heliguard)
configure_package_config_file(cmake/heliguardConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/heliguardConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/heliguard)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/heliguardConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/heliguardConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/heliguardConfigVersion.cmake
  cmake/heliguardGeographicLib.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/heliguard)
