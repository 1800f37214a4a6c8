# Fails when a source file includes a folder its folder must not use (SPEC §1, docs/architecture.md):
#   core <- tensor <- nn <- models <- {train, infer};  core <- datagen <- {train, infer};
#   datagen never includes models; infer never includes train; nothing but app/ includes app/.
# Run by every build (target check_layering, a dependency of sfa_core) and by ctest (test `layering`):
#   cmake -DSFA_SOURCE_DIR=<repo> -P cmake/check_layering.cmake
if(NOT SFA_SOURCE_DIR)
  message(FATAL_ERROR "check_layering: pass -DSFA_SOURCE_DIR=<repository root>")
endif()

set(layers core tensor nn models datagen train infer app)
set(may_use_core    core)
set(may_use_tensor  core tensor)
set(may_use_nn      core tensor nn)
set(may_use_models  core tensor nn models)
set(may_use_datagen core datagen)
set(may_use_train   core tensor nn models datagen train)
set(may_use_infer   core tensor nn models datagen infer)
set(may_use_app     ${layers})
set(may_use_tests   core tensor nn models datagen train infer)
set(may_use_bench   core tensor nn models datagen train infer)

set(violations "")
foreach(folder ${layers} tests bench)
  file(GLOB_RECURSE sources RELATIVE ${SFA_SOURCE_DIR} ${SFA_SOURCE_DIR}/${folder}/*.h ${SFA_SOURCE_DIR}/${folder}/*.cpp)
  foreach(source ${sources})
    file(STRINGS ${SFA_SOURCE_DIR}/${source} includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"[^\"]+\"")
    foreach(line ${includes})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*" "\\1" header "${line}")
      string(REGEX MATCH "^[^/]+" top "${header}")
      list(FIND layers "${top}" is_layer)
      list(FIND may_use_${folder} "${top}" allowed)
      if(NOT is_layer EQUAL -1 AND allowed EQUAL -1)
        string(REPLACE ";" ", " may "${may_use_${folder}}")
        string(APPEND violations "\n  ${source} includes \"${header}\" (${folder}/ may use only: ${may})")
      endif()
    endforeach()
  endforeach()
endforeach()

if(violations)
  message(FATAL_ERROR "sfa: error: layering: a folder includes one it must not use:${violations}")
endif()
