// glTF animation: accessors as doubles, transforms, and samplers evaluated as the glTF 2.0
// specification defines them (LINEAR with spherical linear interpolation for rotations, STEP,
// CUBICSPLINE as a cubic Hermite spline with tangents scaled by the key interval).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "gltf_internal.h"
#include "meshio_internal.h"

namespace d3dmc::meshio::detail {

namespace {

int component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

int component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

double read_component(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const double v = static_cast<int8_t>(*p);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0 : *p;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

struct View {
  const unsigned char* data = nullptr;
  size_t stride = 0;
};

// The bytes of `count` elements of `element_size` at `offset` in a buffer view, bounds-checked.
View view_of(const std::string& where, const tinygltf::Model& model, int view_index, size_t offset, size_t count,
             size_t element_size, size_t stride) {
  if (view_index < 0 || size_t(view_index) >= model.bufferViews.size())
    fail(where + ": buffer view " + std::to_string(view_index) + " does not exist");
  const tinygltf::BufferView& view = model.bufferViews[size_t(view_index)];
  if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
    fail(where + ": buffer view " + std::to_string(view_index) + " names buffer " + std::to_string(view.buffer) +
         ", which does not exist");
  const std::vector<unsigned char>& buffer = model.buffers[size_t(view.buffer)].data;
  if (stride == 0) stride = element_size;
  const size_t needed = count == 0 ? 0 : offset + (count - 1) * stride + element_size;
  if (view.byteOffset + view.byteLength > buffer.size() || needed > view.byteLength)
    fail(where + ": needs bytes " + std::to_string(view.byteOffset + offset) + " to " +
         std::to_string(view.byteOffset + needed) + " of buffer " + std::to_string(view.buffer) + " (" +
         std::to_string(buffer.size()) + " bytes), beyond buffer view " + std::to_string(view_index) + " (" +
         std::to_string(view.byteLength) + " bytes at " + std::to_string(view.byteOffset) + ")");
  return {buffer.data() + view.byteOffset + offset, stride};
}

}  // namespace

std::vector<double> read_accessor(const std::string& path, const tinygltf::Model& model, int index, int components,
                                  const std::string& what) {
  const std::string where = path + ": accessor " + std::to_string(index) + " (" + what + ")";
  if (index < 0 || size_t(index) >= model.accessors.size()) fail(where + ": does not exist");
  const tinygltf::Accessor& accessor = model.accessors[size_t(index)];
  if (component_count(accessor.type) != components)
    fail(where + ": has " + std::to_string(component_count(accessor.type)) + " components per element, not " +
         std::to_string(components));
  const int size = component_size(accessor.componentType);
  if (size == 0) fail(where + ": unknown component type " + std::to_string(accessor.componentType));
  std::vector<double> values(accessor.count * size_t(components), 0.0);
  const size_t element = size_t(size) * size_t(components);
  if (accessor.bufferView >= 0) {
    const size_t stride = model.bufferViews.at(size_t(accessor.bufferView)).byteStride;
    const View view = view_of(where, model, accessor.bufferView, accessor.byteOffset, accessor.count, element, stride);
    for (size_t i = 0; i < accessor.count; ++i)
      for (int c = 0; c < components; ++c)
        values[i * size_t(components) + size_t(c)] =
            read_component(view.data + i * view.stride + size_t(c) * size_t(size), accessor.componentType, accessor.normalized);
  }
  if (accessor.sparse.isSparse) {
    const size_t count = size_t(std::max(accessor.sparse.count, 0));
    const int index_size = component_size(accessor.sparse.indices.componentType);
    if (index_size == 0 || accessor.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
      fail(where + ": sparse indices of component type " + std::to_string(accessor.sparse.indices.componentType));
    const View indices = view_of(where + " sparse indices", model, accessor.sparse.indices.bufferView,
                                 size_t(accessor.sparse.indices.byteOffset), count, size_t(index_size), 0);
    const View replaced = view_of(where + " sparse values", model, accessor.sparse.values.bufferView,
                                  size_t(accessor.sparse.values.byteOffset), count, element, 0);
    for (size_t i = 0; i < count; ++i) {
      const auto target = size_t(read_component(indices.data + i * indices.stride, accessor.sparse.indices.componentType, false));
      if (target >= accessor.count)
        fail(where + ": sparse index " + std::to_string(target) + " beyond its " + std::to_string(accessor.count) + " elements");
      for (int c = 0; c < components; ++c)
        values[target * size_t(components) + size_t(c)] =
            read_component(replaced.data + i * replaced.stride + size_t(c) * size_t(size), accessor.componentType, accessor.normalized);
    }
  }
  for (double v : values)
    if (!std::isfinite(v)) fail(where + ": holds a value that is not finite");
  return values;
}

std::vector<uint32_t> read_indices(const std::string& path, const tinygltf::Model& model, int index,
                                   const std::string& what) {
  if (index >= 0 && size_t(index) < model.accessors.size()) {
    const tinygltf::Accessor& accessor = model.accessors[size_t(index)];
    if (accessor.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || accessor.normalized)
      fail(path + ": accessor " + std::to_string(index) + " (" + what + "): indices must be unsigned integers");
  }
  const std::vector<double> values = read_accessor(path, model, index, 1, what);
  return std::vector<uint32_t>(values.begin(), values.end());
}

std::vector<double> sample(const Sampler& s, double t) {
  const size_t keys = s.times.size();
  const size_t w = size_t(s.width);
  const bool cubic = s.interpolation == Sampler::Interpolation::cubic;
  // The value of key k (for CUBICSPLINE the middle of its three parts).
  auto value = [&](size_t k, size_t part) { return &s.values[(cubic ? 3 * k + part : k) * w]; };
  auto key_value = [&](size_t k) {
    const double* v = value(k, 1);
    std::vector<double> out(v, v + w);
    if (s.rotation) {
      Quat q{out[0], out[1], out[2], out[3]};
      q = normalized(q);
      out.assign(q.begin(), q.end());
    }
    return out;
  };
  if (t <= s.times.front() || keys == 1) return key_value(0);
  if (t >= s.times.back()) return key_value(keys - 1);
  const size_t next = size_t(std::upper_bound(s.times.begin(), s.times.end(), t) - s.times.begin());
  const size_t k = next - 1;
  const double dt = s.times[next] - s.times[k];
  const double u = dt > 0 ? (t - s.times[k]) / dt : 0.0;
  if (s.interpolation == Sampler::Interpolation::step) return key_value(k);
  std::vector<double> out(w);
  if (cubic) {
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    const double* p0 = value(k, 1);
    const double* m0 = value(k, 2);  // out-tangent of key k
    const double* p1 = value(next, 1);
    const double* m1 = value(next, 0);  // in-tangent of the next key
    for (size_t i = 0; i < w; ++i) out[i] = h00 * p0[i] + h10 * dt * m0[i] + h01 * p1[i] + h11 * dt * m1[i];
    if (s.rotation) {
      const Quat q = normalized({out[0], out[1], out[2], out[3]});
      out.assign(q.begin(), q.end());
    }
    return out;
  }
  if (s.rotation) {
    const double* a = value(k, 1);
    const double* b = value(next, 1);
    const Quat q = slerp(normalized({a[0], a[1], a[2], a[3]}), normalized({b[0], b[1], b[2], b[3]}), u);
    return {q[0], q[1], q[2], q[3]};
  }
  const double* a = value(k, 1);
  const double* b = value(next, 1);
  for (size_t i = 0; i < w; ++i) out[i] = a[i] + u * (b[i] - a[i]);
  return out;
}

}  // namespace d3dmc::meshio::detail
