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
# scripts/setup.sh installs all of them from Debian's packages. Why each is here, and who links it:
macro(sfa_require pkg)
  find_package(${pkg} ${ARGN})
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "sfa: dependency '${pkg}' not found — run scripts/setup.sh (installs Debian packages)")
  endif()
endmacro()
sfa_require(Eigen3 3.3 NO_MODULE)        # dense math everywhere: tensor's GEMM fallback, poses, grids
sfa_require(OpenMP COMPONENTS CXX)       # threads in tensor/nn kernels, the rasteriser, normals, datagen/eval jobs
sfa_require(HDF5 COMPONENTS C CXX)       # core/h5_file: datasets (datagen/dataset) and checkpoints (nn/checkpoint)
sfa_require(Bullet)                      # datagen/sim only: the multibody simulation (Dynamics, Collision, LinearMath)
sfa_require(urdfdom)                     # datagen/objects only: parsing mobility.urdf (urdfdom_model)
# PCL, by component: normals (features, search, kdtree) and FPS (filters) in datagen/observe; kd-tree, ICP
# (registration) and PLY/PCD clouds (io) in infer/; common is the point types. sfa_link_pcl links them.
sfa_require(PCL 1.12 COMPONENTS common kdtree search features filters registration io)
sfa_require(VTK COMPONENTS FiltersCore)  # infer/part_mesh only: marching cubes (vtkFlyingEdges3D, vtkCleanPolyData)
sfa_require(yaml-cpp)                    # core/yaml_section: every config file (datagen, models, train)
sfa_require(CLI11 CONFIG)                # the `sfa` subcommands each module registers (*_cli.cpp)
sfa_require(tinyobjloader)               # datagen/objects only: the OBJ meshes of an object folder
# jsoncpp (the result files of `sfa eval`, infer/ only): VTK's find module may already have made JsonCpp::JsonCpp.
if(NOT TARGET JsonCpp::JsonCpp)
  sfa_require(jsoncpp CONFIG)
endif()
# stb (header-only, private): PNG in core/image, texture means in datagen/objects, label text in infer/result_image.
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

# sfa_link_pcl(TARGET component...): PCL's component libraries, private to TARGET (their headers compile slowly).
# Not PCL's CMake targets: pcl_features and pcl_filters there also link the 35 VTK modules PCL was configured
# with, which their .so files do not need (readelf -d); only pcl_io does, and it brings them itself.
function(sfa_link_pcl target)
  foreach(component ${ARGN})
    string(TOUPPER ${component} COMPONENT)
    target_link_libraries(${target} PRIVATE ${PCL_${COMPONENT}_LIBRARY})
    list(APPEND include_dirs ${PCL_${COMPONENT}_INCLUDE_DIRS})
  endforeach()
  list(REMOVE_DUPLICATES include_dirs)
  target_include_directories(${target} SYSTEM PRIVATE ${include_dirs})
  target_compile_definitions(${target} PRIVATE ${PCL_DEFINITIONS})
endfunction()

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
