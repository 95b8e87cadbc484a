#include "texcoord_cases.h"

#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>

#include "encoder.h"
#include "stream_edit.h"
#include "synthetic_meshes.h"

namespace d3dmc::conformance {

void add_chart_texcoords(std::vector<meshio::Mesh>* frames) {
  if (frames->empty()) return;
  const meshio::Mesh& first = frames->front();
  double lo[3], hi[3];
  for (int c = 0; c < 3; ++c) lo[c] = hi[c] = first.positions.front()[c];
  for (const auto& p : first.positions)
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
  std::vector<std::array<double, 2>> texcoords;
  std::vector<std::array<uint32_t, 3>> face_texcoords;
  std::map<std::pair<uint32_t, int>, uint32_t> index_of;  // (vertex, chart) -> vt
  for (const auto& t : first.faces) {
    const auto &a = first.positions[t[0]], &b = first.positions[t[1]], &c = first.positions[t[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (std::fabs(n[k]) > std::fabs(n[axis])) axis = k;
    const int chart = 2 * axis + (n[axis] < 0);
    std::array<uint32_t, 3> corner{};
    for (int k = 0; k < 3; ++k) {
      auto [it, added] = index_of.try_emplace({t[k], chart}, uint32_t(texcoords.size()));
      if (added) {
        const auto& p = first.positions[t[k]];
        const int a0 = (axis + 1) % 3, a1 = (axis + 2) % 3;
        const double s = (p[a0] - lo[a0]) / (hi[a0] - lo[a0]), r = (p[a1] - lo[a1]) / (hi[a1] - lo[a1]);
        texcoords.push_back({(chart % 3 + s * 0.96 + 0.02) / 3.0, (chart / 3 + r * 0.96 + 0.02) / 2.0});
      }
      corner[k] = it->second;
    }
    face_texcoords.push_back(corner);
  }
  for (meshio::Mesh& frame : *frames) {
    frame.texcoords = texcoords;
    frame.face_texcoords = face_texcoords;
  }
}

namespace {

// The texcoord_data( ) of the first I-mesh of a stream made with UVs starts where the I-mesh
// payload of the same stream made without them ends (the same Draco payload and order code).
size_t texcoord_offset(const CaseBuilders& build, const std::vector<meshio::Mesh>& frames, enc::EncoderConfig c) {
  c.texcoords = false;
  const std::vector<uint8_t> plain = build.encode(frames, c, "texture coordinate reject base without UVs");
  return payload_at(plain, unit_at(plain, UnitType::i_mesh)).size();
}

}  // namespace

std::vector<Case> texcoord_cases(const CaseBuilders& build) {
  std::vector<Case> out;
  const std::string fox = "samples/fox-walk";
  {
    std::vector<meshio::Mesh> frames = build.sample(12);
    add_chart_texcoords(&frames);
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::all();
    c.gom_length = 4;
    out.push_back(build.encoded_case(
        "TEXCOORD_A_1",
        "Texture coordinates (version 1.8) with seams, every tool on, GOMs of 4 meshes: each I-mesh carries "
        "texcoord_data( ) (clause 7.3.4.2), 16-bit UVs of every face corner in the decoded face order, a vertex "
        "between charts having several (texcoord_reuse_flag 0 at a vertex that has one, texcoord_reuse_idx "
        "among several); the frame records of 8.6 hold the UVs of every frame of the GOM.",
        frames, c, fox + " frames 0-11, UVs of six planar charts (one per normal direction) made from frame 0",
        "texcoord_bits: 16\n"));
  }
  {
    std::vector<meshio::Mesh> frames = grid_sequence(9, 8);
    for (size_t f = 0; f < 4; ++f) {
      meshio::Mesh& m = frames[f];
      m.texcoords.clear();
      for (const auto& p : frames[0].positions) m.texcoords.push_back({p[0] * 0.25 - 1.0, p[1] * 0.5});
      m.face_texcoords = m.faces;
    }
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::all();
    c.gom_length = 4;
    c.texcoord_bits = 24;
    c.preserve_order = false;
    out.push_back(build.encoded_case(
        "TEXCOORD_B_1",
        "Texture coordinates of 24 bits (texcoord_bits at its maximum, coordinates 0 and 2^24 - 1 reached) in "
        "Draco's vertex order, one per vertex, on frames 0-3; frames 4-7 have none, so the I-mesh of the second "
        "GOM has texcoord_bits 0 and its frame records hold no UVs.",
        frames, c, "a 9 x 9 grid, 8 frames, UVs (x / 4 - 1, y / 2) of frame 0 on frames 0-3 only",
        "texcoord_bits: 24\n"));
  }
  {
    enc::StreamOverrides overrides;
    overrides.min_version_minor = kTexCoordVersionMinor;
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::all();
    c.overrides = &overrides;
    out.push_back(build.encoded_case(
        "TEXCOORD_C_1",
        "A version 1.8 stream with texcoord_enabled_flag 0 (in place of the reserved_zero_1bit of version "
        "1.7): no I-mesh carries texcoord_data( ).",
        build.sample(4), c, fox + " frames 0-3", "overrides: version_minor 8\n"));
  }
  // Rejects: texcoord_data( ) of the first I-mesh edited.
  std::vector<meshio::Mesh> frames = build.sample(3);
  add_chart_texcoords(&frames);
  enc::EncoderConfig c;
  c.tools = enc::CodingTools::all();
  const std::vector<uint8_t> base = build.encode(frames, c, "texture coordinate reject base");
  if (base[5] != kTexCoordVersionMinor) throw std::runtime_error("texture coordinate reject base: not version 1.8");
  const size_t at = unit_at(base, UnitType::i_mesh);
  const std::vector<uint8_t> payload = payload_at(base, at);
  const size_t offset = texcoord_offset(build, frames, c);
  const std::string how = fox + " frames 0-2 with six-chart UVs, every tool (version 1.8), mode rdo, frame hashes";
  {
    std::vector<uint8_t> p = payload;
    p.at(offset) = 25;
    const std::vector<uint8_t> s = with_payload(base, at, p);
    expect_rejected("TEXBITS_A_1", s, dec::ErrorClass::out_of_range, "texcoord_bits");
    out.push_back(edited_reject("TEXBITS_A_1", dec::ErrorClass::out_of_range,
                                "An I-mesh whose texcoord_bits is 25: outside its range [0, 24] (Table 7-1).", s, how,
                                "texcoord_bits of the first i_mesh set to 25, CRC recomputed"));
  }
  {
    std::vector<uint8_t> p = payload;
    const double zero = 0.0;
    uint64_t bits;
    std::memcpy(&bits, &zero, sizeof bits);
    for (int i = 0; i < 8; ++i) p.at(offset + 17 + i) = uint8_t(bits >> (56 - 8 * i));
    const std::vector<uint8_t> s = with_payload(base, at, p);
    expect_rejected("TEXSTEP_A_1", s, dec::ErrorClass::out_of_range, "texcoord_step");
    out.push_back(edited_reject("TEXSTEP_A_1", dec::ErrorClass::out_of_range,
                                "An I-mesh whose texcoord_step is 0: the step of the texture coordinate lattice "
                                "must be positive (clause 7.4.4.2).",
                                s, how, "texcoord_step of the first i_mesh set to 0.0, CRC recomputed"));
  }
  {
    std::vector<uint8_t> p = payload;
    p.resize(offset + (p.size() - offset) / 2);
    const std::vector<uint8_t> s = with_payload(base, at, p);
    expect_rejected("TEXTRUNC_A_1", s, dec::ErrorClass::truncated, "unit ends inside texcoord_");
    out.push_back(edited_reject("TEXTRUNC_A_1", dec::ErrorClass::truncated,
                                "An I-mesh payload that ends halfway through its texcoord_data( ) (unit_size "
                                "and CRC-32 consistent): the corners' texture coordinates are truncated.",
                                s, how, "the first i_mesh payload cut halfway through texcoord_data( ), unit_size and CRC recomputed"));
  }
  return out;
}

}  // namespace d3dmc::conformance
