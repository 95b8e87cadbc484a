// glTF 2.0 output: one mesh whose base is the first frame and whose morph targets are the later
// frames' offsets from it; one animation of the morph weights, key k at times[k] with weight 1
// on target k (frame 0: all 0), interpolated linearly, so that a viewer shows frame k at its time
// and blends between neighbours. Positions are floats (glTF has no double), so a decoded
// frame comes back within float rounding. .glb is binary, .gltf text with the buffer embedded.
// Texture coordinates of the first frame are TEXCOORD_0; glTF has one per vertex, so a vertex
// whose corners have several (a seam) is split into one glTF vertex per texture coordinate, the
// copies after the frame's own vertices.
#include <cerrno>
#include <fstream>

#include "gltf_internal.h"
#include "animation_io.h"
#include "meshio_internal.h"

namespace d3dmc::meshio::detail {

namespace {

class BufferBuilder {
 public:
  explicit BufferBuilder(tinygltf::Model& model) : model_(model) {
    model_.buffers.emplace_back();
  }

  // Appends floats as an accessor of `type`, with min and max when asked (POSITION needs them).
  int add_floats(const std::vector<float>& values, int type, int components, bool bounds, int target) {
    const size_t offset = append(values.data(), values.size() * sizeof(float));
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = values.size() * sizeof(float);
    if (target) view.target = target;
    model_.bufferViews.push_back(view);
    tinygltf::Accessor accessor;
    accessor.bufferView = int(model_.bufferViews.size() - 1);
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.count = values.size() / size_t(components);
    accessor.type = type;
    if (bounds) {
      accessor.minValues.assign(size_t(components), std::numeric_limits<double>::infinity());
      accessor.maxValues.assign(size_t(components), -std::numeric_limits<double>::infinity());
      for (size_t i = 0; i < values.size(); ++i) {
        double& lo = accessor.minValues[i % size_t(components)];
        double& hi = accessor.maxValues[i % size_t(components)];
        lo = std::min(lo, double(values[i]));
        hi = std::max(hi, double(values[i]));
      }
    }
    model_.accessors.push_back(accessor);
    return int(model_.accessors.size() - 1);
  }

  int add_indices(const std::vector<uint32_t>& values) {
    const size_t offset = append(values.data(), values.size() * sizeof(uint32_t));
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = values.size() * sizeof(uint32_t);
    view.target = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
    model_.bufferViews.push_back(view);
    tinygltf::Accessor accessor;
    accessor.bufferView = int(model_.bufferViews.size() - 1);
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    accessor.count = values.size();
    accessor.type = TINYGLTF_TYPE_SCALAR;
    model_.accessors.push_back(accessor);
    return int(model_.accessors.size() - 1);
  }

 private:
  size_t append(const void* bytes, size_t size) {
    std::vector<unsigned char>& data = model_.buffers[0].data;
    while (data.size() % 4) data.push_back(0);
    const size_t offset = data.size();
    const auto* p = static_cast<const unsigned char*>(bytes);
    data.insert(data.end(), p, p + size);
    return offset;
  }

  tinygltf::Model& model_;
};

std::vector<float> floats_of(const std::vector<std::array<double, 3>>& positions, const std::vector<uint32_t>& source) {
  std::vector<float> out;
  out.reserve(source.size() * 3);
  for (uint32_t v : source)
    for (double c : positions[v]) out.push_back(static_cast<float>(c));
  return out;
}

// The glTF vertices of a mesh: source[ i ] is the mesh vertex glTF vertex i copies, `uv` its
// TEXCOORD_0 (empty without texture coordinates), `indices` the faces over glTF vertices.
struct Split {
  std::vector<uint32_t> source;
  std::vector<float> uv;
  std::vector<uint32_t> indices;
};

Split split_at_seams(const Mesh& mesh) {
  Split out;
  for (uint32_t v = 0; v < uint32_t(mesh.positions.size()); ++v) out.source.push_back(v);
  const bool textured = !mesh.faces.empty() && mesh.face_texcoords.size() == mesh.faces.size();
  if (!textured) {
    for (const auto& f : mesh.faces) out.indices.insert(out.indices.end(), f.begin(), f.end());
    return out;
  }
  std::vector<int64_t> first_uv(mesh.positions.size(), -1);
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> copies;  // (vertex, texcoord) -> glTF vertex
  out.uv.assign(2 * mesh.positions.size(), 0.0f);
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.faces[f][k], t = mesh.face_texcoords[f][k];
      const auto& uv = mesh.texcoords[t];
      uint32_t index = v;
      if (first_uv[v] < 0) {
        first_uv[v] = t;
        out.uv[2 * v] = float(uv[0]);
        out.uv[2 * v + 1] = float(uv[1]);
      } else if (mesh.texcoords[size_t(first_uv[v])] != uv) {
        auto [it, added] = copies.try_emplace({v, t}, uint32_t(out.source.size()));
        if (added) {
          out.source.push_back(v);
          out.uv.push_back(float(uv[0]));
          out.uv.push_back(float(uv[1]));
        }
        index = it->second;
      }
      out.indices.push_back(index);
    }
  return out;
}

}  // namespace

void write_gltf(const std::string& path, const std::vector<Mesh>& frames, const std::vector<double>& times,
                const WriteOptions& options) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "d3dmc";
  BufferBuilder buffer(model);
  const Mesh& base = frames.front();
  const Split split = split_at_seams(base);
  const std::vector<float> base_positions = floats_of(base.positions, split.source);

  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.attributes["POSITION"] =
      buffer.add_floats(base_positions, TINYGLTF_TYPE_VEC3, 3, true, TINYGLTF_TARGET_ARRAY_BUFFER);
  if (options.normals) {
    std::vector<float> normals;
    const std::vector<std::array<double, 3>> vertex_normals = compute_normals(base);
    for (uint32_t v : split.source)
      for (double c : vertex_normals[v]) normals.push_back(static_cast<float>(c));
    primitive.attributes["NORMAL"] = buffer.add_floats(normals, TINYGLTF_TYPE_VEC3, 3, false, TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  if (!split.uv.empty())
    primitive.attributes["TEXCOORD_0"] = buffer.add_floats(split.uv, TINYGLTF_TYPE_VEC2, 2, false, TINYGLTF_TARGET_ARRAY_BUFFER);
  if (!split.indices.empty()) primitive.indices = buffer.add_indices(split.indices);
  for (size_t k = 1; k < frames.size(); ++k) {
    std::vector<float> delta;
    delta.reserve(base_positions.size());
    for (size_t i = 0; i < split.source.size(); ++i)
      for (int a = 0; a < 3; ++a)
        delta.push_back(static_cast<float>(frames[k].positions[split.source[i]][size_t(a)] - double(base_positions[3 * i + size_t(a)])));
    std::map<std::string, int> target;
    target["POSITION"] = buffer.add_floats(delta, TINYGLTF_TYPE_VEC3, 3, true, TINYGLTF_TARGET_ARRAY_BUFFER);
    primitive.targets.push_back(target);
  }
  tinygltf::Mesh mesh;
  mesh.name = "d3dmc frames";
  mesh.primitives.push_back(primitive);
  mesh.weights.assign(frames.size() - 1, 0.0);
  model.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  if (frames.size() > 1) {
    std::vector<float> key_times, weights;
    for (double t : times) key_times.push_back(static_cast<float>(t));
    for (size_t k = 0; k < frames.size(); ++k)
      for (size_t target = 1; target < frames.size(); ++target) weights.push_back(target == k ? 1.0f : 0.0f);
    tinygltf::AnimationSampler sampler;
    sampler.input = buffer.add_floats(key_times, TINYGLTF_TYPE_SCALAR, 1, true, 0);
    sampler.output = buffer.add_floats(weights, TINYGLTF_TYPE_SCALAR, 1, false, 0);
    sampler.interpolation = "LINEAR";
    tinygltf::AnimationChannel channel;
    channel.sampler = 0;
    channel.target_node = 0;
    channel.target_path = "weights";
    tinygltf::Animation animation;
    animation.name = "frames";
    animation.samplers.push_back(sampler);
    animation.channels.push_back(channel);
    model.animations.push_back(animation);
  }
  model.buffers[0].data.resize((model.buffers[0].data.size() + 3) / 4 * 4, 0);

  const bool binary = lowercase(fs::path(path).extension().string()) == ".glb";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path + ": cannot open for writing: " + system_error_text(errno));
  tinygltf::TinyGLTF writer;
  const bool written = writer.WriteGltfSceneToStream(&model, out, false, binary);
  out.close();
  if (!written || !out) {
    std::error_code ignored;
    fs::remove(path, ignored);
    fail(path + ": write failed" + (written ? ": " + system_error_text(errno) : std::string()));
  }
}

}  // namespace d3dmc::meshio::detail
