// tinygltf's implementation, compiled here from Debian's header
// (libtinygltf-dev). Debian's libtinygltf.so was built with a different
// Model layout than its header gives us (freeing a Model from it crashed),
// so lucent builds the header-only library itself. Images are decoded by
// assets/image_file (the loader installs its own callback), so tinygltf's
// stb_image and stb_image_write paths are left out.
#define TINYGLTF_IMPLEMENTATION
#include "assets/tinygltf.hpp"
