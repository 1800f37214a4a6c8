# sfa — Structure from Action. One library per folder, one `sfa` executable.
cmake_minimum_required(VERSION 3.18)
project(sfa VERSION 0.1.0 LANGUAGES C CXX)   # C too: FindHDF5 and VTK's MPI probe compile C tests

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -march=native -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE "-O3 -march=native -DNDEBUG")
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# GCC 12 at -O3 -march=native flags the deliberately undefined pass-through register inside AVX-512 intrinsics
# (`__m512 __Y = __Y;` in avx512fintrin.h, inlined through Eigen's packet code and our kernels) as
# (maybe-)uninitialized: ~180 false positives that would bury real warnings.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-maybe-uninitialized)
endif()

option(SFA_BUILD_TESTS "Build the GoogleTest suites" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer for every target (scripts/test.sh --sanitize builds build-sanitize/).
option(SFA_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(SFA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
option(SFA_BUILD_BENCH "Build the benchmarks (need OpenBLAS)" ON)

# Every dependency of SPEC §1 is required at configure time, so a missing one fails here with its name.
# scripts/setup.sh installs all of them from Debian's packages.
macro(sfa_require pkg)
  find_package(${pkg} ${ARGN})
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "sfa: dependency '${pkg}' not found — run scripts/setup.sh (installs Debian packages)")
  endif()
endmacro()
sfa_require(Eigen3 3.3 NO_MODULE)
sfa_require(OpenMP COMPONENTS CXX)
sfa_require(HDF5 COMPONENTS C CXX)
sfa_require(Bullet)
sfa_require(urdfdom)
sfa_require(PCL 1.12 COMPONENTS common kdtree features filters registration io sample_consensus)
sfa_require(VTK COMPONENTS FiltersCore)
sfa_require(yaml-cpp)
sfa_require(CLI11 CONFIG)
sfa_require(tinyobjloader)
# jsoncpp (the result files of `sfa eval`): VTK's find module may already have made JsonCpp::JsonCpp.
if(NOT TARGET JsonCpp::JsonCpp)
  sfa_require(jsoncpp CONFIG)
endif()
find_path(STB_INCLUDE_DIR stb_image.h PATHS /usr/include/stb)
if(NOT STB_INCLUDE_DIR)
  message(FATAL_ERROR "sfa: stb_image.h not found — run scripts/setup.sh (libstb-dev)")
endif()

# Define git revision for `sfa --version` and dataset provenance.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE SFA_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SFA_GIT_REV)
  set(SFA_GIT_REV "unknown")
endif()

include_directories(${CMAKE_SOURCE_DIR})

# The layering of SPEC §1 (which folder may include which), checked on every build: sfa_core depends on it.
add_custom_target(check_layering COMMAND ${CMAKE_COMMAND} -DSFA_SOURCE_DIR=${CMAKE_SOURCE_DIR}
                  -P ${CMAKE_SOURCE_DIR}/cmake/check_layering.cmake VERBATIM)

# sfa_library(NAME DIR [DEPS ...]): every .cpp under DIR (but not tests) becomes library NAME.
function(sfa_library name dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*.cpp)
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_link_libraries(${name} PUBLIC ${ARGN})
  else()  # a folder whose code has not arrived yet still gives a target to link against
    add_library(${name} INTERFACE)
    target_link_libraries(${name} INTERFACE ${ARGN})
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(tensor)
add_subdirectory(nn)
add_subdirectory(models)
add_subdirectory(datagen)
add_subdirectory(train)
add_subdirectory(infer)
add_subdirectory(app)

if(SFA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SFA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
