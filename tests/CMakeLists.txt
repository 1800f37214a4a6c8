# One GoogleTest executable per tests/<folder>/ (test_tensor, test_nn, test_datagen_sim, ...); every TEST is a
# ctest entry. Shared helpers (fixture reader, the op-checking harness, error_of and fresh_temp_dir in helpers.h)
# live in tests/common/.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB common_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
add_library(sfa_testing STATIC ${common_srcs})
target_link_libraries(sfa_testing PUBLIC sfa_tensor GTest::gtest)
target_compile_definitions(sfa_testing PUBLIC SFA_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                           SFA_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
                           SFA_BINARY="$<TARGET_FILE:sfa>")

# The include layering (SPEC §1) as a test too, so `ctest` reports a violation by name.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSFA_SOURCE_DIR=${CMAKE_SOURCE_DIR}
         -P ${CMAKE_SOURCE_DIR}/cmake/check_layering.cmake)

file(GLOB suite_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${suite_dirs})
  get_filename_component(folder ${dir} NAME)
  if(NOT IS_DIRECTORY ${dir} OR folder STREQUAL "common" OR folder STREQUAL "data" OR folder STREQUAL "fixtures")
    continue()
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT srcs)
    continue()
  endif()
  # A suite links only the library its name starts with, so one folder's half-done code never blocks
  # another's tests; cli/ only runs the built `sfa` binary.
  if(folder STREQUAL "core")
    set(libs sfa_core)
  elseif(folder MATCHES "^tensor")
    set(libs sfa_tensor)
  elseif(folder MATCHES "^nn")
    set(libs sfa_nn)
  elseif(folder MATCHES "^datagen_(objects|procedural|sim|render|observe|dataset|episodes)$")
    string(REGEX REPLACE "^datagen_" "" part ${folder})
    set(libs sfa_datagen_${part})
    if(part STREQUAL "render")  # the render suite also covers observe/
      list(APPEND libs sfa_datagen_observe)
    elseif(part STREQUAL "sim")  # pushes procedural objects too
      list(APPEND libs sfa_datagen_procedural)
    elseif(part STREQUAL "procedural")  # its interpenetration test uses Bullet's GJK (Bullet comes with sim)
      list(APPEND libs sfa_datagen_sim)
    endif()
    list(APPEND libs sfa_datagen_objects)
  elseif(folder STREQUAL "models")
    set(libs sfa_models)
  elseif(folder STREQUAL "train")  # test_configs also loads every datagen config (datagen/episodes)
    set(libs sfa_train sfa_datagen_episodes)
  elseif(folder STREQUAL "infer")
    set(libs sfa_infer)
  elseif(folder STREQUAL "cli")
    set(libs "")
  else()  # a new suite links the top-level libraries until a line above says which one it tests
    set(libs sfa_infer sfa_train sfa_datagen_cli)
  endif()
  add_executable(test_${folder} ${srcs})
  target_link_libraries(test_${folder} PRIVATE sfa_testing GTest::gtest_main ${libs})
  if(folder STREQUAL "datagen_procedural")  # Bullet's GJK as an independent interpenetration check
    target_include_directories(test_${folder} SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
  elseif(folder STREQUAL "core")  # stb_image reads back the PNGs core/image writes
    target_include_directories(test_${folder} SYSTEM PRIVATE ${STB_INCLUDE_DIR})
  endif()
  if(NOT folder MATCHES "^(core|tensor|nn|datagen_)")
    add_dependencies(test_${folder} sfa)
  endif()
  # Passive OpenMP waits: spinning threads make small ops 15-30x slower when the cores are shared (SPEC §9).
  gtest_discover_tests(test_${folder} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endforeach()
