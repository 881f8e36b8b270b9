// tinygltf as the project configures it: no image loading or writing (we read and write meshes,
// skins and animations only). Every file that uses tinygltf includes this, so the declarations
// match the one implementation compiled in gltf_import.cpp.
#pragma once
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <tiny_gltf.h>
#pragma GCC diagnostic pop
