// 7.3.4.2 texcoord_data( ) and its decoding process, 8.3.5 (version 1.8): the static texture
// coordinates of an I-mesh's face corners.
#pragma once

#include <memory>
#include <vector>

#include "bit_reader.h"
#include "canonical.h"
#include "tracer.h"

namespace d3dmc::dec {

// Parses texcoord_data( ) for the decoded faces of an I-mesh (in output vertex indices), up to
// and including its alignment bits. Returns null when texcoord_bits is 0 (the GOM carries no
// texture coordinates). Throws SyntaxFailure naming the element and the corner.
std::shared_ptr<const TexCoordSet> decode_texcoords(BitReader& reader, Tracer& trace, uint32_t vertex_count,
                                                    const std::vector<Triangle>& faces);

}  // namespace d3dmc::dec
