// The proposal workflow: every coding tool of enc::coding_tool_table() switched off from the
// all-tools configuration and switched on from the paper's configuration, each with its
// BD-rates and its encode and decode time ratios, and the all-tools configuration against
// FAMC's best transform. A new row of the tool table is a new pair of tests, with nothing else
// to change.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "bjontegaard.h"
#include "ctc_config.h"
#include "famc_anchors.h"
#include "point_runner.h"

namespace d3dmc::eval {

// The configuration every tool test starts from or ends at, and the one compared with FAMC.
inline const char* kAllToolsConfig = "all";
inline const char* kPaperConfig = "paper";

// The configurations of a proposal run, made from the conditions' one d3dmc configuration (its
// mode, parameters and points; it sets no tools): "all", "paper", then for every tool
// "all-minus-<tool>" (for a tool not in enc::CodingTools::all(), "all-plus-<tool>") and
// "paper-plus-<tool>". A tool set already in the list is not run twice
// (with one tool, all-minus-it is paper). The anchor becomes "all". Throws CtcError naming the
// line when the conditions do not have exactly one d3dmc configuration, or when it sets tools.
Ctc proposal_ctc(const Ctc& conditions);

// The name of the configuration that runs a tool set in a proposal CTC ("" when none does).
std::string proposal_config_for(const Ctc& proposal, const std::string& tools);

// The KGs (%) of the rate-ratio table against FAMC.
const std::vector<double>& famc_comparison_kgs();

struct ToolTestSequence {
  std::vector<BdResult> bd_rate;  // one per BD metric of the CTC, test against reference
  double encode_ratio = 0;        // summed encode time of the test's points over the reference's
  double decode_ratio = 0;        // NaN when a sum is zero
};

struct ToolTest {
  std::string tool, description;
  bool switched_on = false;  // false: all tools but this one, against all tools (a tool not in
                             // all: all tools against all plus this one);
                             // true: the paper's configuration plus this tool, against the paper's
  bool in_all = true;        // enc::ToolInfo::in_all
  std::string test, reference;  // configuration names
  std::vector<ToolTestSequence> sequences;  // in CTC order
};

struct FamcComparison {
  std::string sequence;
  std::string note;       // why there is no comparison (no anchors, other frame counts), else empty
  size_t frames = 0, famc_frames = 0;
  BdResult bd_rate;       // all tools against FAMC's envelope, KG axis
  std::vector<double> d3dmc_bpvf, famc_bpvf;  // at famc_comparison_kgs(); NaN outside a curve
  std::vector<std::string> famc_codec;        // the best transform there
};

struct ProposalReport {
  std::vector<std::string> sequences;  // CTC order
  std::vector<std::string> metrics;    // the CTC's BD metrics
  std::vector<ToolTest> tests;         // per tool: switched off, then switched on
  std::vector<FamcComparison> famc;    // per sequence
};

// FAMC anchors per sequence name; a sequence without them is left out of the map.
using FamcAnchors = std::map<std::string, std::vector<FamcPoint>>;

// Reads famc-<sequence>.csv for every sequence from the CTC's famc_root. A missing file leaves
// its sequence out (the report says so); a malformed one throws.
FamcAnchors load_famc_anchors(const Ctc& ctc);

ProposalReport compute_proposal(const Ctc& proposal, const std::vector<PointResult>& rows, const FamcAnchors& famc);

// The geometric mean of the finite, positive values; NaN when there is none.
double geometric_mean(const std::vector<double>& values);

}  // namespace d3dmc::eval
