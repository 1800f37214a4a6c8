# Benchmarks are not tests: scripts/bench.sh runs them and prints BENCH lines with ratios to a reference.
find_package(BLAS)
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sfa_infer sfa_train sfa_models sfa_datagen sfa_nn sfa_tensor)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()
