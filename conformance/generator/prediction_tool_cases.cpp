#include "prediction_tool_cases.h"

#include <string>

#include "encoder.h"

namespace d3dmc::conformance {

std::vector<Case> prediction_tool_cases(const CaseBuilders& build) {
  std::vector<Case> out;
  const std::string fox = "samples/fox-walk";
  // Version 1.3: the residual tools.
  {
    enc::EncoderConfig r;
    r.tools = enc::CodingTools::up_to_version_1_3();
    out.push_back(build.encoded_case("RESID_A_1",
                               "The residual tools (version 1.3) as the reference encoder uses them, every tool on: "
                               "the contexts of each mv_residual chosen by the magnitudes of the residuals of the "
                               "vertex's neighbours decoded before it (five context classes, clause 9.3.2), and a "
                               "residual_prediction_weight per P-mesh adding 0 to 3 quarters of those neighbours' "
                               "mean residual to the prediction (clause 8.4.7).",
                               build.sample(22), r, fox + " frames 0-21", ""));
  }
  {
    enc::EncoderConfig r;
    r.tools = enc::CodingTools::paper();
    r.tools.spatial_prediction = r.tools.residual_context = true;
    r.gom_length = 4;
    r.lambda = 2e-6;
    out.push_back(build.encoded_case("RESID_B_1",
                               "Residual contexts alone with spatial prediction (residual_prediction_enabled_flag 0), "
                               "in groups of 4 meshes, a fine lambda: residuals of every context class.",
                               build.sample(12), r, fox + " frames 0-11", ""));
  }
  {
    enc::StreamOverrides overrides;
    overrides.residual_weight = [](uint32_t mesh) { return int(mesh % 4); };
    enc::EncoderConfig r;
    r.tools = enc::CodingTools::paper();
    r.tools.spatial_prediction = r.tools.residual_prediction = true;
    r.overrides = &overrides;
    r.lambda = 5e-6;
    out.push_back(build.encoded_case("RESID_C_1",
                               "Residual prediction alone with spatial prediction (residual_context_enabled_flag 0): "
                               "P-mesh n uses residual_prediction_weight n % 4, whatever lowers J.",
                               build.sample(9), r, fox + " frames 0-8", "overrides: residual_prediction_weight mesh % 4\n"));
  }
  {
    enc::StreamOverrides overrides;
    overrides.min_version_minor = 3;
    enc::EncoderConfig r;
    r.tools = enc::CodingTools::up_to_version_1_2();
    r.overrides = &overrides;
    out.push_back(build.encoded_case("RESID_D_1",
                               "A version 1.3 stream whose sequence header disables both residual tools "
                               "(residual_context_enabled_flag 0, residual_prediction_enabled_flag 0, then "
                               "reserved_zero_3bits): the P-mesh headers carry no residual_prediction_weight and "
                               "every mv_residual uses context class 0.",
                               build.sample(4), r, fox + " frames 0-3", "overrides: version_minor 3\n"));
  }
  // Version 1.4: affine prediction.
  {
    enc::EncoderConfig a;
    a.tools = enc::CodingTools::up_to_version_1_4();
    out.push_back(build.encoded_case(
        "AFFINE_A_1",
        "Affine prediction (version 1.4) as the reference encoder uses it, every tool on: the prediction of each "
        "vertex of a predicted cell corrected by a ridge-regularized affine fit of its known neighbours' reference "
        "positions to their decoded motion (clause 8.4.7.1), with an affine_prediction_ridge per P-mesh.",
        build.sample(22), a, fox + " frames 0-21", ""));
  }
  {
    enc::StreamOverrides overrides;
    overrides.affine_ridge = [](uint32_t mesh) { return int(mesh % 4); };
    enc::EncoderConfig a;
    a.tools = enc::CodingTools::paper();
    a.tools.spatial_prediction = a.tools.affine_prediction = true;
    a.overrides = &overrides;
    a.lambda = 5e-6;
    out.push_back(build.encoded_case(
        "AFFINE_B_1",
        "Affine prediction alone with spatial prediction (residual tools off): P-mesh n uses "
        "affine_prediction_ridge n % 4 (no fit, then the three ridges), whatever lowers J; fits over two to eight "
        "known neighbours, offsets scaled and the vertex's own offset clipped.",
        build.sample(9), a, fox + " frames 0-8", "overrides: affine_prediction_ridge mesh % 4\n"));
  }
  {
    enc::StreamOverrides overrides;
    overrides.min_version_minor = 4;
    enc::EncoderConfig a;
    a.tools = enc::CodingTools::up_to_version_1_3();
    a.overrides = &overrides;
    out.push_back(build.encoded_case(
        "AFFINE_C_1",
        "A version 1.4 stream whose sequence header disables affine prediction (affine_prediction_enabled_flag 0, "
        "then reserved_zero_2bits) with the residual tools on: the P-mesh headers carry no affine_prediction_ridge.",
        build.sample(4), a, fox + " frames 0-3", "overrides: version_minor 4\n"));
  }
  return out;
}

}  // namespace d3dmc::conformance
