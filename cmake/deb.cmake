# `make deb`: Debian packages through CPack, one per install component (see install.cmake).
# Run dependencies come from dpkg-shlibdeps (dpkg-dev); `make deb` installs it.
set(MD2_MAINTAINER "md2tool maintainers <maintainers@users.noreply.md2tool.example>"
  CACHE STRING "Maintainer field of the Debian packages")
set(MD2_HOMEPAGE "" CACHE STRING "Homepage field of the Debian packages (left out when empty)")
# The copyright file and changelog.Debian.gz each Debian package carries in
# /usr/share/doc/<package>; `make deb` turns this on, `make install` leaves it off.
option(MD2_DEBIAN_DOCS "Install the Debian copyright and changelog files" OFF)

set(MD2_DEB_RELEASE 1)
set(MD2_DEB_VERSION ${PROJECT_VERSION}-${MD2_DEB_RELEASE})
set(MD2_DEB_SOURCE md2tool)
set(MD2_LIB_PACKAGE libmd2-${MD2_SOVERSION})
set(MD2_DEB_PACKAGES tool md2tool imageio md2tool-imageio lib ${MD2_LIB_PACKAGE} dev libmd2-dev)

if(MD2_DEBIAN_DOCS)
  string(TIMESTAMP MD2_COPYRIGHT_YEAR "%Y" UTC)
  string(TIMESTAMP MD2_DEB_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)
  set(deb_dir ${PROJECT_BINARY_DIR}/debian)
  configure_file(cmake/copyright.in ${deb_dir}/copyright @ONLY)
  configure_file(cmake/changelog.Debian.in ${deb_dir}/changelog.Debian @ONLY)
  execute_process(COMMAND gzip -9 -n -f -k ${deb_dir}/changelog.Debian COMMAND_ERROR_IS_FATAL ANY)
  set(pairs ${MD2_DEB_PACKAGES})
  while(pairs)
    list(POP_FRONT pairs component package)
    install(FILES ${deb_dir}/copyright ${deb_dir}/changelog.Debian.gz
      DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/${package} COMPONENT ${component})
  endwhile()
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME md2tool)
set(CPACK_PACKAGE_VENDOR "md2tool maintainers")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${MD2_MAINTAINER}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_COMPONENTS_ALL tool imageio lib dev)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_RELEASE ${MD2_DEB_RELEASE})
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${MD2_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SOURCE ${MD2_DEB_SOURCE})
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
if(MD2_HOMEPAGE)
  set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "${MD2_HOMEPAGE}")
endif()
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# libmd2-<soversion> carries a shlibs file (and the ldconfig trigger).
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS_POLICY ">=")

set(CPACK_DEBIAN_TOOL_PACKAGE_NAME md2tool)
set(CPACK_DEBIAN_TOOL_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_TOOL_DESCRIPTION "Quake 2 MD2 model inspector and glTF converter
md2tool decodes Quake 2 MD2 models exactly, validates them like the strictest
engine, reports every defect with a stable code and byte offset, and says which
engines would load the file. It converts models to animated glTF 2.0 (morph
targets, one animation per clip, skins), bakes frames to OBJ and renders
thumbnails and contact sheets.")

set(CPACK_DEBIAN_TOOL_PACKAGE_RECOMMENDS md2tool-imageio)

set(CPACK_DEBIAN_IMAGEIO_PACKAGE_NAME md2tool-imageio)
set(CPACK_DEBIAN_IMAGEIO_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_IMAGEIO_PACKAGE_DEPENDS "md2tool (= ${MD2_DEB_VERSION})")
set(CPACK_DEBIAN_IMAGEIO_DESCRIPTION "Quake 2 MD2 model tool (OpenImageIO formats)
md2tool's OpenImageIO module, which md2tool loads only when it is needed:
skins in TIFF, DDS, PSD, WebP, EXR and HDR, previews as JPEG, WebP, TIFF and
EXR, and animated GIF previews. PCX, PNG, TGA, JPEG and BMP skins and PNG
previews work without it.")

set(CPACK_DEBIAN_LIB_PACKAGE_NAME ${MD2_LIB_PACKAGE})
set(CPACK_DEBIAN_LIB_PACKAGE_SECTION libs)
# Debian runs ldconfig through a trigger (CPack's postinst/postrm also call it directly).
set(CPACK_DEBIAN_LIB_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/cmake/deb/triggers)
set(CPACK_DEBIAN_LIB_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_DEBIAN_LIB_DESCRIPTION "Quake 2 MD2 model library (shared library)
libmd2 decodes and validates Quake 2 MD2 models from bytes, and writes
glTF 2.0, OBJ and MD2. It opens no file and prints nothing.
.
This package contains the shared library.")

set(CPACK_DEBIAN_DEV_PACKAGE_NAME libmd2-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "${MD2_LIB_PACKAGE} (= ${MD2_DEB_VERSION}), libglm-dev")
# What a static link of libmd2.a needs besides (see Libs.private in md2.pc).
set(CPACK_DEBIAN_DEV_PACKAGE_SUGGESTS "libstb-dev, libepoxy-dev, libpng-dev, libdeflate-dev, libmeshoptimizer-dev, libdraco-dev")
set(CPACK_DEBIAN_DEV_DESCRIPTION "Quake 2 MD2 model library (development files)
libmd2 decodes and validates Quake 2 MD2 models from bytes, and writes
glTF 2.0, OBJ and MD2. It opens no file and prints nothing.
.
This package contains the header, the static library, the CMake package
(find_package(md2tool): md2tool::md2, md2tool::md2_static) and md2.pc.")

include(CPack)
