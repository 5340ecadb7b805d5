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

set(CMAKE_C_COMPILER ${LUCENT_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${LUCENT_TRIPLE}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${LUCENT_TRIPLE})

if(CMAKE_SYSROOT)
  set(CMAKE_FIND_ROOT_PATH ${CMAKE_SYSROOT})
  set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
  set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
  set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
  set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
  set(ENV{PKG_CONFIG_SYSROOT_DIR} ${CMAKE_SYSROOT})
  set(ENV{PKG_CONFIG_LIBDIR}
      "${CMAKE_SYSROOT}/usr/lib/${LUCENT_TRIPLE}/pkgconfig:${CMAKE_SYSROOT}/usr/share/pkgconfig")
  set(LUCENT_QEMU_PREFIX -L ${CMAKE_SYSROOT})
else()
  set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/${LUCENT_TRIPLE}/pkgconfig:/usr/share/pkgconfig")
  set(LUCENT_QEMU_PREFIX)
endif()

find_program(LUCENT_QEMU NAMES qemu-aarch64-static qemu-aarch64)
if(LUCENT_QEMU)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${LUCENT_QEMU} ${LUCENT_QEMU_PREFIX})
endif()
