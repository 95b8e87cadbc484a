// glTF 2.0 input (tinygltf parses the JSON and the buffers): the scene's triangle meshes, their
// morph targets and skins, and one animation, evaluated at a fixed rate and baked to frames.
//  - Every mesh of the scene's nodes is taken, primitive by primitive, into one mesh.
//  - A frame at time t: each node's translation, rotation and scale (or matrix), overridden by
//    the animation's channels sampled at t; morph weights from the weights channel, else the
//    node's or the mesh's; positions = base + sum of weight x target; then the world transform of
//    the node, or for a skinned mesh the weighted joint matrices (world joint x inverse bind),
//    the mesh node's own transform ignored as the specification requires.
//  - Frames at start + i / fps for i = 0 .. floor(duration x fps), start and duration those of
//    the animation's key times.
// Images are not decoded; normals, texture coordinates and materials are not read.
#include <algorithm>
#include <cerrno>
#include <cstdio>

#include "animation_io.h"
#include "binary_input.h"
#include "gltf_internal.h"

namespace d3dmc::meshio {

namespace {

using namespace detail;

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

struct Primitive {
  size_t node = 0;
  int skin = -1;
  std::vector<double> positions;              // base, 3 per vertex
  std::vector<std::vector<double>> targets;   // morph target POSITION deltas
  std::vector<double> default_weights;
  std::vector<double> joints, weights;        // 4 per vertex (JOINTS_0, WEIGHTS_0)
  std::vector<double> texcoords;              // 2 per vertex (TEXCOORD_0), empty without
  std::vector<std::array<uint32_t, 3>> faces;
  size_t vertex_count() const { return positions.size() / 3; }
};

struct Channel {
  size_t node = 0;
  enum class Path { translation, rotation, scale, weights } path = Path::translation;
  Sampler sampler;
};

std::string primitive_name(size_t mesh, size_t primitive) {
  return "mesh " + std::to_string(mesh) + " primitive " + std::to_string(primitive);
}

Primitive read_primitive(const std::string& path, const tinygltf::Model& model, size_t node_index, size_t mesh_index,
                         size_t p) {
  const tinygltf::Node& node = model.nodes[node_index];
  const tinygltf::Mesh& mesh = model.meshes[mesh_index];
  const tinygltf::Primitive& primitive = mesh.primitives[p];
  const std::string name = primitive_name(mesh_index, p);
  if (primitive.mode != -1 && primitive.mode != TINYGLTF_MODE_TRIANGLES)
    fail(path + ": " + name + " has mode " + std::to_string(primitive.mode) + "; only triangle lists (mode 4) are read");
  const auto position = primitive.attributes.find("POSITION");
  if (position == primitive.attributes.end()) fail(path + ": " + name + " has no POSITION");
  Primitive out;
  out.node = node_index;
  out.skin = node.skin;
  out.positions = read_accessor(path, model, position->second, 3, "POSITION of " + name);
  const size_t vertices = out.vertex_count();
  if (vertices == 0) fail(path + ": " + name + " has no vertices");
  std::vector<uint32_t> indices;
  if (primitive.indices >= 0) {
    indices = read_indices(path, model, primitive.indices, "indices of " + name);
  } else {
    for (uint32_t i = 0; i < vertices; ++i) indices.push_back(i);
  }
  if (indices.size() % 3 != 0)
    fail(path + ": " + name + " has " + std::to_string(indices.size()) + " indices, not a multiple of 3");
  for (size_t i = 0; i < indices.size(); i += 3) {
    for (int k = 0; k < 3; ++k)
      if (indices[i + size_t(k)] >= vertices)
        fail(path + ": " + name + " triangle " + std::to_string(i / 3) + " refers to vertex " +
             std::to_string(indices[i + size_t(k)]) + " of " + std::to_string(vertices));
    out.faces.push_back({indices[i], indices[i + 1], indices[i + 2]});
  }
  const auto texcoord = primitive.attributes.find("TEXCOORD_0");
  if (texcoord != primitive.attributes.end()) {
    out.texcoords = read_accessor(path, model, texcoord->second, 2, "TEXCOORD_0 of " + name);
    if (out.texcoords.size() != vertices * 2)
      fail(path + ": " + name + ": TEXCOORD_0 has another count than POSITION");
  }
  for (size_t t = 0; t < primitive.targets.size(); ++t) {
    const auto target = primitive.targets[t].find("POSITION");
    if (target == primitive.targets[t].end()) {
      out.targets.emplace_back(vertices * 3, 0.0);
      continue;
    }
    out.targets.push_back(read_accessor(path, model, target->second, 3,
                                        "morph target " + std::to_string(t) + " POSITION of " + name));
    if (out.targets.back().size() != vertices * 3)
      fail(path + ": " + name + " morph target " + std::to_string(t) + " has " +
           std::to_string(out.targets.back().size() / 3) + " positions for " + std::to_string(vertices) + " vertices");
  }
  out.default_weights = !node.weights.empty() ? node.weights : mesh.weights;
  out.default_weights.resize(out.targets.size(), 0.0);
  if (out.skin >= 0) {
    const auto joints = primitive.attributes.find("JOINTS_0");
    const auto weights = primitive.attributes.find("WEIGHTS_0");
    if (joints == primitive.attributes.end() || weights == primitive.attributes.end())
      fail(path + ": " + name + " is skinned (node " + std::to_string(node_index) + ") but has no JOINTS_0 and WEIGHTS_0");
    out.joints = read_accessor(path, model, joints->second, 4, "JOINTS_0 of " + name);
    out.weights = read_accessor(path, model, weights->second, 4, "WEIGHTS_0 of " + name);
    if (out.joints.size() != vertices * 4 || out.weights.size() != vertices * 4)
      fail(path + ": " + name + ": JOINTS_0 or WEIGHTS_0 has another count than POSITION");
    if (primitive.attributes.count("JOINTS_1"))
      fail(path + ": " + name + " has JOINTS_1: more than 4 joints per vertex are not read");
  }
  return out;
}

// Nodes of the scene in depth-first order, with their parents.
void collect_nodes(const std::string& path, const tinygltf::Model& model, int node, int parent, std::vector<int>& parents,
                   std::vector<int>& order, size_t depth) {
  if (node < 0 || size_t(node) >= model.nodes.size()) fail(path + ": node " + std::to_string(node) + " does not exist");
  if (parents[size_t(node)] != -2 || depth > model.nodes.size())
    fail(path + ": node " + std::to_string(node) + " appears twice in the scene's hierarchy");
  parents[size_t(node)] = parent;
  order.push_back(node);
  for (int child : model.nodes[size_t(node)].children) collect_nodes(path, model, child, node, parents, order, depth + 1);
}

int choose_animation(const std::string& path, const tinygltf::Model& model, const std::string& clip) {
  if (model.animations.empty()) {
    if (!clip.empty()) fail(path + ": has no animations (--clip " + clip + ")");
    return -1;
  }
  std::vector<std::string> names;
  for (const auto& animation : model.animations) names.push_back(animation.name);
  return int(choose_clip(path, names, clip));
}

std::vector<Channel> read_channels(const std::string& path, const tinygltf::Model& model, int animation_index) {
  std::vector<Channel> channels;
  if (animation_index < 0) return channels;
  const tinygltf::Animation& animation = model.animations[size_t(animation_index)];
  for (size_t c = 0; c < animation.channels.size(); ++c) {
    const tinygltf::AnimationChannel& source = animation.channels[c];
    const std::string what = "animation " + std::to_string(animation_index) + " channel " + std::to_string(c);
    if (source.target_node < 0 || size_t(source.target_node) >= model.nodes.size()) continue;  // no node: not animated
    if (source.sampler < 0 || size_t(source.sampler) >= animation.samplers.size())
      fail(path + ": " + what + " names sampler " + std::to_string(source.sampler) + ", which does not exist");
    const tinygltf::AnimationSampler& sampler = animation.samplers[size_t(source.sampler)];
    Channel channel;
    channel.node = size_t(source.target_node);
    int width = 3;
    if (source.target_path == "translation") channel.path = Channel::Path::translation;
    else if (source.target_path == "rotation") channel.path = Channel::Path::rotation, width = 4;
    else if (source.target_path == "scale") channel.path = Channel::Path::scale;
    else if (source.target_path == "weights") channel.path = Channel::Path::weights, width = 1;
    else continue;  // "pointer" and extensions: nothing of the geometry
    if (sampler.interpolation == "STEP") channel.sampler.interpolation = Sampler::Interpolation::step;
    else if (sampler.interpolation == "CUBICSPLINE") channel.sampler.interpolation = Sampler::Interpolation::cubic;
    else if (sampler.interpolation.empty() || sampler.interpolation == "LINEAR") channel.sampler.interpolation = Sampler::Interpolation::linear;
    else fail(path + ": " + what + ": unknown interpolation '" + sampler.interpolation + "'");
    channel.sampler.times = read_accessor(path, model, sampler.input, 1, "key times of " + what);
    if (channel.sampler.times.empty()) fail(path + ": " + what + " has no key times");
    for (size_t k = 1; k < channel.sampler.times.size(); ++k)
      if (!(channel.sampler.times[k] > channel.sampler.times[k - 1]))
        fail(path + ": " + what + ": key time " + std::to_string(k) + " does not increase");
    const int output_components = width == 1 ? 1 : width;
    channel.sampler.values = read_accessor(path, model, sampler.output, output_components, "key values of " + what);
    const size_t keys = channel.sampler.times.size() * (channel.sampler.interpolation == Sampler::Interpolation::cubic ? 3 : 1);
    const size_t values = channel.sampler.values.size() / size_t(output_components);
    if (width == 1) {
      if (values % keys != 0)
        fail(path + ": " + what + ": " + std::to_string(values) + " weights for " + std::to_string(keys) + " keys");
      width = int(values / keys);
    } else if (values != keys) {
      fail(path + ": " + what + ": " + std::to_string(values) + " values for " + std::to_string(keys) + " keys");
    }
    channel.sampler.width = width;
    channel.sampler.rotation = channel.path == Channel::Path::rotation;
    channels.push_back(std::move(channel));
  }
  return channels;
}

struct NodePose {
  Vec3 translation{0, 0, 0};
  Quat rotation{0, 0, 0, 1};
  Vec3 scale{1, 1, 1};
  bool has_matrix = false;
  Matrix matrix = identity();
  std::vector<double> weights;
  bool weights_animated = false;
};

NodePose rest_pose(const tinygltf::Node& node) {
  NodePose pose;
  if (node.matrix.size() == 16) {
    pose.has_matrix = true;
    std::copy(node.matrix.begin(), node.matrix.end(), pose.matrix.begin());
  }
  if (node.translation.size() == 3) std::copy(node.translation.begin(), node.translation.end(), pose.translation.begin());
  if (node.rotation.size() == 4) std::copy(node.rotation.begin(), node.rotation.end(), pose.rotation.begin());
  if (node.scale.size() == 3) std::copy(node.scale.begin(), node.scale.end(), pose.scale.begin());
  return pose;
}

}  // namespace

Animation read_gltf(const std::string& path, const AnimationOptions& options) {
  if (!(options.fps > 0) || !std::isfinite(options.fps)) fail(path + ": the frame rate must be positive");
  {
    std::error_code error;
    const auto size = fs::file_size(path, error);
    if (error) fail(path + ": cannot open: " + error.message());
    if (size > options.read.max_file_bytes)
      fail(path + ": " + std::to_string(size) + " bytes, above the limit of " + std::to_string(options.read.max_file_bytes) +
           " for one file (--max-frame-size raises it)");
  }
  const bool binary = lowercase(fs::path(path).extension().string()) == ".glb";
  if (binary) {
    // The container's header, checked here so that a cut or foreign file is named by offset.
    const std::string data = read_binary_file(path, options.read);
    const BinaryInput in(path, data);
    in.need(0, 1, 12, "the glb header");
    if (data.compare(0, 4, "glTF") != 0) in.fail_at(0, "not a glb file (no glTF magic)");
    if (in.u32le(4) != 2) in.fail_at(4, "glb version " + std::to_string(in.u32le(4)) + " (only 2 is read)");
    if (in.u32le(8) != data.size())
      in.fail_at(8, "the header gives a length of " + std::to_string(in.u32le(8)) + " bytes, the file has " +
                        std::to_string(data.size()) + (in.u32le(8) > data.size() ? " (cut short?)" : ""));
  }
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skip_image, nullptr);
  std::string error, warning;
  const bool loaded = binary ? loader.LoadBinaryFromFile(&model, &error, &warning, path)
                             : loader.LoadASCIIFromFile(&model, &error, &warning, path);
  if (!loaded) {
    while (!error.empty() && (error.back() == '\n' || error.back() == ' ')) error.pop_back();
    fail(path + ": not a readable glTF 2.0 file: " + (error.empty() ? "unknown error" : printable(error)));
  }

  const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
  std::vector<int> roots;
  if (size_t(scene) < model.scenes.size()) {
    roots = model.scenes[size_t(scene)].nodes;
  } else {
    for (size_t n = 0; n < model.nodes.size(); ++n) roots.push_back(int(n));  // no scene: every root node
    std::vector<bool> child(model.nodes.size(), false);
    for (const auto& node : model.nodes)
      for (int c : node.children)
        if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
    roots.erase(std::remove_if(roots.begin(), roots.end(), [&](int n) { return child[size_t(n)]; }), roots.end());
  }
  std::vector<int> parents(model.nodes.size(), -2), order;
  for (int root : roots) collect_nodes(path, model, root, -1, parents, order, 0);

  std::vector<Primitive> primitives;
  for (int n : order) {
    const tinygltf::Node& node = model.nodes[size_t(n)];
    if (node.mesh < 0) continue;
    if (size_t(node.mesh) >= model.meshes.size()) fail(path + ": node " + std::to_string(n) + " names a mesh that does not exist");
    if (node.skin >= 0 && size_t(node.skin) >= model.skins.size())
      fail(path + ": node " + std::to_string(n) + " names a skin that does not exist");
    for (size_t p = 0; p < model.meshes[size_t(node.mesh)].primitives.size(); ++p)
      primitives.push_back(read_primitive(path, model, size_t(n), size_t(node.mesh), p));
  }
  if (primitives.empty()) fail(path + ": the scene has no triangle mesh");

  // Skins: joints and inverse bind matrices.
  std::vector<std::vector<Matrix>> inverse_bind(model.skins.size());
  for (size_t s = 0; s < model.skins.size(); ++s) {
    const tinygltf::Skin& skin = model.skins[s];
    for (int joint : skin.joints)
      if (joint < 0 || size_t(joint) >= model.nodes.size() || parents[size_t(joint)] == -2)
        fail(path + ": skin " + std::to_string(s) + " has joint " + std::to_string(joint) + ", not a node of the scene");
    inverse_bind[s].assign(skin.joints.size(), identity());
    if (skin.inverseBindMatrices >= 0) {
      const std::vector<double> m = read_accessor(path, model, skin.inverseBindMatrices, 16,
                                                  "inverse bind matrices of skin " + std::to_string(s));
      if (m.size() != 16 * skin.joints.size())
        fail(path + ": skin " + std::to_string(s) + " has " + std::to_string(m.size() / 16) + " inverse bind matrices for " +
             std::to_string(skin.joints.size()) + " joints");
      for (size_t j = 0; j < skin.joints.size(); ++j) std::copy(m.begin() + long(16 * j), m.begin() + long(16 * j + 16), inverse_bind[s][j].begin());
    }
  }
  for (const Primitive& p : primitives)
    for (size_t i = 0; i < p.joints.size(); ++i)
      if (p.joints[i] >= double(model.skins[size_t(p.skin)].joints.size()) && p.weights[i] != 0)
        fail(path + ": node " + std::to_string(p.node) + ": vertex " + std::to_string(i / 4) + " uses joint " +
             std::to_string(size_t(p.joints[i])) + " of skin " + std::to_string(p.skin) + ", which has " +
             std::to_string(model.skins[size_t(p.skin)].joints.size()));

  const int animation_index = choose_animation(path, model, options.clip);
  const std::vector<Channel> channels = read_channels(path, model, animation_index);
  double start = 0, end = 0;
  if (!channels.empty()) {
    start = channels.front().sampler.times.front();
    end = channels.front().sampler.times.back();
    for (const Channel& c : channels) {
      start = std::min(start, c.sampler.times.front());
      end = std::max(end, c.sampler.times.back());
    }
  }
  const size_t frames = frame_count(path, start, end, options.fps);

  Animation animation;
  if (animation_index >= 0) {
    const std::string& name = model.animations[size_t(animation_index)].name;
    char text[200];
    std::snprintf(text, sizeof text, "animation %d '%s': %.4g s from %.4g s, %zu frames at %g fps", animation_index,
                  name.c_str(), end - start, start, frames, options.fps);
    animation.notes.push_back(text);
  } else {
    animation.notes.push_back("no animation: the scene's rest pose as one frame");
  }

  Mesh topology;
  for (const Primitive& p : primitives) {
    const uint32_t first = uint32_t(topology.positions.size());
    topology.positions.resize(topology.positions.size() + p.vertex_count());
    for (const auto& f : p.faces) topology.faces.push_back({f[0] + first, f[1] + first, f[2] + first});
  }
  if (topology.positions.size() > max_vertex_count) fail(path + ": too many vertices");
  // TEXCOORD_0 per vertex of the file, so per corner once welding merges vertices at a seam;
  // kept only where every primitive has it.
  const bool textured = std::all_of(primitives.begin(), primitives.end(), [](const Primitive& p) { return !p.texcoords.empty(); });
  if (textured) {
    for (const Primitive& p : primitives)
      for (size_t v = 0; v < p.vertex_count(); ++v) topology.texcoords.push_back({p.texcoords[2 * v], p.texcoords[2 * v + 1]});
    topology.face_texcoords = topology.faces;
  } else if (std::any_of(primitives.begin(), primitives.end(), [](const Primitive& p) { return !p.texcoords.empty(); })) {
    animation.notes.push_back("TEXCOORD_0 dropped: not every primitive has it");
  }

  for (size_t f = 0; f < frames; ++f) {
    const double t = start + double(f) / options.fps;
    std::vector<NodePose> poses;
    poses.reserve(model.nodes.size());
    for (const auto& node : model.nodes) poses.push_back(rest_pose(node));
    for (const Channel& c : channels) {
      const std::vector<double> v = sample(c.sampler, t);
      NodePose& pose = poses[c.node];
      switch (c.path) {
        case Channel::Path::translation: std::copy(v.begin(), v.end(), pose.translation.begin()); pose.has_matrix = false; break;
        case Channel::Path::rotation: std::copy(v.begin(), v.end(), pose.rotation.begin()); pose.has_matrix = false; break;
        case Channel::Path::scale: std::copy(v.begin(), v.end(), pose.scale.begin()); pose.has_matrix = false; break;
        case Channel::Path::weights: pose.weights = v; pose.weights_animated = true; break;
      }
    }
    std::vector<Matrix> world(model.nodes.size(), identity());
    for (int n : order) {
      const NodePose& pose = poses[size_t(n)];
      const Matrix local = pose.has_matrix ? pose.matrix : compose(pose.translation, pose.rotation, pose.scale);
      world[size_t(n)] = parents[size_t(n)] >= 0 ? multiply(world[size_t(parents[size_t(n)])], local) : local;
    }
    Mesh frame;
    frame.faces = topology.faces;
    frame.texcoords = topology.texcoords;
    frame.face_texcoords = topology.face_texcoords;
    frame.positions.reserve(topology.positions.size());
    for (const Primitive& p : primitives) {
      std::vector<double> weights = poses[p.node].weights_animated ? poses[p.node].weights : p.default_weights;
      weights.resize(p.targets.size(), 0.0);
      std::vector<Matrix> joint_matrices;
      if (p.skin >= 0) {
        const tinygltf::Skin& skin = model.skins[size_t(p.skin)];
        for (size_t j = 0; j < skin.joints.size(); ++j)
          joint_matrices.push_back(multiply(world[size_t(skin.joints[j])], inverse_bind[size_t(p.skin)][j]));
      }
      for (size_t v = 0; v < p.vertex_count(); ++v) {
        Vec3 x{p.positions[3 * v], p.positions[3 * v + 1], p.positions[3 * v + 2]};
        for (size_t k = 0; k < p.targets.size(); ++k)
          if (weights[k] != 0)
            for (int a = 0; a < 3; ++a) x[size_t(a)] += weights[k] * p.targets[k][3 * v + size_t(a)];
        if (p.skin < 0) {
          x = transform_point(world[p.node], x);
        } else {
          Vec3 skinned{0, 0, 0};
          for (int i = 0; i < 4; ++i) {
            const double w = p.weights[4 * v + size_t(i)];
            if (w == 0) continue;
            add_skinned(skinned, w, joint_matrices[size_t(p.joints[4 * v + size_t(i)])], x);
          }
          x = skinned;
        }
        frame.positions.push_back(x);
      }
    }
    animation.frames.push_back(std::move(frame));
    animation.times.push_back(t);
  }
  if (options.weld) weld_frames(animation);
  return animation;
}

}  // namespace d3dmc::meshio
