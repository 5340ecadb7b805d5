# Cross build for 64-bit Arm Linux boards.
#
# Debian multiarch (the default): the target's -dev packages installed as
# :arm64 live in /usr/lib/aarch64-linux-gnu, found through
# CMAKE_LIBRARY_ARCHITECTURE and pkg-config's arm64 directory.
#   dpkg --add-architecture arm64 && apt-get update
#   apt-get install crossbuild-essential-arm64 qemu-user-static \
#     libgles-dev:arm64 libegl-dev:arm64 libegl-mesa0:arm64 libgl1-mesa-dri:arm64 \
#     libpng-dev:arm64 libgtest-dev:arm64
#
# A device sysroot: pass -DCMAKE_SYSROOT=/path/to/sysroot; then only the
# sysroot is searched for libraries, headers and packages.
#
# Tests run here through qemu-user (CMAKE_CROSSCOMPILING_EMULATOR).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(LUCENT_TRIPLE aarch64-linux-gnu)
set(LUCENT_QEMU_NAMES qemu-aarch64-static qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch.cmake)
