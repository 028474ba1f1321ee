cmake_minimum_required(VERSION 3.25)
project(demix VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DEMIX_NATIVE "Optimise for the building machine's CPU (-march=native)" ON)
option(DEMIX_BUILD_TESTS "Build the test suite" ON)
option(DEMIX_BUILD_BENCH "Build the benchmarks" ON)
option(DEMIX_TOML_HEADER_ONLY
       "Compile toml++ into demix from its headers (so that sanitizers and the fuzzer see it)" OFF)

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
# Domain decomposition (src/demix/parallel): MPI (Open MPI) and Zoltan's RCB.
find_package(MPI REQUIRED COMPONENTS CXX)
# Zoltan's CMake package gives its include folder; the library is linked by
# file, as its imported target also names the static link's Scotch libraries
# (the shared library records what it needs itself).
find_package(Zoltan REQUIRED CONFIG)
find_library(DEMIX_ZOLTAN_LIBRARY NAMES ${Zoltan_LIBRARIES} HINTS ${Zoltan_LIBRARY_DIRS} REQUIRED)

# Warnings everywhere. -ffp-contract=off: no fused multiply-add contraction,
# so results do not depend on the instruction set the compiler picks.
# -fno-math-errno: sqrt need not set errno, so loops calling it vectorise
# (the values are the same IEEE square roots).
add_library(demix_warnings INTERFACE)
target_compile_options(demix_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                -ffp-contract=off -fno-math-errno)
if(DEMIX_NATIVE)
  target_compile_options(demix_warnings INTERFACE -march=native)
endif()

# The engine library: core, contact laws, geometry, neighbour search,
# integrators, scenario setup, analysis and I/O. The CLI is a thin layer on top.
file(GLOB_RECURSE DEMIX_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/demix/*.cpp)
add_library(demix_lib STATIC ${DEMIX_LIB_SOURCES})
if(DEMIX_NATIVE)
  # The pair kernel: full-width vectors where the CPU has them (AVX-512).
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/demix/engine/forces.cpp
                              PROPERTIES COMPILE_OPTIONS -mprefer-vector-width=512)
endif()
set_target_properties(demix_lib PROPERTIES OUTPUT_NAME demix)
target_include_directories(demix_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_lib PUBLIC OpenMP::OpenMP_CXX fmt::fmt MPI::MPI_CXX demix_warnings)
target_link_libraries(demix_lib PRIVATE ${DEMIX_ZOLTAN_LIBRARY})
target_include_directories(demix_lib SYSTEM PRIVATE ${Zoltan_INCLUDE_DIRS})
if(DEMIX_TOML_HEADER_ONLY)
  get_target_property(DEMIX_TOML_INCLUDE tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(demix_lib SYSTEM PRIVATE ${DEMIX_TOML_INCLUDE})
  # Without toml++'s internal assertions, as Debian's library is built: some
  # malformed table headers trip one (upstream marzer/tomlplusplus#294 and
  # PR #301) where the parser then reports a syntax error all the same.
  # (A function-like macro: CMake passes it only as a raw option.)
  target_compile_definitions(demix_lib PRIVATE TOML_HEADER_ONLY=1)
  target_compile_options(demix_lib PRIVATE "-DTOML_ASSERT(expr)=((void)0)")
else()
  target_link_libraries(demix_lib PRIVATE tomlplusplus::tomlplusplus)
endif()
target_compile_definitions(demix_lib PRIVATE DEMIX_VERSION="${PROJECT_VERSION}"
                                             DEMIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(demix apps/demix/main.cpp)
target_link_libraries(demix PRIVATE demix_lib CLI11::CLI11)
target_compile_definitions(demix PRIVATE DEMIX_VERSION_STRING="${PROJECT_VERSION}"
                                        DEMIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(demix PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(DEMIX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DEMIX_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
