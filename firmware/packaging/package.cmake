# Installation onto the robot's Linux controller and its Debian package (issue 9).
# Included at the end of the top-level CMakeLists.txt. See firmware/packaging/README.md.
#
#   cmake --build build/release --target package     (or: cd build/release && cpack -G DEB)
#
# Layout (the package installs with prefix /usr):
#   /usr/bin/{mimeticd,mimetic,mimetic-plant}   the three binaries (GNUInstallDirs bin)
#   /etc/mimetic/                               mimeticd.yaml, robots/, markers/, can/: dpkg conffiles
#   /var/lib/mimetic/                           state (models/, recordings/): shipped empty, never
#                                               with content, so no upgrade touches a trained model
#   /lib/systemd/system/mimeticd.service        the unit
#   /usr/share/doc/mimetic/                     this folder's README and the config schemas
# /etc, /var and /lib/systemd are absolute: under CPack's prefix /usr a relative
# CMAKE_INSTALL_SYSCONFDIR would give /usr/etc (GNUInstallDirs maps etc to /etc only when
# CMAKE_INSTALL_PREFIX itself is /usr, which is the build's /usr/local here, not the package's).
include(GNUInstallDirs)

set(_pkg_dir ${CMAKE_CURRENT_LIST_DIR})
set(MIMETIC_CONFIG_INSTALL_DIR /etc/mimetic)          # the unit's --config names this folder
set(MIMETIC_STATE_INSTALL_DIR /var/lib/mimetic)       # the unit's StateDirectory=mimetic
set(MIMETIC_UNIT_INSTALL_DIR /lib/systemd/system)     # Debian 12 packages' unit folder

install(TARGETS mimeticd mimetic mimetic-plant RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The default configuration. A robot whose files point into the shared data folder (`@data/`,
# e.g. jvrc1.yaml) is not shipped: that folder does not exist on the controller.
file(GLOB _robot_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/config/robots/*.yaml)
set(_robots "")
foreach(_robot IN LISTS _robot_files)
  file(STRINGS ${_robot} _data_refs REGEX "\"@data/")
  if(NOT _data_refs)
    list(APPEND _robots ${_robot})
  endif()
endforeach()
file(GLOB _urdfs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/config/robots/*.urdf)
file(GLOB _markers CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/config/markers/*.yaml)
file(GLOB _cans CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/config/can/*.yaml)
install(FILES ${_pkg_dir}/mimeticd.yaml DESTINATION ${MIMETIC_CONFIG_INSTALL_DIR})
install(FILES ${_robots} ${_urdfs} DESTINATION ${MIMETIC_CONFIG_INSTALL_DIR}/robots)
install(FILES ${_markers} DESTINATION ${MIMETIC_CONFIG_INSTALL_DIR}/markers)
install(FILES ${_cans} DESTINATION ${MIMETIC_CONFIG_INSTALL_DIR}/can)

# Every file under /etc/mimetic is a conffile: dpkg keeps the operator's edits on upgrade (and
# asks, or follows --force-confold/--force-confnew, when the packaged default changed too).
set(_conffiles "${MIMETIC_CONFIG_INSTALL_DIR}/mimeticd.yaml\n")
foreach(_file IN LISTS _robots _urdfs)
  get_filename_component(_name ${_file} NAME)
  string(APPEND _conffiles "${MIMETIC_CONFIG_INSTALL_DIR}/robots/${_name}\n")
endforeach()
foreach(_file IN LISTS _markers)
  get_filename_component(_name ${_file} NAME)
  string(APPEND _conffiles "${MIMETIC_CONFIG_INSTALL_DIR}/markers/${_name}\n")
endforeach()
foreach(_file IN LISTS _cans)
  get_filename_component(_name ${_file} NAME)
  string(APPEND _conffiles "${MIMETIC_CONFIG_INSTALL_DIR}/can/${_name}\n")
endforeach()
set(_control_dir ${CMAKE_BINARY_DIR}/firmware/packaging/debian)
file(CONFIGURE OUTPUT ${_control_dir}/conffiles CONTENT "${_conffiles}")

# The state folder, empty: postinst creates models/ and recordings/ and gives them to the
# mimetic user. Files in them belong to no package, so dpkg never replaces or removes them.
install(DIRECTORY DESTINATION ${MIMETIC_STATE_INSTALL_DIR})

install(FILES ${_pkg_dir}/mimeticd.service DESTINATION ${MIMETIC_UNIT_INSTALL_DIR})
install(FILES ${_pkg_dir}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME README.packaging.md)
install(FILES ${CMAKE_SOURCE_DIR}/config/robots/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
  RENAME robot-schema.md)
install(FILES ${CMAKE_SOURCE_DIR}/config/can/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
  RENAME can-schema.md)

# CPack: one Debian package, `mimetic`.
set(MIMETIC_PACKAGE_MAINTAINER "mimetic maintainers <mimetic@localhost>" CACHE STRING
  "Maintainer field of the Debian package (Name <email>)")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME mimetic)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${MIMETIC_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "real-time firmware for mimetic communication on a humanoid robot")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
  "mimeticd runs the 2 ms control loop, the supervisor and the serial diagnostics\n"
  "shell on the robot's Linux controller (systemd unit mimeticd.service). The\n"
  "package also holds the mimetic command-line tool and the mimetic-plant CAN\n"
  "device emulator. Configuration is in /etc/mimetic, trained models and\n"
  "recordings in /var/lib/mimetic.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# Installed binaries are stripped: the package stays at a few MB; the build tree keeps the
# unstripped ones for post-mortem symbolization of the same build.
set(CPACK_STRIP_FILES ON)
# Debian file name (mimetic_0.1.0-1_amd64.deb); version and architecture are read at cpack time,
# so `cpack -D CPACK_PACKAGE_VERSION=...` renames the file too.
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# useradd/groupadd in postinst (passwd is Priority required, not Essential).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "passwd")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "systemd")
find_program(MIMETIC_DPKG_SHLIBDEPS dpkg-shlibdeps)
mark_as_advanced(MIMETIC_DPKG_SHLIBDEPS)
if(MIMETIC_DPKG_SHLIBDEPS)
  # Library dependencies computed from the binaries (added to the Depends above).
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
else()
  message(STATUS "dpkg-shlibdeps not found: the Debian package lists its library dependencies "
    "by hand (Debian 12 names)")
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", libc6, libstdc++6, libgcc-s1, libyaml-cpp0.7, "
    "liburdfdom-model3.0, libconsole-bridge1.0, libtinyxml2.6.2v5")
endif()
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${_control_dir}/conffiles ${_pkg_dir}/postinst ${_pkg_dir}/prerm ${_pkg_dir}/postrm)
# Maintainer scripts 0755, conffiles list 0644, whatever the source files' modes.
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
# Absolute destinations (/etc, /var, /lib) are intended; do not warn about them.
set(CPACK_WARN_ON_ABSOLUTE_INSTALL_DESTINATION OFF)
# `package_source` must not pack build trees or the git folder.
set(CPACK_SOURCE_IGNORE_FILES "/build/" "/\\\\.git/" "/\\\\.cache/")
include(CPack)
