#include "texcoord_coder.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include "encoder.h"
#include "syntax.h"

namespace d3dmc::enc {

TexCoordLattice fit_texcoord_lattice(const meshio::Mesh& input, int bits) {
  TexCoordLattice out;
  out.bits = bits;
  double lo[2] = {0, 0}, hi[2] = {0, 0};
  bool first = true;
  for (const auto& t : input.face_texcoords)
    for (uint32_t i : t) {
      const auto& uv = input.texcoords.at(i);
      for (int c = 0; c < 2; ++c) {
        if (first || uv[c] < lo[c]) lo[c] = uv[c];
        if (first || uv[c] > hi[c]) hi[c] = uv[c];
      }
      first = false;
    }
  const double extent = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  out.origin[0] = lo[0];
  out.origin[1] = lo[1];
  out.step = extent > 0 ? extent / double((int64_t{1} << bits) - 1) : 1.0;
  return out;
}

std::vector<std::array<TexCoordPoint, 3>> corner_texcoords(const meshio::Mesh& input, const TexCoordLattice& lattice,
                                                           const std::vector<Triangle>& faces,
                                                           const std::vector<uint32_t>& source_vertex) {
  if (input.face_texcoords.size() != input.faces.size())
    throw EncodeError("texture coordinates: " + std::to_string(input.face_texcoords.size()) + " faces have them, of " +
                      std::to_string(input.faces.size()));
  const int64_t value_max = (int64_t{1} << lattice.bits) - 1;
  auto quantize = [&](uint32_t index) {
    const auto& uv = input.texcoords.at(index);
    TexCoordPoint q;
    for (int c = 0; c < 2; ++c)
      q[c] = int32_t(std::clamp<int64_t>(std::llround((uv[c] - lattice.origin[c]) / lattice.step), 0, value_max));
    return q;
  };
  // Input faces by their vertices rotated to start at the least, with that rotation.
  auto rotation_of = [](const std::array<uint32_t, 3>& t) {
    return t[0] <= t[1] && t[0] <= t[2] ? 0 : t[1] <= t[2] ? 1 : 2;
  };
  std::map<std::array<uint32_t, 3>, std::vector<std::pair<uint32_t, int>>> by_vertices;
  for (uint32_t f = uint32_t(input.faces.size()); f-- > 0;) {
    const auto& t = input.faces[f];
    const int r = rotation_of(t);
    by_vertices[{t[r], t[(r + 1) % 3], t[(r + 2) % 3]}].push_back({f, r});  // reversed: popped in face order
  }
  std::vector<std::array<TexCoordPoint, 3>> out(faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    std::array<uint32_t, 3> t;
    for (int k = 0; k < 3; ++k) t[k] = source_vertex.at(faces[f][k]);
    const int r = rotation_of(t);
    auto it = by_vertices.find({t[r], t[(r + 1) % 3], t[(r + 2) % 3]});
    if (it == by_vertices.end() || it->second.empty())
      throw EncodeError("texture coordinates: decoded face " + std::to_string(f) + " is no face of the input");
    const auto [input_face, input_r] = it->second.back();
    it->second.pop_back();
    // Decoded corner k is vertex t[k]; t[r] is input corner input_r.
    for (int k = 0; k < 3; ++k)
      out[f][k] = quantize(input.face_texcoords[input_face][(input_r + (k - r) + 3) % 3]);
  }
  return out;
}

std::shared_ptr<const TexCoordSet> write_texcoord_data(BitWriter& writer, Tracer& trace, const TexCoordLattice* lattice,
                                                       uint32_t vertex_count, const std::vector<Triangle>& faces,
                                                       const std::vector<std::array<TexCoordPoint, 3>>& corners) {
  auto element = [&](SyntaxElement se, uint64_t value, const std::string& indices = "") {
    trace.element(writer.stream_position(), se, int64_t(value), indices);
    writer.write_bits(value, info(se).bits);
  };
  element(SyntaxElement::texcoord_bits, lattice ? uint64_t(lattice->bits) : 0);
  if (!lattice) return nullptr;
  auto f64 = [&](SyntaxElement se, double value, const std::string& indices) {
    uint64_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    trace.element(writer.stream_position(), se, int64_t(bits), indices);
    writer.write_f64(value);
  };
  auto set = std::make_shared<TexCoordSet>();
  set->bits = lattice->bits;
  for (int c = 0; c < 2; ++c) {
    set->origin[c] = lattice->origin[c];
    f64(SyntaxElement::texcoord_origin, lattice->origin[c], "[" + std::to_string(c) + "]");
  }
  set->step = lattice->step;
  f64(SyntaxElement::texcoord_step, lattice->step, "");
  std::vector<std::vector<uint32_t>> vertex_values(vertex_count);
  set->corners.resize(faces.size());
  TexCoordPoint previous{0, 0};
  for (size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::string where = "[" + std::to_string(f) + "][" + std::to_string(k) + "]";
      std::vector<uint32_t>& used = vertex_values[faces[f][k]];
      const TexCoordPoint& value = corners[f][k];
      size_t found = 0;
      while (found < used.size() && set->values[used[found]] != value) ++found;
      const bool reuse = found < used.size();
      if (!used.empty()) {
        if (trace.on()) trace.element(writer.stream_position(), SyntaxElement::texcoord_reuse_flag, reuse, where);
        writer.write_bit(reuse);
      }
      uint32_t index;
      if (reuse) {
        if (used.size() > 1) {
          if (trace.on()) trace.element(writer.stream_position(), SyntaxElement::texcoord_reuse_idx, int64_t(found), where);
          writer.write_ue(found);
        }
        index = used[found];
      } else {
        for (int c = 0; c < 2; ++c) {
          const int64_t delta = int64_t(value[c]) - previous[c];
          if (trace.on())
            trace.element(writer.stream_position(), SyntaxElement::texcoord_delta, delta, where + "[" + std::to_string(c) + "]");
          writer.write_se(delta);
        }
        index = uint32_t(set->values.size());
        set->values.push_back(value);
        used.push_back(index);
      }
      set->corners[f][k] = index;
      previous = value;
    }
  }
  while (!writer.byte_aligned()) element(SyntaxElement::texcoord_alignment_zero_bit, 0);
  return set;
}

std::shared_ptr<const TexCoordSet> append_texcoord_data(std::vector<uint8_t>* payload, uint64_t payload_bit, Tracer& trace,
                                                        const meshio::Mesh& input, int bits,
                                                        const std::vector<Triangle>& faces,
                                                        const std::vector<uint32_t>& source_vertex) {
  BitWriter writer(payload_bit + 8 * uint64_t(payload->size()));
  const bool has = !input.faces.empty() && input.face_texcoords.size() == input.faces.size();
  TexCoordLattice lattice;
  std::vector<std::array<TexCoordPoint, 3>> corners;
  if (has) {
    lattice = fit_texcoord_lattice(input, bits);
    corners = corner_texcoords(input, lattice, faces, source_vertex);
  }
  auto set = write_texcoord_data(writer, trace, has ? &lattice : nullptr, uint32_t(source_vertex.size()), faces, corners);
  payload->insert(payload->end(), writer.bytes().begin(), writer.bytes().end());
  return set;
}

}  // namespace d3dmc::enc
