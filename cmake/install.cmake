# Install rules beyond the targets' own (lib/ and tools/ install libmd2 and md2tool) and the
# Debian packages (`make deb`). Components, one package each:
#   tool  md2tool            bin/md2tool, man pages, shell completions, share/doc/md2tool
#   imageio md2tool-imageio  <libdir>/md2tool/md2tool-oiio.so (OpenImageIO, loaded on demand)
#   lib   libmd2-<soversion> libmd2.so.<soversion>
#   dev   libmd2-dev         md2.hpp, libmd2.a, the libmd2.so link, the CMake package, md2.pc
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(MD2_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/md2tool)
install(EXPORT md2toolTargets NAMESPACE md2tool:: DESTINATION ${MD2_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(cmake/md2toolConfig.cmake.in ${PROJECT_BINARY_DIR}/md2toolConfig.cmake
  INSTALL_DESTINATION ${MD2_CMAKE_DIR})
# 0.x: every minor release may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/md2toolConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/md2toolConfig.cmake ${PROJECT_BINARY_DIR}/md2toolConfigVersion.cmake
  DESTINATION ${MD2_CMAKE_DIR} COMPONENT dev)

# md2.pc and md2-core.pc are written at install time so that its prefix is the one installed to
# (cmake --install --prefix). GLM is header-only: Requires it where Debian ships glm.pc, else
# the include path is enough. Libs.private lists what a static link of libmd2.a needs.
find_file(MD2_GLM_PC glm.pc PATHS /usr/share/pkgconfig /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/pkgconfig
  /usr/lib/pkgconfig NO_DEFAULT_PATH)
set(MD2_PC_REQUIRES "")
if(MD2_GLM_PC)
  set(MD2_PC_REQUIRES glm)
endif()
list(TRANSFORM MD2_STATIC_LINK_LIBS PREPEND -l OUTPUT_VARIABLE MD2_PC_LIBS_PRIVATE)
list(JOIN MD2_PC_LIBS_PRIVATE " " MD2_PC_LIBS_PRIVATE)
install(CODE "
  set(MD2_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  set(CMAKE_INSTALL_LIBDIR \"${CMAKE_INSTALL_LIBDIR}\")
  set(CMAKE_INSTALL_INCLUDEDIR \"${CMAKE_INSTALL_INCLUDEDIR}\")
  set(PROJECT_VERSION \"${PROJECT_VERSION}\")
  set(MD2_PC_REQUIRES \"${MD2_PC_REQUIRES}\")
  set(MD2_PC_LIBS_PRIVATE \"${MD2_PC_LIBS_PRIVATE}\")
  configure_file(\"${PROJECT_SOURCE_DIR}/cmake/md2.pc.in\" \"${PROJECT_BINARY_DIR}/pc/md2.pc\" @ONLY)
  file(INSTALL \"${PROJECT_BINARY_DIR}/pc/md2.pc\" DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig\")
  configure_file(\"${PROJECT_SOURCE_DIR}/cmake/md2-core.pc.in\" \"${PROJECT_BINARY_DIR}/pc/md2-core.pc\" @ONLY)
  file(INSTALL \"${PROJECT_BINARY_DIR}/pc/md2-core.pc\" DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig\")
" COMPONENT dev)

# Man pages (docs/man/*.1) and completions (completions/) are generated into the source tree;
# each is installed when it is there at install time. Man pages are compressed (Debian policy).
install(CODE "
  file(GLOB md2_man_pages \"${PROJECT_SOURCE_DIR}/docs/man/*.1\")
  file(MAKE_DIRECTORY \"${PROJECT_BINARY_DIR}/man\")
  foreach(page \${md2_man_pages})
    get_filename_component(name \"\${page}\" NAME)
    execute_process(COMMAND gzip -9 -n -c \"\${page}\" OUTPUT_FILE \"${PROJECT_BINARY_DIR}/man/\${name}.gz\"
      COMMAND_ERROR_IS_FATAL ANY)
    file(INSTALL \"${PROJECT_BINARY_DIR}/man/\${name}.gz\" DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_MANDIR}/man1\")
  endforeach()
" COMPONENT tool)
# Each completion goes to the directory its shell reads vendor completions from (Debian's).
install(CODE "
  set(src \"${PROJECT_SOURCE_DIR}/completions\")
  set(share \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}\")
  foreach(pair md2tool.bash:bash-completion/completions:md2tool _md2tool:zsh/vendor-completions:_md2tool
               md2tool.fish:fish/vendor_completions.d:md2tool.fish)
    string(REPLACE : \";\" pair \"\${pair}\")
    list(GET pair 0 from)
    list(GET pair 1 dir)
    list(GET pair 2 to)
    if(EXISTS \"\${src}/\${from}\")
      file(INSTALL \"\${src}/\${from}\" DESTINATION \"\${share}/\${dir}\" RENAME \"\${to}\")
    endif()
  endforeach()
" COMPONENT tool)

install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT tool)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT tool FILES_MATCHING PATTERN "*.md"
  PATTERN man EXCLUDE)

include(${CMAKE_CURRENT_LIST_DIR}/deb.cmake)
