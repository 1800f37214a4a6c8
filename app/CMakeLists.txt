add_executable(sfa main.cpp info.cpp)
target_compile_definitions(sfa PRIVATE SFA_VERSION="${PROJECT_VERSION}" SFA_GIT_REV="${SFA_GIT_REV}")
# main.cpp registers each module's commands; info.cpp prints the Eigen and OpenMP build facts.
target_link_libraries(sfa PRIVATE sfa_datagen_cli sfa_train sfa_infer sfa_models CLI11::CLI11 Eigen3::Eigen
                      OpenMP::OpenMP_CXX)
set_target_properties(sfa PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
