# An app built against an installed lucent, as a project of its own:
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=PREFIX             (find_package)
#   cmake -S examples -B build-example -DLUCENT_USE_PKGCONFIG=ON               (pkg-config;
#         PKG_CONFIG_PATH=PREFIX/lib/pkgconfig)
# Cross builds add -DCMAKE_TOOLCHAIN_FILE=../toolchains/<triplet>.cmake.
cmake_minimum_required(VERSION 3.25)
project(lucent_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
option(LUCENT_USE_PKGCONFIG "Find lucent with pkg-config instead of its CMake package" OFF)

add_executable(lucent_example app.cpp)
target_compile_options(lucent_example PRIVATE -Wall -Wextra)
if(LUCENT_USE_PKGCONFIG)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LUCENT REQUIRED IMPORTED_TARGET lucent)
  target_link_libraries(lucent_example PRIVATE PkgConfig::LUCENT)
  message(STATUS "lucent ${LUCENT_VERSION} from pkg-config")
else()
  find_package(lucent 0.1 REQUIRED)
  target_link_libraries(lucent_example PRIVATE lucent::lucent)
  message(STATUS "lucent ${lucent_VERSION} from ${lucent_DIR}")
endif()
