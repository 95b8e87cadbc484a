// What the readers that bake animations to frames (glTF, Assimp) share: 4x4 matrices,
// quaternions and their spherical linear interpolation, linear blend skinning, the choice of a
// clip, the frame times of a rate and the welding of split vertices. Internal to meshio.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "animation_io.h"

namespace d3dmc::meshio::detail {

using Matrix = std::array<double, 16>;  // column-major, as glTF stores it
using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  // x, y, z, w

Matrix identity();
Matrix multiply(const Matrix& a, const Matrix& b);
Matrix compose(const Vec3& translation, const Quat& rotation, const Vec3& scale);
Vec3 transform_point(const Matrix& m, const Vec3& p);

Quat normalized(Quat q);
// The shorter way from a to b, at u in [0, 1]; normalized.
Quat slerp(Quat a, Quat b, double u);
Vec3 lerp(const Vec3& a, const Vec3& b, double u);

// Linear blend skinning: adds weight x (joint x point) to `sum`.
inline void add_skinned(Vec3& sum, double weight, const Matrix& joint, const Vec3& point) {
  const Vec3 y = transform_point(joint, point);
  for (int a = 0; a < 3; ++a) sum[size_t(a)] += weight * y[size_t(a)];
}

// The clip that --clip names among `names` (by name first, then by index); the first when
// `clip` is empty. `names` is not empty. Fails naming the file and the clips it has.
size_t choose_clip(const std::string& path, const std::vector<std::string>& names, const std::string& clip);

// The number of frames from `start` to `end` seconds at `fps` (both ends included).
size_t frame_count(const std::string& path, double start, double end, double fps);

// Welds the frames' vertices by position (AnimationOptions::weld), noting what it did; the weld
// map is kept only when vertices were merged.
void weld_frames(Animation& animation);

}  // namespace d3dmc::meshio::detail
