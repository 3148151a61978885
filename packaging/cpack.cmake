# Debian package (and install rules for desktop integration and data) of Shared Control Studio.
# Include it from the top-level CMakeLists.txt after all targets are defined:
#     include(${CMAKE_SOURCE_DIR}/packaging/cpack.cmake)
# then build the .deb with `cmake --build BUILD --target package` (or `cd BUILD && cpack`).
# The binary's own install rule stays in app/CMakeLists.txt (install(TARGETS scstudio ...)).

include(GNUInstallDirs)
set(_scs_packaging_dir "${CMAKE_CURRENT_LIST_DIR}")
get_filename_component(_scs_repo_dir "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)

# --- install layout (paths below the prefix are fixed by freedesktop / by core's assets_dir()) ---
install(FILES "${_scs_packaging_dir}/scstudio.desktop"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/applications")
install(FILES "${_scs_packaging_dir}/io.github.scstudio.metainfo.xml"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/metainfo")
install(FILES "${_scs_packaging_dir}/scstudio.svg"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps")
# core's assets_dir() looks for <prefix>/share/scstudio/assets next to <prefix>/bin/scstudio.
install(DIRECTORY "${_scs_repo_dir}/assets/" DESTINATION "${CMAKE_INSTALL_DATADIR}/scstudio/assets"
        PATTERN ".git*" EXCLUDE)
install(DIRECTORY "${_scs_repo_dir}/templates/"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/scstudio/templates" PATTERN ".git*" EXCLUDE)

# --- package metadata ---
set(SCS_PACKAGE_MAINTAINER "Shared Control Studio developers <scstudio@invalid>"
    CACHE STRING "Maintainer field of the .deb (Name <email>)")

# Debian policy wants /usr/share/doc/<pkg>/{copyright,changelog.Debian.gz} in every package.
if(EXISTS "${_scs_repo_dir}/LICENSE")
  install(FILES "${_scs_repo_dir}/LICENSE" DESTINATION "${CMAKE_INSTALL_DOCDIR}" RENAME copyright)
endif()
# TIMESTAMP honours SOURCE_DATE_EPOCH, so the package can be built reproducibly.
string(TIMESTAMP _scs_changelog_date "%a, %d %b %Y %H:%M:%S +0000" UTC)
set(_scs_changelog "${CMAKE_CURRENT_BINARY_DIR}/packaging/changelog.Debian")
file(WRITE "${_scs_changelog}"
     "scstudio (${PROJECT_VERSION}-1) unstable; urgency=medium\n\n"
     "  * Built with CPack from the Shared Control Studio source tree.\n\n"
     " -- ${SCS_PACKAGE_MAINTAINER}  ${_scs_changelog_date}\n")
file(ARCHIVE_CREATE OUTPUT "${_scs_changelog}.gz" PATHS "${_scs_changelog}" FORMAT raw
     COMPRESSION GZip COMPRESSION_LEVEL 9)
install(FILES "${_scs_changelog}.gz" DESTINATION "${CMAKE_INSTALL_DOCDIR}")

set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "scstudio")
set(CPACK_PACKAGE_VENDOR "Shared Control Studio developers")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_CONTACT "${SCS_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "run shared-control user studies on simulated robot arms")
# Lines under 80 columns: dpkg shows them as they are.
set(CPACK_PACKAGE_DESCRIPTION
    "A desktop application for assistive-robotics labs. A participant drives a
simulated robot arm with a gamepad or the keyboard under a shared-control
scheme (Shared Control Templates, adaptive arbitration, adaptive DoF control)
while the application logs what a user study needs. Subcommands run headless
for tests and batch experiments.")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_STRIP_FILES ON)  # RelWithDebInfo builds would otherwise ship their debug info

set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${SCS_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_PRIORITY "optional")
set(CPACK_DEBIAN_PACKAGE_RELEASE "1")
set(CPACK_DEBIAN_FILE_NAME "DEB-DEFAULT")  # scstudio_0.1.0-1_amd64.deb
# Library dependencies are computed by dpkg-shlibdeps (package dpkg-dev) from the binary.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# What shlibdeps cannot see: Qt loads its platform plugins (xcb, wayland) at run time.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins")
# The SVG icon in the window's title bar / task switcher needs Qt's SVG icon engine.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libqt6svg6")

# `package_source`: a tarball of the tree without build output.
set(CPACK_SOURCE_GENERATOR "TXZ")
set(CPACK_SOURCE_IGNORE_FILES "/\\\\.git/" "/build[^/]*/" "/out/" "/\\\\.cache/")

include(CPack)
