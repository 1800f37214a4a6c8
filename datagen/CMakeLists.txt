# datagen is split into one static library per sub-folder so each piece builds and tests on its own:
#   objects (URDF/OBJ loading, kinematics) <- procedural, sim (Bullet), render <- observe (PCL) <- episodes <- cli
# Each links only what its files include; Bullet, urdfdom, PCL and stb headers stay private to the library that
# needs them (they compile slowly). Simulation (sim) is used by infer/ and the sim tests, not by datagen's episodes.

sfa_library(sfa_datagen_objects datagen/objects sfa_core Eigen3::Eigen urdfdom::urdfdom_model
            console_bridge::console_bridge tinyobjloader::tinyobjloader)
target_include_directories(sfa_datagen_objects SYSTEM PRIVATE ${STB_INCLUDE_DIR})
sfa_library(sfa_datagen_procedural datagen/procedural sfa_core sfa_datagen_objects)
sfa_library(sfa_datagen_sim datagen/sim sfa_datagen_objects
            ${BULLET_DYNAMICS_LIBRARY} ${BULLET_COLLISION_LIBRARY} ${BULLET_MATH_LIBRARY})
target_include_directories(sfa_datagen_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
sfa_library(sfa_datagen_render datagen/render sfa_datagen_objects OpenMP::OpenMP_CXX)
sfa_library(sfa_datagen_observe datagen/observe sfa_core sfa_datagen_render sfa_datagen_objects OpenMP::OpenMP_CXX)
# PCL only in normals (features, search) and FPS (filters).
sfa_link_pcl(sfa_datagen_observe features filters search kdtree common)
# dataset: the HDF5 episode schema (writer + reader), also read by train/.
sfa_library(sfa_datagen_dataset datagen/dataset sfa_core HDF5::HDF5 Eigen3::Eigen)
# episodes: interaction episodes and their supervision labels (flow, hold, history, joints).
sfa_library(sfa_datagen_episodes datagen/episodes sfa_core sfa_datagen_observe sfa_datagen_render
            sfa_datagen_dataset sfa_datagen_procedural sfa_datagen_objects yaml-cpp OpenMP::OpenMP_CXX)
sfa_library(sfa_datagen_cli datagen/cli sfa_core sfa_datagen_episodes sfa_datagen_observe sfa_datagen_dataset
            sfa_datagen_procedural sfa_datagen_objects CLI11::CLI11)

# The dataset records the generator's git revision.
target_compile_definitions(sfa_datagen_cli PRIVATE SFA_GIT_REV="${SFA_GIT_REV}")
