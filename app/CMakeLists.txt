add_executable(sfa main.cpp info.cpp)
target_compile_definitions(sfa PRIVATE SFA_VERSION="${PROJECT_VERSION}" SFA_GIT_REV="${SFA_GIT_REV}")
target_link_libraries(sfa PRIVATE sfa_infer sfa_train sfa_models sfa_datagen sfa_nn sfa_tensor CLI11::CLI11)
set_target_properties(sfa PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
