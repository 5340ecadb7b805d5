#pragma once
// tinygltf as lucent builds it (assets/tinygltf_impl.cpp): every file that
// includes the header must see the same configuration.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>
