# md2_check_core_includes(FILE...): fails configuration when a core file includes anything but
# the standard library, GLM, md2/core.hpp or the core's own headers (quoted, no folder).
# The core is libmd2-core, which links GLM alone (docs/architecture.md).
function(md2_check_core_includes)
  foreach(file ${ARGN})
    file(STRINGS ${file} lines REGEX "^[ \t]*#[ \t]*include")
    foreach(line ${lines})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*" "" inc "${line}")
      string(REGEX REPLACE "[ \t]*//.*$" "" inc "${inc}")
      if(inc MATCHES "^<[a-z_]+>$" OR inc MATCHES "^<glm/[a-z0-9_/]+\\.hpp>$" OR inc STREQUAL "\"md2/core.hpp\""
         OR inc MATCHES "^\"[a-z_]+\\.hpp\"$")
        if(inc MATCHES "^\"([a-z_]+\\.hpp)\"$" AND NOT EXISTS ${PROJECT_SOURCE_DIR}/lib/src/core/${CMAKE_MATCH_1})
          message(FATAL_ERROR "${file}: includes ${inc}, which is not a core header (the core sees std and GLM alone)")
        endif()
      else()
        message(FATAL_ERROR "${file}: includes ${inc}; the core may include only the standard library, GLM and core headers")
      endif()
    endforeach()
  endforeach()
endfunction()
