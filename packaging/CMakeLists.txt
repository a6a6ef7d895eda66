# Packaging (issue 5): the Debian package `cmake --build B --target package` makes (CPack, DEB generator),
# and the files a Linux desktop needs to list RheoShape, show its icon, open scenario files with it on a
# double-click and describe it in a software centre. The version comes from project(VERSION) at the top
# level and nowhere else: the package, the metainfo release and the man pages all read PROJECT_VERSION.
include(GNUInstallDirs)

# One reverse-DNS id names the .desktop file, the icon, the metainfo and the MIME definition: AppStream
# and the desktops match these files to each other by that id.
set(RHEOSHAPE_APP_ID org.rheoshape.RheoShape)
# SOURCE_DATE_EPOCH, when set, makes this reproducible; a release sets the date explicitly.
string(TIMESTAMP rheoshape_build_date "%Y-%m-%d" UTC)
set(RHEOSHAPE_RELEASE_DATE "${rheoshape_build_date}" CACHE STRING
    "Date of this release, YYYY-MM-DD (AppStream metainfo and man pages)")
set(RHEOSHAPE_MAINTAINER "RheoShape maintainers <maintainers@users.noreply.rheoshape.example>"
    CACHE STRING "Maintainer field of the Debian package")

install(DIRECTORY ${CMAKE_SOURCE_DIR}/resources/scenarios/ DESTINATION share/rheoshape/scenarios)

# --- Desktop integration (only with the application: a CLI-only package gets none of it) ---------------
if(RHEOSHAPE_GUI)
  install(FILES ${RHEOSHAPE_APP_ID}.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES ${CMAKE_SOURCE_DIR}/resources/icons/rheoshape.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps RENAME ${RHEOSHAPE_APP_ID}.svg)
  # The MIME type application/x-rheoshape-scenario: by file name (*.rheoshape.json) and, for any other JSON
  # file, by its "format": "rheoshape-scenario" member. dpkg triggers of shared-mime-info and
  # desktop-file-utils rebuild their caches, so the package needs no maintainer scripts.
  install(FILES ${RHEOSHAPE_APP_ID}.mime.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages
          RENAME ${RHEOSHAPE_APP_ID}.xml)
  configure_file(${RHEOSHAPE_APP_ID}.metainfo.xml.in
                 ${CMAKE_CURRENT_BINARY_DIR}/${RHEOSHAPE_APP_ID}.metainfo.xml @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${RHEOSHAPE_APP_ID}.metainfo.xml
          DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
endif()

# --- Man pages: roff sources with the version filled in, gzipped as Debian policy wants ------------------
find_program(RHEOSHAPE_GZIP gzip REQUIRED)
set(rheoshape_man_pages)
set(rheoshape_man_sources rheoshape-cli.1)
if(RHEOSHAPE_GUI)
  list(APPEND rheoshape_man_sources rheoshape.1)
endif()
foreach(page IN LISTS rheoshape_man_sources)
  configure_file(${page}.in ${CMAKE_CURRENT_BINARY_DIR}/${page} @ONLY)
  # -n leaves the name and time stamp out of the header, so the package is reproducible.
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${page}.gz
                     COMMAND ${RHEOSHAPE_GZIP} -9 -n -k -f ${page}
                     DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/${page}
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     COMMENT "Compressing man page ${page}" VERBATIM)
  list(APPEND rheoshape_man_pages ${CMAKE_CURRENT_BINARY_DIR}/${page}.gz)
endforeach()
add_custom_target(rheoshape_man_pages ALL DEPENDS ${rheoshape_man_pages})
install(FILES ${rheoshape_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# --- Debian documentation: changelog, and the copyright file if the project has a licence -------------
# The changelog wants an RFC 2822 date ("Sun, 13 Dec 2026 00:00:00 +0000"); the weekday by Sakamoto's rule.
if(NOT RHEOSHAPE_RELEASE_DATE MATCHES "^([0-9][0-9][0-9][0-9])-0?([1-9][0-9]?)-0?([1-9][0-9]?)$")
  message(FATAL_ERROR "RHEOSHAPE_RELEASE_DATE must be YYYY-MM-DD, not '${RHEOSHAPE_RELEASE_DATE}'")
endif()
set(rheo_y ${CMAKE_MATCH_1})
set(rheo_m ${CMAKE_MATCH_2})
set(rheo_d ${CMAKE_MATCH_3})
set(rheo_month_offsets 0 3 2 5 0 3 5 1 4 6 2 4)
set(rheo_month_names Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
set(rheo_day_names Sun Mon Tue Wed Thu Fri Sat)
math(EXPR rheo_mi "${rheo_m} - 1")
list(GET rheo_month_offsets ${rheo_mi} rheo_t)
list(GET rheo_month_names ${rheo_mi} rheo_month)
set(rheo_yy ${rheo_y})
if(rheo_m LESS 3)
  math(EXPR rheo_yy "${rheo_y} - 1")
endif()
math(EXPR rheo_dow
     "(${rheo_yy} + ${rheo_yy} / 4 - ${rheo_yy} / 100 + ${rheo_yy} / 400 + ${rheo_t} + ${rheo_d}) % 7")
list(GET rheo_day_names ${rheo_dow} rheo_day)
set(RHEOSHAPE_CHANGELOG_DATE "${rheo_day}, ${rheo_d} ${rheo_month} ${rheo_y} 00:00:00 +0000")
configure_file(changelog.in ${CMAKE_CURRENT_BINARY_DIR}/changelog @ONLY)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz
                   COMMAND ${RHEOSHAPE_GZIP} -9 -n -k -f changelog
                   DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/changelog
                   WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} VERBATIM)
add_custom_target(rheoshape_changelog ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/rheoshape)
# The licence is the project's decision, not the packaging's: the copyright file is the LICENSE file.
if(EXISTS ${CMAKE_SOURCE_DIR}/LICENSE)
  install(FILES ${CMAKE_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/rheoshape
          RENAME copyright)
else()
  message(STATUS "No LICENSE file: the package will have no copyright file (Debian policy 12.5 wants one)")
endif()

# --- CPack: the Debian package -------------------------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rheoshape)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "RheoShape")
set(CPACK_PACKAGE_CONTACT "${RHEOSHAPE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "shape control of dough-like objects by several robot arms")
# Lines of at most 80 columns: dpkg and apt show them as written.
set(CPACK_PACKAGE_DESCRIPTION
    "RheoShape simulates a rheological (dough-like) object, a mesh of mass points
joined by three-element rheological elements, shaped by several planar
two-link manipulators under computed-torque or robust control. It reproduces
the simulations of the shape-control paper it is built on.
The package has the desktop application (rheoshape), the headless runner
(rheoshape-cli) that writes CSV and JSON results, and the paper's example
scenarios.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # rheoshape_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${RHEOSHAPE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# dpkg-shlibdeps finds every library the executables link (Qt, SUNDIALS, NLopt, ...). What is loaded at
# run time it cannot see: Qt's platform plugins, and the fonts without which text renders as empty boxes
# (shared/notes/toolchain.md, pitfalls 6 and 10). CPack appends the detected list to these.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
if(RHEOSHAPE_GUI)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins, fonts-dejavu-core")
  # Only what makes the desktop integration take effect (their dpkg triggers update the caches).
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "shared-mime-info, desktop-file-utils, hicolor-icon-theme")
endif()
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
# `make package_source` must never sweep build trees or the repository's history into a tarball.
set(CPACK_SOURCE_GENERATOR TXZ)
set(CPACK_SOURCE_IGNORE_FILES "/[.]git/" "/build/" "/out/" "/fuzz/corpus/")
include(CPack)
