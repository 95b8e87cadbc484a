// What the glTF reader's parts share: accessors read as doubles and the evaluation of animation
// samplers (the matrices and quaternions are bake_internal.h's). Internal to meshio.
#pragma once

#include <array>
#include <string>
#include <vector>

// tinygltf is compiled here (tinygltf_build.cpp) in a namespace of its own: the Draco library
// the codec links statically carries another tinygltf, whose symbols would otherwise take the
// place of these. Images are never decoded, so stb_image is not needed.
#define tinygltf d3dmc_tinygltf
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include "bake_internal.h"

namespace d3dmc::meshio::detail {

// An accessor's elements as doubles, `components` per element (normalized integers mapped to
// [0, 1] or [-1, 1], sparse accessors applied). `what` names it in errors, which also name the
// file and the accessor's index.
std::vector<double> read_accessor(const std::string& path, const tinygltf::Model& model, int index, int components,
                                  const std::string& what);
// An index accessor (unsigned integers).
std::vector<uint32_t> read_indices(const std::string& path, const tinygltf::Model& model, int index,
                                   const std::string& what);

// One animation channel's sampler, ready to evaluate at any time.
struct Sampler {
  std::vector<double> times;
  std::vector<double> values;  // per key: `width` values (times 3 for CUBICSPLINE: in-tangent, value, out-tangent)
  int width = 0;
  enum class Interpolation { linear, step, cubic } interpolation = Interpolation::linear;
  bool rotation = false;  // quaternions: spherical linear interpolation, normalized
};

// The value at time t (held before the first key and after the last).
std::vector<double> sample(const Sampler& sampler, double t);

}  // namespace d3dmc::meshio::detail
