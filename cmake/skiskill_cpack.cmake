# The Debian package: `cpack -G DEB` in the build folder writes skiskill_<version>_<arch>.deb, the
# install rules of skiskill_install.cmake under /usr (docs/install.md). Depends: the shared
# libraries the program loads (readelf -d build/skiskill | grep NEEDED) and Mesa's EGL and DRI
# drivers, which libEGL and libOSMesa open at run time; Recommends: what draws the figures and what
# the Python module imports.
set(CPACK_PACKAGE_NAME skiskill)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "skiskill")
set(CPACK_PACKAGE_CONTACT "skiskill maintainers <skiskill@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Skill in skiing from video: synthetic skiers, a 22-DOF body tracker, skill scores")
set(CPACK_PACKAGE_DESCRIPTION
    "skiskill renders synthetic skiers off-screen (OSMesa or EGL), tracks a 22-DOF articulated body model back from the pixels, and scores and ranks skill (Kondo et al. 1996). Includes the skiskill program, its body model and scenarios, the C++ libraries with a CMake package, and the Python module.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Named by hand: the program loads libopencv-imgcodecs and libopencv-videoio on first use
# (body/image_io.h), so they are not among its NEEDED libraries, but it cannot work without them.
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6, libstdc++6, libgcc-s1, libosmesa6, libegl1, libegl-mesa0, libgl1-mesa-dri, libassimp5, libyaml-cpp0.7, libopencv-core406, libopencv-imgproc406, libopencv-imgcodecs406, libopencv-video406, libopencv-videoio406, libcpp-httplib0.11")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3, python3-matplotlib, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "libeigen3-dev, libyaml-cpp-dev, nlohmann-json3-dev, libopencv-dev, libassimp-dev, libosmesa6-dev, libegl-dev")
include(CPack)
