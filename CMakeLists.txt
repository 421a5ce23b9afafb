cmake_minimum_required(VERSION 3.20)
project(ryudo VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(RYUDO_OPENMP "OpenMP parallel DEM loops" ON)
option(RYUDO_NATIVE "Build for the host CPU (-march=native)" OFF)
set(RYUDO_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")
option(RYUDO_FUZZ "libFuzzer targets from tests/fuzz/fuzz_*.cpp (clang; scripts/fuzz)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CHOLMOD REQUIRED)
find_package(GSL REQUIRED)
find_package(Gmsh REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Catch2 2 REQUIRED)
if(RYUDO_OPENMP)
  find_package(OpenMP REQUIRED)
endif()

# -fno-math-errno: lets the branch-free DEM pair kernels vectorise std::sqrt (no result changes)
add_compile_options(-Wall -Wextra -Wno-unused-parameter -fno-math-errno)
if(RYUDO_NATIVE)
  # -ffp-contract=off: no fused multiply-adds, so the native build computes bit for bit what the
  # default build computes (GCC contracts a*b+c across statements, which made the two builds'
  # trajectories differ and any restructuring of the DEM kernels change the native build's bits)
  add_compile_options(-march=native -ffp-contract=off)
endif()
if(RYUDO_SANITIZE)
  add_compile_options(-fsanitize=${RYUDO_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${RYUDO_SANITIZE})
endif()

# Version header
configure_file(core/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/ryudo/version.hpp @ONLY)
# The commit the binary is built from (ryudo/build_commit.hpp, refreshed at every build; only the files
# that include it recompile when it changes): calibration entries and --version name it.
add_custom_target(ryudo_build_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/ryudo/build_commit.hpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/ryudo/build_commit.hpp
  COMMENT "" VERBATIM)

# A module library from every .cpp under its folder (no CMake edit to add a file).
function(ryudo_module name dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
  endif()
endfunction()

ryudo_module(ryudo_core core)
get_target_property(_core_type ryudo_core TYPE)
if(_core_type STREQUAL "INTERFACE_LIBRARY")
  target_link_libraries(ryudo_core INTERFACE fmt::fmt)
else()
  target_link_libraries(ryudo_core PUBLIC fmt::fmt)
  if(RYUDO_OPENMP)
    target_link_libraries(ryudo_core PUBLIC OpenMP::OpenMP_CXX)
  endif()
endif()

macro(ryudo_link target)
  get_target_property(_t ${target} TYPE)
  if(_t STREQUAL "INTERFACE_LIBRARY")
    target_link_libraries(${target} INTERFACE ${ARGN})
  else()
    target_link_libraries(${target} PUBLIC ${ARGN})
  endif()
endmacro()

ryudo_module(ryudo_dem dem)
ryudo_link(ryudo_dem ryudo_core)
ryudo_module(ryudo_beam beam)
ryudo_link(ryudo_beam ryudo_core Eigen3::Eigen CHOLMOD::CHOLMOD)
ryudo_module(ryudo_io io)
ryudo_link(ryudo_io ryudo_core tomlplusplus::tomlplusplus Gmsh::Gmsh GSL::gsl)
target_compile_definitions(ryudo_io PRIVATE RYUDO_SOURCE_ROOT="${CMAKE_CURRENT_SOURCE_DIR}")
ryudo_module(ryudo_slip slip)
ryudo_link(ryudo_slip ryudo_core)
ryudo_module(ryudo_coupling coupling)
ryudo_link(ryudo_coupling ryudo_dem ryudo_beam ryudo_io ryudo_slip)

# Verification cases and CLI commands register themselves with static objects, so they are
# object libraries (a static archive would drop them).
file(GLOB_RECURSE verification_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verification/*.cpp)
add_library(ryudo_verification OBJECT ${verification_srcs})
target_link_libraries(ryudo_verification PUBLIC ryudo_coupling GSL::gsl)
target_compile_definitions(ryudo_verification PRIVATE RYUDO_SOURCE_ROOT="${CMAKE_CURRENT_SOURCE_DIR}")  # ryudo verify finds cases/ from any folder

file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_executable(ryudo ${app_srcs})
target_link_libraries(ryudo PRIVATE ryudo_verification CLI11::CLI11)
add_dependencies(ryudo ryudo_build_commit)
include(RyudoInstall)  # cmake --install: bin/ryudo, share/ryudo/{cases,tools,shared}, share/doc/ryudo

# Tests: every tests/**/*_test.cpp is one Catch2 executable.
enable_testing()
add_library(ryudo_catch_main OBJECT tests/catch_main.cpp)
target_link_libraries(ryudo_catch_main PUBLIC Catch2::Catch2)
file(GLOB_RECURSE test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
foreach(src ${test_srcs})
  get_filename_component(tname ${src} NAME_WE)
  add_executable(${tname} ${src})
  target_link_libraries(${tname} PRIVATE ryudo_catch_main ryudo_verification Catch2::Catch2)
  target_compile_definitions(${tname} PRIVATE
    RYUDO_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" RYUDO_BINARY="$<TARGET_FILE:ryudo>")
  add_dependencies(${tname} ryudo)
  add_test(NAME ${tname} COMMAND ${tname})
  set_tests_properties(${tname} PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

# Benchmarks: every bench/*.cpp is one executable (not run by ctest).
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(bname ${src} NAME_WE)
  add_executable(bench_${bname} ${src})
  target_link_libraries(bench_${bname} PRIVATE ryudo_coupling)
endforeach()

# Fuzz targets (scripts/fuzz): every tests/fuzz/fuzz_*.cpp is one libFuzzer executable.
if(RYUDO_FUZZ)
  file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/fuzz_*.cpp)
  foreach(src ${fuzz_srcs})
    get_filename_component(fname ${src} NAME_WE)
    add_executable(${fname} ${src})
    target_link_libraries(${fname} PRIVATE ryudo_coupling)
    target_compile_definitions(${fname} PRIVATE RYUDO_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_options(${fname} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
