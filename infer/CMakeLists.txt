sfa_library(sfa_infer infer sfa_models sfa_datagen)
# VTK (marching cubes in part_mesh.cpp) and PCL (kd-tree, ICP) stay private: their headers compile slowly and only
# the files that use them include them. jsoncpp reads and writes the result files of `sfa eval`.
get_target_property(_infer_type sfa_infer TYPE)
if(_infer_type STREQUAL "STATIC_LIBRARY")
  target_link_libraries(sfa_infer PRIVATE VTK::FiltersCore ${PCL_LIBRARIES} JsonCpp::JsonCpp)
  target_include_directories(sfa_infer SYSTEM PRIVATE ${STB_INCLUDE_DIR} ${PCL_INCLUDE_DIRS})
  target_compile_definitions(sfa_infer PRIVATE ${PCL_DEFINITIONS})
endif()
