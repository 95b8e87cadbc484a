// The implementation of the header-only tinygltf (Debian's libtinygltf-dev), with nlohmann's
// JSON (nlohmann-json3-dev), in the namespace gltf_internal.h gives it.
#if defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wsign-compare"
#endif
#define TINYGLTF_IMPLEMENTATION
#include "gltf_internal.h"
