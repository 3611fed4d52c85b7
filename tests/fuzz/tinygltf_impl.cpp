// tinygltf's implementation compiled into the fuzzer, so that coverage guides mutations through
// its parser too (Debian's libtinygltf, which the game links, is the same 2.7 source, uninstrumented).
// stb_image and stb_image_write come from libstb, as for the game.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
