sfa_library(sfa_infer infer sfa_models sfa_datagen)
# VTK (marching cubes in part_mesh.cpp) stays private: its headers compile slowly and only that file needs them.
get_target_property(_infer_type sfa_infer TYPE)
if(_infer_type STREQUAL "STATIC_LIBRARY")
  target_link_libraries(sfa_infer PRIVATE VTK::FiltersCore)
  target_include_directories(sfa_infer SYSTEM PRIVATE ${STB_INCLUDE_DIR})
endif()
