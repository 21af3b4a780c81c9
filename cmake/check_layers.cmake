# The build-time include check: every #include "..." of core/ and server/ must name a file
# of its own layer or of a layer it may use (cmake/layers.cmake); core/ may include nothing
# but core/ and the C++ standard library (<vector>, never <nlohmann/json.hpp>). A violation
# fails the build with one line per include ("server/jobs/x.cc:3: jobs may not include
# server/api/routes.h (api)").
#
#   cmake -DROOT=<repository> [-DSTAMP=<file touched on success>] -P cmake/check_layers.cmake
#
# ctest layers.check_catches_violations runs it on a tree with planted violations.
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/layers.cmake)
if(NOT ROOT)
  message(FATAL_ERROR "check_layers.cmake: set -DROOT=<repository>")
endif()

# The layer of a repository-relative path, or "" when it belongs to none.
function(hevcal_layer_of path out)
  set(found "")
  foreach(layer IN LISTS HEVCAL_LAYERS)
    set(dir ${HEVCAL_LAYER_${layer}_DIR})
    if(path MATCHES "^${dir}/" OR path MATCHES "^${dir}\\.[a-z]+$")
      set(found ${layer})
      break()
    endif()
  endforeach()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

file(GLOB_RECURSE files RELATIVE ${ROOT} ${ROOT}/core/*.h ${ROOT}/core/*.cc ${ROOT}/server/*.h ${ROOT}/server/*.cc)
set(errors "")
set(checked 0)
foreach(file IN LISTS files)
  hevcal_layer_of(${file} layer)
  if(layer STREQUAL "")
    string(APPEND errors "${file}: belongs to no layer (cmake/layers.cmake)\n")
    continue()
  endif()
  set(allowed ${layer} ${HEVCAL_LAYER_${layer}_USES})
  file(STRINGS ${ROOT}/${file} lines REGEX "^[ \t]*#[ \t]*include")
  set(number 0)
  foreach(line IN LISTS lines)
    math(EXPR checked "${checked} + 1")
    if(line MATCHES "#[ \t]*include[ \t]*\"([^\"]+)\"")
      set(target ${CMAKE_MATCH_1})
      hevcal_layer_of(${target} target_layer)
      if(target_layer STREQUAL "")
        string(APPEND errors "${file}: includes ${target}, which belongs to no layer\n")
      elseif(NOT target_layer IN_LIST allowed)
        string(APPEND errors "${file}: ${layer} may not include ${target} (${target_layer})\n")
      endif()
    elseif(layer STREQUAL "core" AND line MATCHES "#[ \t]*include[ \t]*<([^>]+)>")
      # The C++ standard library only: names without a folder or an extension.
      set(header ${CMAKE_MATCH_1})
      if(NOT header MATCHES "^[a-z_]+$")
        string(APPEND errors "${file}: core may include only core/ and the C++ standard library, not <${header}>\n")
      endif()
    endif()
  endforeach()
endforeach()
if(NOT errors STREQUAL "")
  message(NOTICE "${errors}")
  message(FATAL_ERROR "layer check failed: the includes above go against cmake/layers.cmake")
endif()
if(STAMP)
  file(WRITE ${STAMP} "checked ${checked} includes\n")
endif()
message(STATUS "layer check: ${checked} includes follow cmake/layers.cmake")
