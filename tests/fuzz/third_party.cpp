// The fuzz build only (AGMAP_FUZZ): tinygltf's and tinyobjloader's implementations from their
// Debian headers, compiled here with the fuzzer's coverage and the sanitizers, so that libFuzzer
// sees inside them. These definitions take precedence over the shared libraries' at link time.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>

#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
