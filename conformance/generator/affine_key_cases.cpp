#include "affine_key_cases.h"

#include <stdexcept>
#include <string>

#include "encoder.h"
#include "stream_edit.h"

namespace d3dmc::conformance {

std::vector<Case> affine_key_cases(const CaseBuilders& build) {
  std::vector<Case> out;
  const std::string fox = "samples/fox-walk";
  {
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::all();
    out.push_back(build.encoded_case(
        "KEYAFFINE_A_1",
        "The affine key geometry (version 1.7) as the reference encoder uses it, every tool on: each affine fit "
        "(clause 8.4.7.1) takes the offsets of the vertex and of its known neighbours from the positions of the "
        "I-mesh of the GOM (KeyPos), not from the reference mesh; the motion deviations are still those of the "
        "decoded motion against the reference.",
        build.sample(22), c, fox + " frames 0-21", ""));
  }
  {
    enc::StreamOverrides overrides;
    overrides.affine_ridge = [](uint32_t mesh) { return int((mesh * 5 / 2) % 4); };
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::all();
    c.gom_length = 5;
    c.lambda = 5e-6;
    c.overrides = &overrides;
    out.push_back(build.encoded_case(
        "KEYAFFINE_B_1",
        "The affine key geometry in GOMs of 5 meshes, every tool on, at a low lambda (cells of every mode, so "
        "that the known neighbours of a vertex differ from mesh to mesh), P-mesh n with affine_prediction_ridge "
        "( 5 n / 2 ) % 4 (a ridge kept, changed, switched off and back), and temporal prediction where it pays "
        "(the reference extrapolated, KeyPos not): KeyPos is that of each GOM's own I-mesh. A decoder that keeps "
        "a vertex's fit from one P-mesh to the next must keep it only for the same known neighbours, ridge and "
        "GOM.",
        build.sample(16), c, fox + " frames 0-15", "overrides: affine_prediction_ridge ( 5 mesh / 2 ) % 4\n"));
  }
  {
    enc::StreamOverrides overrides;
    overrides.min_version_minor = kAffineKeyGeometryVersionMinor;
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::all();
    c.tools.affine_key_geometry = false;
    c.overrides = &overrides;
    out.push_back(build.encoded_case(
        "KEYAFFINE_C_1",
        "A version 1.7 stream with affine prediction on and affine_key_geometry_flag 0 (then reserved_zero_1bit): "
        "the affine fits take their offsets from the reference mesh, as in version 1.4.",
        build.sample(4), c, fox + " frames 0-3", "overrides: version_minor 7\n"));
  }
  // Reject: the reserved bit after affine_key_geometry_flag set.
  {
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::all();
    const std::vector<uint8_t> base = build.encode(build.sample(3), c, "key geometry reject base");
    if (base[5] != kAffineKeyGeometryVersionMinor) throw std::runtime_error("key geometry reject base: not version 1.7");
    const size_t at = unit_at(base, UnitType::sequence_header);
    std::vector<uint8_t> payload = payload_at(base, at);
    // The last byte: the six tool flags of 7.3.3, affine_key_geometry_flag, reserved_zero_1bit.
    payload.back() = uint8_t(payload.back() | 1);
    const std::vector<uint8_t> s = with_payload(base, at, payload);
    expect_rejected("KEYRESERVED_A_1", s, dec::ErrorClass::out_of_range, "reserved_zero_1bit");
    out.push_back(edited_reject(
        "KEYRESERVED_A_1", dec::ErrorClass::out_of_range,
        "A version 1.7 sequence header whose reserved_zero_1bit, after affine_key_geometry_flag, is 1: outside its "
        "range [0, 0] (Table 7-1), rejected as the sequence header is read.",
        s, fox + " frames 0-2, every tool (version 1.7), mode rdo, frame hashes",
        "the last bit of the sequence_header payload set to 1, CRC recomputed"));
  }
  return out;
}

}  // namespace d3dmc::conformance
