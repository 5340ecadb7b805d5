# What the cross toolchain files share (included by them, not used alone):
# the cross compilers of LUCENT_TRIPLE, Debian multiarch's or a sysroot's
# libraries and pkg-config files, and qemu-user (LUCENT_QEMU_NAMES) as the
# emulator ctest runs the tests through.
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

find_program(LUCENT_QEMU NAMES ${LUCENT_QEMU_NAMES})
if(LUCENT_QEMU)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${LUCENT_QEMU} ${LUCENT_QEMU_PREFIX})
endif()
