# datagen is split into one static library per sub-folder so each piece builds and tests on its own:
#   objects (URDF/OBJ loading, kinematics) <- procedural, sim (Bullet), render <- observe (PCL) <- cli
# Bullet, urdfdom, PCL and VTK headers stay private to the .cpp files that need them (they compile slowly).
set(_dg_private_includes ${BULLET_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS} ${STB_INCLUDE_DIR})

function(sfa_datagen_library name dir)
  sfa_library(${name} ${dir} ${ARGN})
  get_target_property(_type ${name} TYPE)
  if(_type STREQUAL "STATIC_LIBRARY")
    target_include_directories(${name} SYSTEM PRIVATE ${_dg_private_includes})
    target_compile_definitions(${name} PRIVATE ${PCL_DEFINITIONS})
  endif()
endfunction()

sfa_datagen_library(sfa_datagen_objects datagen/objects sfa_core Eigen3::Eigen ${urdfdom_LIBRARIES}
                    urdfdom::urdfdom_model tinyobjloader::tinyobjloader)
sfa_datagen_library(sfa_datagen_procedural datagen/procedural sfa_datagen_objects)
sfa_datagen_library(sfa_datagen_sim datagen/sim sfa_datagen_objects ${BULLET_LIBRARIES})
sfa_datagen_library(sfa_datagen_render datagen/render sfa_datagen_objects OpenMP::OpenMP_CXX)
sfa_datagen_library(sfa_datagen_observe datagen/observe sfa_datagen_render ${PCL_LIBRARIES} VTK::FiltersCore)
# dataset: the HDF5 episode schema (writer + reader), also read by train/.
sfa_datagen_library(sfa_datagen_dataset datagen/dataset HDF5::HDF5 Eigen3::Eigen)
# episodes: interaction episodes and their supervision labels (flow, hold, history, joints).
sfa_datagen_library(sfa_datagen_episodes datagen/episodes sfa_datagen_observe sfa_datagen_dataset
                    sfa_datagen_procedural sfa_datagen_objects yaml-cpp OpenMP::OpenMP_CXX)
sfa_datagen_library(sfa_datagen_cli datagen/cli sfa_datagen_episodes sfa_datagen_observe sfa_datagen_sim
                    sfa_datagen_procedural CLI11::CLI11 yaml-cpp)

# The dataset records the generator's git revision.
target_compile_definitions(sfa_datagen_cli PRIVATE SFA_GIT_REV="${SFA_GIT_REV}")

add_library(sfa_datagen INTERFACE)
target_link_libraries(sfa_datagen INTERFACE sfa_datagen_cli sfa_datagen_episodes sfa_datagen_dataset sfa_datagen_observe sfa_datagen_render
                      sfa_datagen_sim sfa_datagen_procedural sfa_datagen_objects HDF5::HDF5)
