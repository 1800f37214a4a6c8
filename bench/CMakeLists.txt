# Benchmarks are not tests: scripts/bench.sh runs them and prints BENCH lines with ratios to a reference
# measured in the same run. Each bench/<name>.cpp becomes build/bench/<name>, linked with the library its
# name points at (so one folder's work in progress never blocks another's benchmark).
find_library(OPENBLAS_LIBRARY NAMES openblas PATHS /usr/lib/x86_64-linux-gnu/openblas-pthread)
find_path(OPENBLAS_INCLUDE_DIR cblas.h PATHS /usr/include/x86_64-linux-gnu/openblas-pthread NO_DEFAULT_PATH)

file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "bench_gemm")
    if(NOT OPENBLAS_LIBRARY OR NOT OPENBLAS_INCLUDE_DIR)
      message(STATUS "bench_gemm skipped: OpenBLAS not found (scripts/setup.sh installs libopenblas-dev)")
      continue()
    endif()
    set(libs sfa_tensor ${OPENBLAS_LIBRARY})  # OpenBLAS is linked into this benchmark only
  elseif(name MATCHES "^bench_(conv3d|pt|nn)")
    set(libs sfa_nn)
  elseif(name STREQUAL "bench_observe")
    set(libs sfa_datagen_observe sfa_datagen_objects)
  elseif(name STREQUAL "bench_datagen")
    set(libs sfa_datagen_episodes)
  elseif(name STREQUAL "bench_real_objects")
    set(libs sfa_datagen_sim sfa_datagen_procedural sfa_datagen_objects)
  elseif(name MATCHES "^bench_(train|sparse)$")
    set(libs sfa_train)
  elseif(name STREQUAL "bench_infer")
    set(libs sfa_infer)
  else()  # a new benchmark links the top-level libraries until a line above says which one it times
    set(libs sfa_infer sfa_train sfa_datagen_cli)
  endif()
  add_executable(${name} EXCLUDE_FROM_ALL ${src})  # built on demand by scripts/bench.sh
  target_link_libraries(${name} PRIVATE ${libs})
  if(name STREQUAL "bench_gemm")
    target_include_directories(${name} SYSTEM PRIVATE ${OPENBLAS_INCLUDE_DIR})
  endif()
  if(name STREQUAL "bench_real_objects")  # finds ../shared/partnet-mobility from the source tree
    target_compile_definitions(${name} PRIVATE SFA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endif()
  if(name STREQUAL "bench_pt")  # times sfa's kNN against PCL's KdTreeFLANN
    sfa_link_pcl(${name} kdtree common)
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()
