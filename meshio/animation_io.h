// Animation files, each holding a whole sequence: glTF 2.0 (.gltf, .glb; morph-target and skinned
// animations baked to frames), Quake MD2 (.md2), point caches (.pc2, .mdd) over a base mesh,
// VRML97 (.wrl: an IndexedFaceSet driven by a CoordinateInterpolator, MPEG-4 AFX's input), and
// through Assimp Collada (.dae), FBX (.fbx), MD5 (.md5mesh beside its .md5anim), DirectX (.x),
// MilkShape 3D (.ms3d), Blitz3D (.b3d) and Valve SMD (.smd): skinned, node and morph animations
// baked to frames.
// Read into frames of one connectivity; written from them. Every error names the file and the
// element, line or byte offset.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mesh_io.h"

namespace d3dmc::meshio {

struct AnimationOptions {
  double fps = 30;               // glTF, Assimp: the rate the animation is baked at
  std::string clip;              // glTF, Assimp: the animation by name or index; empty: the first
  bool weld = true;              // glTF, Assimp: merge vertices that coincide in every frame
  std::string base_mesh;         // .pc2, .mdd: the mesh (OBJ or PLY) whose faces the points use
  ReadOptions read;              // limits for every file read
};

// Welding: vertex i of the file became vertex `welded[i]` of the frames; `faces` are the file's
// faces over its own vertices, so that frames can be written back unwelded (unweld()).
struct WeldMap {
  std::vector<uint32_t> welded;
  std::vector<std::array<uint32_t, 3>> faces;
  bool empty() const { return welded.empty(); }
};

struct Animation {
  std::vector<Mesh> frames;
  std::vector<double> times;              // seconds, one per frame; empty when the file has no timing
  std::vector<std::string> frame_names;   // MD2 frame names; empty otherwise
  std::vector<std::string> notes;         // what the reader did: clip chosen, vertices welded, ...
  WeldMap weld;                           // empty unless vertices were welded
};

// Is the file an animation file by its extension (.gltf, .glb, .md2, .pc2, .mdd, .wrl, or one
// that goes to Assimp)?
bool is_animation_file(const std::string& path);

// Reads an animation file (by extension, case-insensitive).
Animation read_animation(const std::string& path, const AnimationOptions& options = {});

// Each reader on its own.
Animation read_gltf(const std::string& path, const AnimationOptions& options);
Animation read_md2(const std::string& path, const ReadOptions& options = {});
Animation read_point_cache(const std::string& path, const Mesh& base, const ReadOptions& options = {});
Animation read_vrml(const std::string& path, const ReadOptions& options = {});
// Assimp's formats with animation: .dae, .fbx, .md5mesh, .x, .ms3d, .b3d, .smd (the formats
// read here on their own, OBJ, PLY, glTF, MD2, never go to it). A file without animation is an
// error that says how to encode a static mesh; Assimp's own error text is kept in the message.
bool is_assimp_file(const std::string& path);
Animation read_assimp(const std::string& path, const AnimationOptions& options);

// Frames of one connectivity written as one file (by extension):
//  .gltf, .glb  one mesh whose first frame is the base and every later frame a morph target,
//               weights animated (linear) so that frame k shows at times[k]; positions as floats
//  .pc2         Blender / 3ds Max point cache 2 (floats; start frame 0, sample rate 1)
//  .mdd         LightWave / Blender MDD (big-endian floats, a time per frame)
//  .wrl         VRML97: the first frame as an IndexedFaceSet, every frame a key of a
//               CoordinateInterpolator over one TimeSensor cycle (9 significant digits)
// `times` in seconds, one per frame. Faces are not in a point cache: its base mesh is the input's.
bool is_animation_output(const std::string& path);
void write_animation(const std::string& path, const std::vector<Mesh>& frames, const std::vector<double>& times,
                     const WriteOptions& options = {});

// Merges vertices whose positions are equal in every frame (first occurrence first) and drops
// faces that then repeat a vertex. Returns the map from the old vertices to the new.
WeldMap weld_by_position(std::vector<Mesh>& frames);

// A frame over the welded vertices written back over the file's own vertices and faces.
Mesh unweld(const Mesh& frame, const WeldMap& map);

// Weld maps saved beside a stream, so that a decoder can write frames unwelded.
void write_weld_map(const std::string& path, const WeldMap& map);
WeldMap read_weld_map(const std::string& path);

}  // namespace d3dmc::meshio
