# sfa_infer: the closed loop (simulation, observation, the nets), part meshes, URDF export, `sfa infer/eval/demo`.
# It simulates (datagen/sim) and observes (datagen/observe, episodes' labels) like datagen, but never reads datasets.
sfa_library(sfa_infer infer sfa_core sfa_models sfa_datagen_episodes sfa_datagen_observe sfa_datagen_render
            sfa_datagen_sim sfa_datagen_procedural sfa_datagen_objects OpenMP::OpenMP_CXX)
# VTK (marching cubes in part_mesh.cpp) and PCL (kd-tree in chamfer_distance/heuristic_perception, ICP there,
# PLY/PCD clouds in recorded_clouds) stay private: their headers compile slowly and only the files that use them
# include them. jsoncpp reads and writes the result files of `sfa eval`; stb_easy_font draws the labels of the
# result images.
target_link_libraries(sfa_infer PRIVATE VTK::FiltersCore JsonCpp::JsonCpp CLI11::CLI11)
sfa_link_pcl(sfa_infer registration kdtree io common)
target_include_directories(sfa_infer SYSTEM PRIVATE ${STB_INCLUDE_DIR})
# The default observation settings are the cpu-small datagen preset, embedded at build time (no file needed at
# run time); the shipped weights are found next to the sources.
file(READ ${CMAKE_SOURCE_DIR}/configs/datagen/cpu-small.yaml SFA_CPU_SMALL_DATAGEN_YAML)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/embedded_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_config.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/configs/datagen/cpu-small.yaml)
target_sources(sfa_infer PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/embedded_config.cpp)
target_compile_definitions(sfa_infer PRIVATE SFA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
