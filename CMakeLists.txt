cmake_minimum_required(VERSION 3.20)
project(tessa VERSION 0.1.0 LANGUAGES CXX)

# One build: the core library, the Python module, the CLI, the tests and the add-on zip.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(TESSA_BUILD_PYTHON "Build the _tessa Python module and the add-on zip" ON)
option(TESSA_BUILD_CLI "Build the tessa command-line tool" ON)
option(TESSA_BUILD_TESSA_TESTS "Build and register the tests" ON)
option(TESSA_BUILD_BENCH "Build the native benchmarks" ON)
option(TESSA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(TESSA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# CGAL warns loudly about build types and rounding modes it cannot check; it is header-only here.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
# CGAL as the engine is compiled with it: its parallel code paths (Delaunay insertion, point-set
# processing) and its Eigen-based solvers. Code that includes CGAL headers beside libtessa (tests,
# benchmarks) links this too: compiled otherwise, its copies of CGAL's templates would differ from
# the engine's, and the link keeps one of each (a test without CGAL_LINKED_WITH_TBB had its
# Kd_tree destructor free the engine's trees).
include(CGAL_TBB_support)
add_library(tessa_cgal INTERFACE)
target_link_libraries(tessa_cgal INTERFACE CGAL::CGAL CGAL::TBB_support)
target_compile_definitions(tessa_cgal INTERFACE CGAL_EIGEN3_ENABLED)

add_subdirectory(native/core)
if(TESSA_BUILD_CLI)
  add_subdirectory(native/cli)
endif()
if(TESSA_BUILD_PYTHON)
  add_subdirectory(native/python)
endif()
if(TESSA_BUILD_TESSA_TESTS OR TESSA_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()
if(TESSA_BUILD_TESSA_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TESSA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
