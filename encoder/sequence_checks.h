// The checks of an encode's options and frames, which analyse_sequence, declared_layout and
// SequenceEncoder share (sequence_layout.cpp).
#pragma once

#include <cstddef>

#include "encoder.h"

namespace d3dmc::enc {

void validate_options(const EncoderConfig& config);
// The frame count and the mesh times, before any frame is read.
void validate_length(size_t frame_count, const EncoderConfig& config);
// Frame i: not empty, finite, its faces within its vertices.
void validate_frame(const meshio::Mesh& frame, size_t i);

}  // namespace d3dmc::enc
