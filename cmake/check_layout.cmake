# cmake -DSOURCE_DIR=<repo root> -P cmake/check_layout.cmake
#
# Checks the source layout against the table in docs/architecture.md (between
# <!-- layout:begin --> and <!-- layout:end -->):
#
#   | folder | what it does | may include |
#   | --- | --- | --- |
#   | `lib/src/core/format/` | ... | `lib/include/md2/core.hpp` |
#
# The table's order is the layering: a row may include only public headers
# (lib/include/), tools/imageio/ and folders of earlier rows, so includes point
# down or sideways and a cycle cannot be written down. Every violation is listed,
# one per line, before the check fails, so one run shows the whole of a move's
# damage rather than the first mistake of it.

cmake_minimum_required(VERSION 3.25) # policies: quoted if() arguments, IN_LIST

if(NOT SOURCE_DIR)
  message(FATAL_ERROR "usage: cmake -DSOURCE_DIR=<repo root> -P check_layout.cmake")
endif()
get_filename_component(SOURCE_DIR "${SOURCE_DIR}" ABSOLUTE)
set(doc "docs/architecture.md")
set(violations "")

set(violation_count 0)

# Collected as text, not a list: a list would split on any semicolon in a path.
# A function, not a macro, so that quotes and backslashes in a message are not
# evaluated a second time.
function(violation text)
  set(violations "${violations}  ${text}\n" PARENT_SCOPE)
  math(EXPR n "${violation_count} + 1")
  set(violation_count ${n} PARENT_SCOPE)
endfunction()

# starts_with(<out> <string> <prefix>): plain prefix test. string(FIND) rather
# than MATCHES because paths may hold regex characters (+ . [).
function(starts_with out str prefix)
  string(FIND "${str}" "${prefix}" pos)
  if(pos EQUAL 0)
    set(${out} TRUE PARENT_SCOPE)
  else()
    set(${out} FALSE PARENT_SCOPE)
  endif()
endfunction()

# ---- Read the table --------------------------------------------------------
# file(READ) + split rather than file(STRINGS): prose in the document holds
# semicolons (list separators) and unbalanced [ ] (which stop CMake splitting a
# list), so both are neutralised before the text becomes a list of lines. Only
# backticked paths are used from it, and those hold neither.
set(rows "")
if(EXISTS "${SOURCE_DIR}/${doc}")
  file(READ "${SOURCE_DIR}/${doc}" text)
  string(REPLACE ";" "," text "${text}")
  string(REPLACE "[" "(" text "${text}")
  string(REPLACE "]" ")" text "${text}")
  string(REPLACE "\r" "" text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(inside FALSE)
  foreach(line IN LISTS lines)
    if(line MATCHES "<!-- layout:begin -->")
      set(inside TRUE)
    elseif(line MATCHES "<!-- layout:end -->")
      set(inside FALSE)
    elseif(inside AND line MATCHES "^[ \t]*\\|")
      # Column 1 is the first cell, column 3 the last: the greedy .* skips
      # whatever column 2 says.
      if(NOT line MATCHES "^[ \t]*\\|([^|]*)\\|.*\\|([^|]*)\\|[ \t]*$")
        violation("${doc}: layout row is not | folder | what it does | may include |: ${line}")
        continue()
      endif()
      string(STRIP "${CMAKE_MATCH_1}" folder)
      set(may "${CMAKE_MATCH_2}")
      if(folder STREQUAL "folder" OR folder MATCHES "^[-: ]*$")
        continue() # header and separator rows
      endif()
      if(NOT folder MATCHES "^`([^`]+/)`$")
        violation("${doc}: layout row's folder must be one backticked path ending in /: ${folder}")
        continue()
      endif()
      set(folder "${CMAKE_MATCH_1}")
      if(folder IN_LIST rows)
        violation("${doc}: ${folder} is listed twice in the layout table")
        continue()
      endif()
      list(LENGTH rows index)
      list(APPEND rows "${folder}")
      # Only backticked entries count: "nothing" or remarks outside them are prose.
      string(REGEX MATCHALL "`[^`]*`" entries "${may}")
      string(REPLACE "`" "" may_${index} "${entries}")
    endif()
  endforeach()
else()
  violation("${doc}: missing")
endif()

list(LENGTH rows row_count)
if(row_count EQUAL 0)
  # Without a table every other check would pass or drown in noise: stop here.
  violation("${doc}: no layout table (rows between <!-- layout:begin --> and <!-- layout:end -->)")
  message(FATAL_ERROR "layout check:\n${violations}${violation_count} violation(s)")
endif()

# ---- 1. The table's order is the layering ----------------------------------
math(EXPR last "${row_count} - 1")
foreach(i RANGE ${last})
  list(GET rows ${i} row)
  foreach(entry IN LISTS may_${i})
    if(NOT EXISTS "${SOURCE_DIR}/${entry}")
      violation("${doc}: ${row} may include ${entry}, which does not exist")
      continue()
    endif()
    # A folder entry must not be this row or a later one, nor hold a later row
    # (an entry covers everything below it). A file entry must not sit in a
    # later row's folder.
    set(name "${entry}")
    if(entry MATCHES "/$")
      set(start ${i})
      set(holds TRUE)
    else()
      get_filename_component(entry "${entry}" DIRECTORY)
      set(entry "${entry}/")
      math(EXPR start "${i} + 1")
      set(holds FALSE)
    endif()
    if(start GREATER last)
      continue() # foreach(RANGE) cannot count an empty range
    endif()
    foreach(j RANGE ${start} ${last})
      list(GET rows ${j} later)
      starts_with(covers "${later}" "${entry}")
      if(entry STREQUAL later OR (holds AND covers AND j GREATER i))
        if(j EQUAL i)
          set(why "it is this row")
        else()
          set(why "${later} is listed after ${row}")
        endif()
        violation("${doc}: ${row} may include ${name}, a folder above it (${why})")
        break()
      endif()
    endforeach()
  endforeach()
endforeach()

# ---- 2. Every source folder is a row ---------------------------------------
set(globs "")
foreach(top lib/src tools tests bench fuzz)
  list(APPEND globs "${SOURCE_DIR}/${top}/*.cpp" "${SOURCE_DIR}/${top}/*.hpp" "${SOURCE_DIR}/${top}/*.h")
endforeach()
file(GLOB_RECURSE sources LIST_DIRECTORIES false RELATIVE "${SOURCE_DIR}" ${globs})
set(source_dirs "")
foreach(source IN LISTS sources)
  get_filename_component(dir "${source}" DIRECTORY)
  list(APPEND source_dirs "${dir}/")
endforeach()
list(REMOVE_DUPLICATES source_dirs)
foreach(dir IN LISTS source_dirs)
  if(NOT dir IN_LIST rows)
    violation("${dir}: holds sources but is not a row of ${doc}'s layout table")
  endif()
endforeach()

# ---- 3. Folder size, 4. includes point down or sideways --------------------
# Include roots in the build's order; the including file's own folder is tried
# first so that a bare name of a sibling header still resolves.
set(roots lib/include lib/src tools/md2tool tools/imageio tools tests)
foreach(i RANGE ${last})
  list(GET rows ${i} row)
  if(NOT IS_DIRECTORY "${SOURCE_DIR}/${row}")
    violation("${row}: a row of ${doc}'s layout table, but no such folder")
    continue()
  endif()

  file(GLOB files LIST_DIRECTORIES false "${SOURCE_DIR}/${row}*")
  list(LENGTH files n)
  if(n GREATER 16)
    violation("${row}: ${n} files; split it (STYLE.md 5b: about fifteen)")
  endif()

  file(GLOB sources LIST_DIRECTORIES false RELATIVE "${SOURCE_DIR}"
    "${SOURCE_DIR}/${row}*.cpp" "${SOURCE_DIR}/${row}*.hpp" "${SOURCE_DIR}/${row}*.h")
  foreach(source IN LISTS sources)
    # The regex starts at the line's first non-blank, so // comment lines fall out.
    file(STRINGS "${SOURCE_DIR}/${source}" includes REGEX "^[ \t]*#[ \t]*include")
    foreach(line IN LISTS includes)
      if(NOT line MATCHES "#[ \t]*include[ \t]*\"([^\"]+)\"")
        continue() # <...>: system and third-party headers are not layout
      endif()
      set(inc "${CMAKE_MATCH_1}")

      set(resolved "")
      foreach(root IN ITEMS "${row}" ${roots})
        get_filename_component(candidate "${SOURCE_DIR}/${root}/${inc}" ABSOLUTE)
        if(EXISTS "${candidate}" AND NOT IS_DIRECTORY "${candidate}")
          file(RELATIVE_PATH resolved "${SOURCE_DIR}" "${candidate}")
          break()
        endif()
      endforeach()
      if(resolved STREQUAL "")
        violation("${source}: includes \"${inc}\", which no include root holds (name its folder from the root, e.g. \"base/io.hpp\")")
        continue()
      endif()

      get_filename_component(target_dir "${resolved}" DIRECTORY)
      set(target_dir "${target_dir}/")
      if(target_dir STREQUAL row)
        continue() # sideways, within the folder
      endif()
      set(allowed FALSE)
      foreach(entry IN LISTS may_${i})
        if(entry MATCHES "/$")
          starts_with(allowed "${target_dir}" "${entry}")
        elseif(entry STREQUAL resolved)
          set(allowed TRUE)
        endif()
        if(allowed)
          break()
        endif()
      endforeach()
      if(NOT allowed)
        list(FIND rows "${target_dir}" j)
        set(where "${target_dir}")
        if(j GREATER i)
          set(where "${target_dir}, a folder above its own")
        endif()
        violation("${source}: includes \"${inc}\" (${where}), which ${row} may not include (${doc}'s layout table)")
      endif()
    endforeach()
  endforeach()
endforeach()

if(violation_count GREATER 0)
  # Each line is indented, so CMake prints it as is instead of re-wrapping it.
  message(FATAL_ERROR "layout check:\n${violations}${violation_count} violation(s)")
endif()
message(STATUS "layout check: ${row_count} folders, layout OK")
