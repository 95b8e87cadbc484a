// Animated scenes through Assimp (Collada, FBX, MD5 with its .md5anim, DirectX .x, MilkShape
// .ms3d, Blitz3D .b3d, Valve .smd): the scene's triangle meshes and one animation, evaluated at
// a fixed rate and baked to frames as the glTF reader does (bake_internal.h holds their math).
//  - Every mesh of every node, depth first, goes into one mesh; only triangles are kept.
//  - A frame at time t: each node's transform, or for a node with a channel its keys'
//    translation and scaling (linear) and rotation (spherical linear) at t, held before the first
//    key and after the last; the hierarchy composed from the root.
//  - A skinned mesh: each vertex the weighted sum over its bones of (world transform of the
//    bone's node x the bone's offset matrix) applied to it; a vertex no bone holds follows its
//    mesh's node. Other meshes follow their node's world transform.
//  - Morph targets (aiAnimMesh) weighted by the clip's morph channels (linear between keys),
//    else by their own weights, before skinning.
//  - Frames at start + i / fps for i = 0 .. floor(duration x fps), start and duration those of
//    the clip's key times (ticks over its ticks per second, 25 when the file gives none). A clip
//    whose keys are all at one time (a pose) is an error, as a file without clips is.
// Assimp splits vertices where normals or texture coordinates differ; they are welded back.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "animation_io.h"
#include "bake_internal.h"
#include "meshio_internal.h"

namespace d3dmc::meshio {

namespace {

using namespace detail;

constexpr double kDefaultTicksPerSecond = 25;

Matrix matrix_of(const aiMatrix4x4& m) {  // Assimp's are row-major
  return {m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4, m.b4, m.c4, m.d4};
}
Vec3 vec_of(const aiVector3D& v) { return {v.x, v.y, v.z}; }
Quat quat_of(const aiQuaternion& q) { return {q.x, q.y, q.z, q.w}; }

struct Node {
  const aiNode* node = nullptr;
  int parent = -1;
};

struct Instance {  // one mesh under one node
  size_t node = 0;
  const aiMesh* mesh = nullptr;
  std::vector<uint32_t> corners;  // 3 per kept triangle
};

void collect(const aiNode* node, int parent, std::vector<Node>& nodes, size_t depth, const std::string& path) {
  if (depth > 10000) fail(path + ": the node hierarchy is deeper than 10000");
  const int index = int(nodes.size());
  nodes.push_back({node, parent});
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(node->mChildren[c], index, nodes, depth + 1, path);
}

template <typename Key, typename Value, typename Lerp>
Value sample_keys(const Key* keys, unsigned count, double t, Lerp interpolate, Value (*convert)(const decltype(Key::mValue)&)) {
  if (count == 1 || t <= keys[0].mTime) return convert(keys[0].mValue);
  if (t >= keys[count - 1].mTime) return convert(keys[count - 1].mValue);
  const Key* next = std::upper_bound(keys, keys + count, t, [](double time, const Key& k) { return time < k.mTime; });
  const Key* key = next - 1;
  const double dt = next->mTime - key->mTime;
  return interpolate(convert(key->mValue), convert(next->mValue), dt > 0 ? (t - key->mTime) / dt : 0.0);
}

// The weights of a morph channel's targets at time t (ticks), linear between keys.
std::vector<double> morph_weights(const aiMeshMorphAnim& channel, double t, size_t targets) {
  auto at = [&](const aiMeshMorphKey& key) {
    std::vector<double> w(targets, 0.0);
    for (unsigned i = 0; i < key.mNumValuesAndWeights; ++i)
      if (key.mValues[i] < targets) w[key.mValues[i]] = key.mWeights[i];
    return w;
  };
  const aiMeshMorphKey* keys = channel.mKeys;
  const unsigned count = channel.mNumKeys;
  if (count == 1 || t <= keys[0].mTime) return at(keys[0]);
  if (t >= keys[count - 1].mTime) return at(keys[count - 1]);
  unsigned next = 1;
  while (keys[next].mTime <= t) ++next;
  const double dt = keys[next].mTime - keys[next - 1].mTime;
  const double u = dt > 0 ? (t - keys[next - 1].mTime) / dt : 0.0;
  std::vector<double> a = at(keys[next - 1]);
  const std::vector<double> b = at(keys[next]);
  for (size_t i = 0; i < targets; ++i) a[i] += u * (b[i] - a[i]);
  return a;
}

std::string clip_name(const aiAnimation& animation, unsigned index) {
  return animation.mName.length ? std::string(animation.mName.C_Str()) : "animation " + std::to_string(index);
}

template <typename Key>
void check_keys(const std::string& path, const std::string& what, const Key* keys, unsigned count) {
  for (unsigned k = 0; k < count; ++k) {
    if (!std::isfinite(keys[k].mTime)) fail(path + ": " + what + ": key " + std::to_string(k) + " has a time that is not finite");
    if (k > 0 && !(keys[k].mTime >= keys[k - 1].mTime)) fail(path + ": " + what + ": key time " + std::to_string(k) + " decreases");
  }
}

// The span of a clip's keys in ticks (node and morph channels): first <= last, or first > last
// when it has no key at all.
std::pair<double, double> key_span(const aiAnimation& animation) {
  double first = INFINITY, last = -INFINITY;
  auto span = [&](double a, double b) {
    first = std::min(first, a);
    last = std::max(last, b);
  };
  for (unsigned c = 0; c < animation.mNumChannels; ++c) {
    const aiNodeAnim& channel = *animation.mChannels[c];
    if (channel.mNumPositionKeys) span(channel.mPositionKeys[0].mTime, channel.mPositionKeys[channel.mNumPositionKeys - 1].mTime);
    if (channel.mNumRotationKeys) span(channel.mRotationKeys[0].mTime, channel.mRotationKeys[channel.mNumRotationKeys - 1].mTime);
    if (channel.mNumScalingKeys) span(channel.mScalingKeys[0].mTime, channel.mScalingKeys[channel.mNumScalingKeys - 1].mTime);
  }
  for (unsigned c = 0; c < animation.mNumMorphMeshChannels; ++c) {
    const aiMeshMorphAnim& channel = *animation.mMorphMeshChannels[c];
    if (channel.mNumKeys) span(channel.mKeys[0].mTime, channel.mKeys[channel.mNumKeys - 1].mTime);
  }
  return {first, last};
}

// Why a file Assimp read has no clip. An MD5 mesh's animation is another file, the
// .md5anim of the same name beside it, which Assimp loads with it.
[[noreturn]] void fail_without_animation(const std::string& path) {
  const std::string static_mesh = "a static mesh is encoded from an OBJ or PLY file (a folder of one frame)";
  if (lowercase(fs::path(path).extension().string()) == ".md5mesh") {
    const std::string anim = fs::path(path).replace_extension(".md5anim").string();
    std::error_code error;
    if (!fs::exists(anim, error))
      fail(path + ": has no animation: an MD5 mesh's animation is read from " + anim + " beside it, which does not exist; " +
           static_mesh);
    fail(path + ": has no animation: Assimp read none from " + anim + " beside it; " + static_mesh);
  }
  fail(path + ": has no animation (no clip): " + static_mesh);
}

}  // namespace

bool is_assimp_file(const std::string& path) {
  const std::string e = lowercase(fs::path(path).extension().string());
  return e == ".dae" || e == ".fbx" || e == ".md5mesh" || e == ".x" || e == ".ms3d" || e == ".b3d" || e == ".smd";
}

Animation read_assimp(const std::string& path, const AnimationOptions& options) {
  if (!(options.fps > 0) || !std::isfinite(options.fps)) fail(path + ": the frame rate must be positive");
  {
    std::error_code error;
    if (fs::is_directory(path, error)) fail(path + ": is a folder, not a file");
    const auto size = fs::file_size(path, error);
    if (error) fail(path + ": cannot open: " + error.message());
    if (size > options.read.max_file_bytes)
      fail(path + ": " + std::to_string(size) + " bytes, above the limit of " + std::to_string(options.read.max_file_bytes) +
           " for one file (--max-frame-size raises it)");
  }
  Assimp::Importer importer;
  // FBX pivots stay nodes of their own (Assimp's default), which the hierarchy composes and the
  // channels animate.
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  if (!scene || !scene->mRootNode) {
    std::string error = importer.GetErrorString();
    while (!error.empty() && (error.back() == '\n' || error.back() == ' ')) error.pop_back();
    // An MD5 mesh is read with the .md5anim beside it: which file Assimp's text is about is not said.
    std::string with;
    std::error_code exists_error;
    const fs::path anim = fs::path(path).replace_extension(".md5anim");
    if (lowercase(fs::path(path).extension().string()) == ".md5mesh" && fs::exists(anim, exists_error))
      with = " (with " + anim.string() + " beside it)";
    fail(path + ": Assimp cannot read it" + with + ": " + (error.empty() ? "unknown error" : printable(error)));
  }

  // Incomplete: no mesh (a skeleton and its animation alone, as in .bvh); the mesh Assimp then
  // draws of the bones is none of the file's.
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) fail(path + ": the scene has no triangle mesh (Assimp read an incomplete scene)");
  std::vector<Node> nodes;
  collect(scene->mRootNode, -1, nodes, 0, path);
  std::map<std::string, size_t> node_by_name;
  for (size_t n = 0; n < nodes.size(); ++n) node_by_name.emplace(nodes[n].node->mName.C_Str(), n);

  std::vector<Instance> instances;
  size_t other_primitives = 0;
  for (size_t n = 0; n < nodes.size(); ++n)
    for (unsigned m = 0; m < nodes[n].node->mNumMeshes; ++m) {
      const unsigned index = nodes[n].node->mMeshes[m];
      if (index >= scene->mNumMeshes) fail(path + ": node '" + nodes[n].node->mName.C_Str() + "' names a mesh that does not exist");
      Instance instance{n, scene->mMeshes[index], {}};
      const aiMesh& mesh = *instance.mesh;
      for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) {
          ++other_primitives;
          continue;
        }
        for (unsigned k = 0; k < 3; ++k) {
          if (face.mIndices[k] >= mesh.mNumVertices)
            fail(path + ": mesh '" + mesh.mName.C_Str() + "' face " + std::to_string(f) + " refers to vertex " +
                 std::to_string(face.mIndices[k]) + " of " + std::to_string(mesh.mNumVertices));
          instance.corners.push_back(face.mIndices[k]);
        }
      }
      if (!instance.corners.empty()) instances.push_back(std::move(instance));
    }
  if (instances.empty()) fail(path + ": the scene has no triangle mesh");

  if (scene->mNumAnimations == 0) fail_without_animation(path);
  std::vector<std::string> names;
  for (unsigned a = 0; a < scene->mNumAnimations; ++a) names.push_back(clip_name(*scene->mAnimations[a], a));
  const size_t clip = choose_clip(path, names, options.clip);
  const aiAnimation& animation = *scene->mAnimations[clip];
  const double ticks_per_second = animation.mTicksPerSecond > 0 ? animation.mTicksPerSecond : kDefaultTicksPerSecond;

  // Channels by node; key times checked.
  std::vector<const aiNodeAnim*> channel_of(nodes.size(), nullptr);
  for (unsigned c = 0; c < animation.mNumChannels; ++c) {
    const aiNodeAnim* channel = animation.mChannels[c];
    const std::string what = "clip '" + names[clip] + "' channel " + std::to_string(c) + " ('" + channel->mNodeName.C_Str() + "')";
    check_keys(path, what, channel->mPositionKeys, channel->mNumPositionKeys);
    check_keys(path, what, channel->mRotationKeys, channel->mNumRotationKeys);
    check_keys(path, what, channel->mScalingKeys, channel->mNumScalingKeys);
    const auto node = node_by_name.find(channel->mNodeName.C_Str());
    if (node != node_by_name.end()) channel_of[node->second] = channel;  // a channel of no node moves nothing
  }
  // Morph channels by the name of the node or of the mesh they drive.
  std::vector<const aiMeshMorphAnim*> morph_of(instances.size(), nullptr);
  for (unsigned c = 0; c < animation.mNumMorphMeshChannels; ++c) {
    const aiMeshMorphAnim* channel = animation.mMorphMeshChannels[c];
    if (channel->mNumKeys == 0) continue;
    check_keys(path, "clip '" + names[clip] + "' morph channel " + std::to_string(c), channel->mKeys, channel->mNumKeys);
    for (size_t i = 0; i < instances.size(); ++i)
      if (channel->mName == nodes[instances[i].node].node->mName || channel->mName == instances[i].mesh->mName) morph_of[i] = channel;
  }
  // The clip's span in ticks. One without keys, or with every key at one time (a pose, as a
  // reference SMD or a bind pose clip holds), does not move: no frames, as for a file without
  // clips; the message names the clips that do move.
  const std::pair<double, double> key_times = key_span(animation);
  const double start = key_times.first, end = key_times.second;
  if (!(start < end)) {
    std::string moving;
    for (unsigned a = 0; a < scene->mNumAnimations; ++a) {
      const auto [first, last] = key_span(*scene->mAnimations[a]);
      if (first < last) moving += (moving.empty() ? "" : ", ") + std::to_string(a) + " '" + names[a] + "'";
    }
    char at[64];
    std::snprintf(at, sizeof at, "%g", start / ticks_per_second);
    const std::string pose = start <= end ? std::string("a single pose (every key at ") + at + " s)" : "without keys";
    fail(path + ": clip " + std::to_string(clip) + " '" + names[clip] + "' is " + pose + ": nothing moves; " +
         (moving.empty() ? "the file has no clip that moves; a static mesh is encoded from an OBJ or PLY file"
                         : "the clips that move: " + moving + " (--clip)"));
  }

  // Bones: the node each follows; every vertex's influences.
  struct Skin {
    std::vector<size_t> bone_node;
    std::vector<Matrix> offset;
    std::vector<std::vector<std::pair<uint32_t, double>>> influences;  // per vertex: bone, weight
  };
  std::vector<Skin> skins(instances.size());
  for (size_t i = 0; i < instances.size(); ++i) {
    const aiMesh& mesh = *instances[i].mesh;
    if (!mesh.HasBones()) continue;
    Skin& skin = skins[i];
    skin.influences.resize(mesh.mNumVertices);
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
      const aiBone& bone = *mesh.mBones[b];
      const auto node = node_by_name.find(bone.mName.C_Str());
      if (node == node_by_name.end())
        fail(path + ": mesh '" + mesh.mName.C_Str() + "' has bone '" + bone.mName.C_Str() + "', which is no node of the scene");
      skin.bone_node.push_back(node->second);
      skin.offset.push_back(matrix_of(bone.mOffsetMatrix));
      for (unsigned w = 0; w < bone.mNumWeights; ++w) {
        const aiVertexWeight& weight = bone.mWeights[w];
        if (weight.mVertexId >= mesh.mNumVertices)
          fail(path + ": bone '" + std::string(bone.mName.C_Str()) + "' weighs vertex " + std::to_string(weight.mVertexId) +
               " of mesh '" + mesh.mName.C_Str() + "', which has " + std::to_string(mesh.mNumVertices));
        if (weight.mWeight != 0) skin.influences[weight.mVertexId].emplace_back(b, weight.mWeight);
      }
    }
  }

  Animation out;
  const size_t frames = frame_count(path, start / ticks_per_second, end / ticks_per_second, options.fps);
  {
    char text[300];
    std::snprintf(text, sizeof text, "clip %zu '%s': %.4g s from %.4g s, %zu frames at %g fps", clip, names[clip].c_str(),
                  (end - start) / ticks_per_second, start / ticks_per_second, frames, options.fps);
    out.notes.push_back(text);
  }
  if (other_primitives) out.notes.push_back(std::to_string(other_primitives) + " points and lines dropped");

  Mesh topology;
  for (const Instance& instance : instances) {
    const auto first = uint32_t(topology.positions.size());
    topology.positions.resize(topology.positions.size() + instance.mesh->mNumVertices);
    for (size_t c = 0; c < instance.corners.size(); c += 3)
      topology.faces.push_back({instance.corners[c] + first, instance.corners[c + 1] + first, instance.corners[c + 2] + first});
  }
  if (topology.positions.size() > max_vertex_count) fail(path + ": too many vertices");

  for (size_t f = 0; f < frames; ++f) {
    const double seconds = start / ticks_per_second + double(f) / options.fps;
    const double t = seconds * ticks_per_second;
    std::vector<Matrix> world(nodes.size());
    for (size_t n = 0; n < nodes.size(); ++n) {
      Matrix local = matrix_of(nodes[n].node->mTransformation);
      if (const aiNodeAnim* channel = channel_of[n]) {
        aiVector3D rest_scale, rest_position;
        aiQuaternion rest_rotation;
        nodes[n].node->mTransformation.Decompose(rest_scale, rest_rotation, rest_position);
        const Vec3 position = channel->mNumPositionKeys
                                  ? sample_keys<aiVectorKey, Vec3>(channel->mPositionKeys, channel->mNumPositionKeys, t, lerp, vec_of)
                                  : vec_of(rest_position);
        const Quat rotation = channel->mNumRotationKeys
                                  ? sample_keys<aiQuatKey, Quat>(channel->mRotationKeys, channel->mNumRotationKeys, t,
                                                                 [](const Quat& a, const Quat& b, double u) {
                                                                   return slerp(normalized(a), normalized(b), u);
                                                                 },
                                                                 quat_of)
                                  : quat_of(rest_rotation);
        const Vec3 scale = channel->mNumScalingKeys
                               ? sample_keys<aiVectorKey, Vec3>(channel->mScalingKeys, channel->mNumScalingKeys, t, lerp, vec_of)
                               : vec_of(rest_scale);
        local = compose(position, normalized(rotation), scale);
      }
      world[n] = nodes[n].parent >= 0 ? multiply(world[size_t(nodes[n].parent)], local) : local;
    }
    Mesh frame;
    frame.faces = topology.faces;
    frame.positions.reserve(topology.positions.size());
    for (size_t i = 0; i < instances.size(); ++i) {
      const aiMesh& mesh = *instances[i].mesh;
      const Skin& skin = skins[i];
      std::vector<double> weights(mesh.mNumAnimMeshes, 0.0);
      if (morph_of[i]) weights = morph_weights(*morph_of[i], t, mesh.mNumAnimMeshes);
      else
        for (unsigned k = 0; k < mesh.mNumAnimMeshes; ++k) weights[k] = mesh.mAnimMeshes[k]->mWeight;
      std::vector<Matrix> joints;
      for (size_t b = 0; b < skin.bone_node.size(); ++b) joints.push_back(multiply(world[skin.bone_node[b]], skin.offset[b]));
      for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        Vec3 x = vec_of(mesh.mVertices[v]);
        const Vec3 base = x;
        for (unsigned k = 0; k < mesh.mNumAnimMeshes; ++k) {
          const aiAnimMesh& target = *mesh.mAnimMeshes[k];
          if (weights[k] == 0 || !target.mVertices || target.mNumVertices != mesh.mNumVertices) continue;
          const Vec3 y = vec_of(target.mVertices[v]);  // Assimp's targets are positions, not offsets
          for (int a = 0; a < 3; ++a) x[size_t(a)] += weights[k] * (y[size_t(a)] - base[size_t(a)]);
        }
        if (skin.influences.empty() || skin.influences[v].empty()) {
          x = transform_point(world[instances[i].node], x);
        } else {
          Vec3 skinned{0, 0, 0};
          for (const auto& [bone, weight] : skin.influences[v]) add_skinned(skinned, weight, joints[bone], x);
          x = skinned;
        }
        for (double c : x)
          if (!std::isfinite(c))
            fail(path + ": frame " + std::to_string(f) + ": mesh '" + mesh.mName.C_Str() + "' vertex " + std::to_string(v) +
                 " is not finite");
        frame.positions.push_back(x);
      }
    }
    out.frames.push_back(std::move(frame));
    out.times.push_back(seconds);
  }
  if (options.weld) weld_frames(out);
  return out;
}

}  // namespace d3dmc::meshio
