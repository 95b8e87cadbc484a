// The math and bookkeeping that the baking readers share (bake_internal.h).
#include <algorithm>
#include <cmath>

#include "bake_internal.h"
#include "meshio_internal.h"

namespace d3dmc::meshio::detail {

Matrix identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Matrix multiply(const Matrix& a, const Matrix& b) {
  Matrix m{};
  for (int column = 0; column < 4; ++column)
    for (int row = 0; row < 4; ++row) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += a[k * 4 + row] * b[column * 4 + k];
      m[column * 4 + row] = sum;
    }
  return m;
}

Matrix compose(const Vec3& t, const Quat& q, const Vec3& s) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  Matrix m = identity();
  m[0] = (1 - 2 * (y * y + z * z)) * s[0];
  m[1] = (2 * (x * y + z * w)) * s[0];
  m[2] = (2 * (x * z - y * w)) * s[0];
  m[4] = (2 * (x * y - z * w)) * s[1];
  m[5] = (1 - 2 * (x * x + z * z)) * s[1];
  m[6] = (2 * (y * z + x * w)) * s[1];
  m[8] = (2 * (x * z + y * w)) * s[2];
  m[9] = (2 * (y * z - x * w)) * s[2];
  m[10] = (1 - 2 * (x * x + y * y)) * s[2];
  m[12] = t[0];
  m[13] = t[1];
  m[14] = t[2];
  return m;
}

Vec3 transform_point(const Matrix& m, const Vec3& p) {
  return {m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12], m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
          m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]};
}

Quat normalized(Quat q) {
  const double length = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (length > 0)
    for (double& c : q) c /= length;
  return q;
}

Quat slerp(Quat a, Quat b, double u) {
  double cosine = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  if (cosine < 0) {  // the shorter way round
    cosine = -cosine;
    for (double& c : b) c = -c;
  }
  double wa = 1 - u, wb = u;
  if (cosine < 1 - 1e-9) {
    const double angle = std::acos(std::min(cosine, 1.0));
    const double sine = std::sin(angle);
    wa = std::sin((1 - u) * angle) / sine;
    wb = std::sin(u * angle) / sine;
  }
  return normalized({wa * a[0] + wb * b[0], wa * a[1] + wb * b[1], wa * a[2] + wb * b[2], wa * a[3] + wb * b[3]});
}

Vec3 lerp(const Vec3& a, const Vec3& b, double u) {
  return {a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2])};
}

size_t choose_clip(const std::string& path, const std::vector<std::string>& names, const std::string& clip) {
  if (clip.empty()) return 0;
  for (size_t a = 0; a < names.size(); ++a)
    if (names[a] == clip) return a;
  if (clip.find_first_not_of("0123456789") == std::string::npos && clip.size() < 6) {
    const size_t index = std::stoul(clip);
    if (index < names.size()) return index;
  }
  std::string list;
  for (size_t a = 0; a < names.size(); ++a) list += (a ? ", " : "") + std::to_string(a) + " '" + names[a] + "'";
  fail(path + ": no animation '" + clip + "' (it has " + list + ")");
}

size_t frame_count(const std::string& path, double start, double end, double fps) {
  const double span = (end - start) * fps;
  if (span > 1e7) fail(path + ": the animation would be more than 10 million frames at this rate");
  return size_t(std::floor(span + 1e-6)) + 1;
}

void weld_frames(Animation& animation) {
  const size_t before = animation.frames.front().positions.size();
  const size_t faces_before = animation.frames.front().faces.size();
  animation.weld = weld_by_position(animation.frames);
  const size_t after = animation.frames.front().positions.size();
  if (after == before) {
    animation.weld = {};
    return;
  }
  std::string note = std::to_string(before) + " vertices welded by position to " + std::to_string(after);
  const size_t faces_after = animation.frames.front().faces.size();
  if (faces_after != faces_before) note += ", " + std::to_string(faces_before - faces_after) + " faces that closed up dropped";
  animation.notes.push_back(note);
}

}  // namespace d3dmc::meshio::detail
