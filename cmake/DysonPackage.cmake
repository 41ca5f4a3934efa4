# `cpack -G DEB` (from the build directory): a Debian package of the install tree, prefix /usr.
# The shared libraries' dependencies come from dpkg-shlibdeps; what `dyson build` needs at run
# time and no library records (the C++ compiler, libfmt's link library for simulators, Eigen's
# headers for Dyson::dynamics users) is listed by hand.
set(CPACK_PACKAGE_NAME dyson)
set(CPACK_PACKAGE_VENDOR "Dyson")
set(CPACK_PACKAGE_CONTACT "Dyson maintainers <dyson@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION devel)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "g++ (>= 4:12), libfmt-dev, libeigen3-dev (>= 3.4)")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "graphviz, chromium, ffmpeg, gnuplot")
set(CPACK_GENERATOR DEB)
include(CPack)
