// The registry of the coding tools beyond the paper (encoder.h).
#include <sstream>

#include "encoder.h"

namespace d3dmc::enc {

const std::vector<ToolInfo>& coding_tool_table() {
  static const std::vector<ToolInfo> table = {
      {"spatial", "spatial prediction: cell_mode predicted, each vertex's motion from its decoded mesh neighbours",
       &CodingTools::spatial_prediction},
      {"temporal", "temporal prediction: a P-mesh may extrapolate its reference with 1/2, 3/4 or all of its velocity",
       &CodingTools::temporal_prediction},
      {"order-map", "I-mesh order through edgebreaker by a CABAC-coded point-to-vertex map (intra_order_mode 4), "
       "non-manifold meshes included; the smallest of the I-mesh codes is taken",
       &CodingTools::order_map},
      {"intra-shift", "I-mesh on a lattice up to 8 times coarser (intra_lattice_shift) where that lowers D + lambda R",
       &CodingTools::intra_shift},
      {"lattice", "mesh lattice: a P-mesh whose input lies on a grid of its own (as per-frame quantized formats "
       "store it) is snapped to that grid, its motion coded in grid steps, where that lowers D + lambda R",
       &CodingTools::mesh_lattice},
      {"residual-contexts", "(version 1.3) the contexts of a predicted vertex's residual chosen by the magnitudes of "
       "the residuals of its neighbours coded before it, in five classes (with spatial prediction only: from the paper "
       "alone it changes nothing)",
       &CodingTools::residual_context},
      {"residual-prediction", "(version 1.3) a predicted vertex's prediction plus 0, 1/4, 1/2 or 3/4 of the mean "
       "residual of its neighbours coded before it, the share chosen per P-mesh (with spatial prediction only); "
       "not in all: with affine prediction and the uniform step it no longer pays for its encode time",
       &CodingTools::residual_prediction, false},
      {"affine-prediction", "(version 1.4) a predicted vertex's prediction corrected by a ridge-regularized affine "
       "fit of the reference positions of its known neighbours to their decoded motion (rotation, shear, scaling "
       "of the neighbourhood), the ridge chosen per P-mesh (with spatial prediction only)",
       &CodingTools::affine_prediction},
      {"uniform-step", "(encoder only, no syntax) one quantization step for the x, y and z motion of a P-mesh, every "
       "coded mv_range the largest of the three, rather than a step per component's own range: the squared error "
       "weighs the components alike, so a finer step on the component that moves least buys little",
       &CodingTools::uniform_step},
      {"lean-header", "(version 1.5) the P-mesh header codes one mv_range where the three are equal (as the "
       "uniform step makes them) and octree_max_depth as its distance below the octree's RootLog2, one bit where "
       "cells may split down to unit size (the RD search and the fixed coder): a stream with any tool of version 1.1 "
       "or later is then version 1.5",
       &CodingTools::lean_header},
      {"compact-header", "(version 1.6) after the first P-mesh of a GOM, the P-mesh header takes mv_quant_bits, "
       "octree_depth_reduction and the four binarization parameters from the previous P-mesh with one "
       "p_header_inherit_flag (the encoder keeps the previous binarization where its estimated cost is within the "
       "bits saved), and codes mv_range as a signed difference from the previous P-mesh's; every unit codes its "
       "unit_size in 1 to 5 bytes of 7 bits rather than 4: a stream with any tool of version 1.1 or later is then "
       "version 1.6 (with lean-header only, whose header it extends)",
       &CodingTools::compact_header},
      {"affine-key", "(version 1.7) the affine fit takes its offsets from the positions of the GOM's I-mesh "
       "rather than from the reference mesh's: a vertex's fit is then the same in every P-mesh of the GOM where "
       "the same neighbours are known, so that a decoder computes it once and keeps it (with affine-prediction, "
       "lean-header and compact-header only, whose P-mesh header version 1.7 keeps); for decoding speed, "
       "at about the rate of the fit on the reference",
       &CodingTools::affine_key_geometry, true, true},
  };
  return table;
}

CodingTools CodingTools::all() {
  CodingTools tools;
  for (const ToolInfo& t : coding_tool_table()) tools.*t.flag = t.in_all;
  return tools;
}

CodingTools CodingTools::up_to_version_1_2() {
  CodingTools tools = up_to_version_1_3();
  tools.residual_context = tools.residual_prediction = false;
  return tools;
}

CodingTools CodingTools::up_to_version_1_3() {
  CodingTools tools = up_to_version_1_4();
  tools.affine_prediction = false;
  return tools;
}

CodingTools CodingTools::up_to_version_1_4() {
  CodingTools tools = up_to_version_1_5();
  tools.uniform_step = false;
  tools.lean_header = false;
  return tools;
}

CodingTools CodingTools::up_to_version_1_5() {
  CodingTools tools = up_to_version_1_6();
  tools.compact_header = false;
  return tools;
}

CodingTools CodingTools::up_to_version_1_6() {
  CodingTools tools;
  for (const ToolInfo& t : coding_tool_table()) tools.*t.flag = true;
  tools.affine_key_geometry = false;
  return tools;
}

bool CodingTools::any() const {
  CodingTools with_syntax = *this;
  with_syntax.uniform_step = false;
  with_syntax.lean_header = false;
  with_syntax.compact_header = false;
  with_syntax.affine_key_geometry = false;  // nothing without affine prediction, which counts
  return !(with_syntax == paper());
}

bool parse_tools(const std::string& text, CodingTools* tools, std::string* error) {
  CodingTools out = CodingTools::paper();
  std::stringstream list(text);
  std::string item;
  bool first = true;
  while (std::getline(list, item, ',')) {
    if (item == "paper" || item == "all") {
      if (!first) {
        *error = "'" + item + "' may only start the tool list";
        return false;
      }
      out = item == "all" ? CodingTools::all() : CodingTools::paper();
      first = false;
      continue;
    }
    const bool off = !item.empty() && item[0] == '-';
    const std::string name = off ? item.substr(1) : item;
    const ToolInfo* found = nullptr;
    for (const ToolInfo& t : coding_tool_table())
      if (name == t.name) found = &t;
    if (!found) {
      std::string names;
      for (const ToolInfo& t : coding_tool_table()) names += std::string(names.empty() ? "" : ", ") + t.name;
      *error = "unknown coding tool '" + name + "' (paper, all, " + names + ")";
      return false;
    }
    out.*found->flag = !off;
    first = false;
  }
  if (first) {
    *error = "the tool list is empty";
    return false;
  }
  *tools = out;
  return true;
}

std::string tools_text(const CodingTools& tools) {
  if (tools == CodingTools::paper()) return "paper";
  if (tools == CodingTools::all()) return "all";
  std::string text;
  for (const ToolInfo& t : coding_tool_table())
    if (tools.*t.flag) text += std::string(text.empty() ? "" : ",") + t.name;
  return text;
}

}  // namespace d3dmc::enc
