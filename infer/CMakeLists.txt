sfa_library(sfa_infer infer sfa_models sfa_datagen)
# VTK (marching cubes in part_mesh.cpp) and PCL (kd-tree, ICP, recorded clouds' io) stay private: their headers
# compile slowly and only the files that use them include them. jsoncpp reads and writes the result files of
# `sfa eval`.
target_link_libraries(sfa_infer PRIVATE VTK::FiltersCore ${PCL_LIBRARIES} JsonCpp::JsonCpp CLI11::CLI11)
target_include_directories(sfa_infer SYSTEM PRIVATE ${STB_INCLUDE_DIR} ${PCL_INCLUDE_DIRS})
target_compile_definitions(sfa_infer PRIVATE ${PCL_DEFINITIONS})
# The default observation settings are the cpu-small datagen preset, embedded at build time (no file needed at
# run time); the shipped weights are found next to the sources.
file(READ ${CMAKE_SOURCE_DIR}/configs/datagen/cpu-small.yaml SFA_CPU_SMALL_DATAGEN_YAML)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/embedded_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_config.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/configs/datagen/cpu-small.yaml)
target_sources(sfa_infer PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/embedded_config.cpp)
target_compile_definitions(sfa_infer PRIVATE SFA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
