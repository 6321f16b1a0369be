# md2_check_core_includes(FILE...): fails configuration when a core file includes anything but
# the standard library, GLM, the core's public headers (md2/core.hpp, md2/content.hpp) or the
# core's own headers: one of its folder by name, or one of another core folder from lib/src
# ("core/common/reader.hpp"). Which core folder may include which is the layout check's
# (cmake/check_layout.cmake). The core is libmd2-core, which links GLM alone
# (docs/architecture.md).
function(md2_check_core_includes)
  foreach(file ${ARGN})
    get_filename_component(dir ${file} DIRECTORY)
    file(STRINGS ${file} lines REGEX "^[ \t]*#[ \t]*include")
    foreach(line ${lines})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*" "" inc "${line}")
      string(REGEX REPLACE "[ \t]*//.*$" "" inc "${inc}")
      if(inc MATCHES "^<[a-z_]+>$" OR inc MATCHES "^<glm/[a-z0-9_/]+\\.hpp>$" OR inc STREQUAL "\"md2/core.hpp\""
         OR inc STREQUAL "\"md2/content.hpp\"")
        continue()
      elseif(inc MATCHES "^\"(core/[a-z_/]+\\.hpp)\"$")
        set(found ${PROJECT_SOURCE_DIR}/lib/src/${CMAKE_MATCH_1})
      elseif(inc MATCHES "^\"([a-z_]+\\.hpp)\"$")
        set(found ${dir}/${CMAKE_MATCH_1})
      else()
        message(FATAL_ERROR "${file}: includes ${inc}; the core may include only the standard library, GLM and core headers")
      endif()
      if(NOT EXISTS ${found})
        message(FATAL_ERROR "${file}: includes ${inc}, which is not a core header (the core sees std and GLM alone)")
      endif()
    endforeach()
  endforeach()
endfunction()
