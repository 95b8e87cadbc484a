// 7.3.4 i_mesh( ) and its decoding process, 8.3.
#pragma once

#include "bit_reader.h"
#include "decoder.h"
#include "levels.h"
#include "tracer.h"

namespace d3dmc::dec {

// Parses and decodes one I-mesh payload into frame (positions and faces). Throws SyntaxFailure.
void decode_i_mesh(BitReader& reader, const SequenceHeader& sequence, const DecoderLimits& limits, Tracer& trace,
                   LatticeFrame* frame);

}  // namespace d3dmc::dec
