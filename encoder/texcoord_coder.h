// Texture coordinates of an I-mesh (version 1.8, 7.3.4.2): quantized to a lattice of their own
// and coded per face corner in the decoder's face order (clause 8.3.5 is the decoding).
#pragma once

#include <memory>
#include <vector>

#include "bit_writer.h"
#include "canonical.h"
#include "mesh_io.h"
#include "trace_format.h"

namespace d3dmc::enc {

inline constexpr int kDefaultTexCoordBits = 16;

// The lattice of the UVs the faces of `input` use: origin the least u and v, step the larger
// extent over 2^bits - 1 (1 where every UV is the same), so that each coordinate is off by at
// most step / 2.
struct TexCoordLattice {
  int bits = kDefaultTexCoordBits;
  double origin[2] = {0, 0};
  double step = 1;
};
TexCoordLattice fit_texcoord_lattice(const meshio::Mesh& input, int bits);

// The quantized UV of every corner of the decoded faces (`faces`, in output vertex indices, as
// IntraCoded::faces), found through source_vertex (output vertex -> input vertex) on the input
// face with the same vertices in the same cyclic order. Throws EncodeError when a decoded face
// has no such input face.
std::vector<std::array<TexCoordPoint, 3>> corner_texcoords(const meshio::Mesh& input, const TexCoordLattice& lattice,
                                                           const std::vector<Triangle>& faces,
                                                           const std::vector<uint32_t>& source_vertex);

// Writes texcoord_data( ) (byte aligned before and after) and returns what the decoder
// reconstructs; lattice null: texcoord_bits 0 (the GOM carries none) and a null result.
std::shared_ptr<const TexCoordSet> write_texcoord_data(BitWriter& writer, Tracer& trace, const TexCoordLattice* lattice,
                                                       uint32_t vertex_count, const std::vector<Triangle>& faces,
                                                       const std::vector<std::array<TexCoordPoint, 3>>& corners);

// Appends an I-mesh's texcoord_data( ) to its payload (payload_bit: the stream bit position of
// the payload's first bit): input's UVs on the lattice fitted with `bits`, or texcoord_bits 0
// where input has none. Returns what the decoder reconstructs (null for none).
std::shared_ptr<const TexCoordSet> append_texcoord_data(std::vector<uint8_t>* payload, uint64_t payload_bit, Tracer& trace,
                                                        const meshio::Mesh& input, int bits,
                                                        const std::vector<Triangle>& faces,
                                                        const std::vector<uint32_t>& source_vertex);

}  // namespace d3dmc::enc
