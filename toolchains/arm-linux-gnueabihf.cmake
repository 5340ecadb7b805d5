# Cross build for 32-bit Arm Linux boards (ARMv7, hard float: Debian armhf).
#
# Debian multiarch (the default): the target's -dev packages installed as
# :armhf live in /usr/lib/arm-linux-gnueabihf, found through
# CMAKE_LIBRARY_ARCHITECTURE and pkg-config's armhf directory.
#   dpkg --add-architecture armhf && apt-get update
#   apt-get install crossbuild-essential-armhf qemu-user-static \
#     libgles-dev:armhf libegl-dev:armhf libegl-mesa0:armhf libgl1-mesa-dri:armhf \
#     libpng-dev:armhf libgtest-dev:armhf
#
# A device sysroot: pass -DCMAKE_SYSROOT=/path/to/sysroot; then only the
# sysroot is searched for libraries, headers and packages.
#
# Tests run here through qemu-user (CMAKE_CROSSCOMPILING_EMULATOR).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(LUCENT_TRIPLE arm-linux-gnueabihf)
set(LUCENT_QEMU_NAMES qemu-arm-static qemu-arm)
# GCC's notes that the AAPCS passing of some types changed in GCC 7.1: about
# linking with code built before 2017, not about lucent.
set(CMAKE_CXX_FLAGS_INIT "-Wno-psabi")
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch.cmake)
