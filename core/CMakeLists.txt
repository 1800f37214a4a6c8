# sfa_core: what every layer shares (SPEC §1, core/README.md). HDF5 for the file layer and its lock, yaml-cpp for
# the strict config reader, stb (private) for PNG, Eigen headers for colours and grid coordinates.
sfa_library(sfa_core core HDF5::HDF5 yaml-cpp Eigen3::Eigen)
target_include_directories(sfa_core SYSTEM PRIVATE ${STB_INCLUDE_DIR})
add_dependencies(sfa_core check_layering)
