# Packaging (firmware/packaging): the systemd unit and the Debian package, installed with the
# real dpkg into fresh roots (scripts in package/, helpers in package/lib.sh). They run what is
# already built: cpack's own `preinstall` build is bypassed (see lib.sh), so run them after a
# full build. They need dpkg, dpkg-dev (dpkg-shlibdeps), fakeroot (when not root) and systemd
# (systemd-analyze); none needs systemd running.
set(_pkg_tests ${CMAKE_CURRENT_SOURCE_DIR}/package)
set(_pkg_work ${CMAKE_CURRENT_BINARY_DIR}/package)
set(_pkg_env "MIMETIC_CMAKE=${CMAKE_COMMAND}" "MIMETIC_CPACK=${CMAKE_CPACK_COMMAND}")

# (a) the unit as shipped passes `systemd-analyze verify`.
add_test(NAME package.unit_verify
  COMMAND sh ${_pkg_tests}/verify_unit.sh ${CMAKE_SOURCE_DIR}/firmware/packaging/mimeticd.service
          $<TARGET_FILE:mimeticd> ${_pkg_work}/unit_verify)

# The package of this build, built once for the install tests.
add_test(NAME package.deb_build
  COMMAND sh ${_pkg_tests}/build_deb.sh ${CMAKE_BINARY_DIR} ${_pkg_work}/deb ${PROJECT_VERSION})
set_tests_properties(package.deb_build PROPERTIES FIXTURES_SETUP mimetic_deb)

# (b) dpkg installs it into a fresh root: binaries, conffiles, state folder, account, unit.
add_test(NAME package.deb_install
  COMMAND sh ${_pkg_tests}/install_deb.sh ${_pkg_work}/deb ${_pkg_work}/install ${PROJECT_VERSION})
# (c) an upgrade to the next version keeps the edited config and the trained models.
add_test(NAME package.deb_upgrade_keeps_config_and_models
  COMMAND sh ${_pkg_tests}/upgrade_deb.sh ${CMAKE_BINARY_DIR} ${_pkg_work}/deb ${_pkg_work}/upgrade
          ${PROJECT_VERSION})
# Purge removes the package's files but never the models.
add_test(NAME package.deb_purge_keeps_models
  COMMAND sh ${_pkg_tests}/purge_deb.sh ${_pkg_work}/deb ${_pkg_work}/purge)
set_tests_properties(package.deb_install package.deb_upgrade_keeps_config_and_models
  package.deb_purge_keeps_models PROPERTIES FIXTURES_REQUIRED mimetic_deb)

set_tests_properties(package.unit_verify package.deb_build package.deb_install
  package.deb_upgrade_keeps_config_and_models package.deb_purge_keeps_models PROPERTIES
  LABELS "unit;package" TIMEOUT 60 ENVIRONMENT "${_pkg_env}")
