#include "proposal.h"

#include <cmath>
#include <filesystem>

#include "bd_table.h"
#include "encoder.h"
#include "results_csv.h"

namespace d3dmc::eval {

namespace {

// Which tools of the table a list switches on, one character per row ("10": the first only).
// Read off the table's flags, so that it needs nothing but the table.
std::string canonical_tools(const std::string& text) {
  enc::CodingTools tools;
  std::string error;
  if (!enc::parse_tools(text, &tools, &error)) throw std::logic_error("tool list " + text + ": " + error);
  std::string key;
  for (const enc::ToolInfo& t : enc::coding_tool_table()) key += tools.*t.flag ? '1' : '0';
  return key;
}

// Adds a configuration running these tools unless one already does; returns its name.
std::string add_config(Ctc* ctc, const CtcConfig& base, const std::string& name, const std::string& label,
                       const std::string& tools) {
  const std::string existing = proposal_config_for(*ctc, tools);
  if (!existing.empty()) return existing;
  CtcConfig c = base;
  c.name = name;
  c.label = label;
  c.tools = tools;
  ctc->configs.push_back(c);
  return name;
}

double time_ratio(const std::vector<PointResult>& rows, const std::string& sequence, const std::string& test,
                  const std::string& reference, bool decode) {
  double t = 0, r = 0;
  for (const PointResult& p : rows) {
    if (p.sequence != sequence) continue;
    const double s = decode ? p.decode_s : p.encode_s;
    if (p.config == test) t += s;
    if (p.config == reference) r += s;
  }
  return t > 0 && r > 0 ? t / r : std::nan("");
}

FamcComparison compare_with_famc(const std::string& sequence, const std::vector<PointResult>& rows,
                                 const FamcAnchors& famc) {
  FamcComparison out;
  out.sequence = sequence;
  out.frames = sequence_size(rows, sequence).frames;
  const size_t n = famc_comparison_kgs().size();
  out.d3dmc_bpvf.assign(n, std::nan(""));
  out.famc_bpvf.assign(n, std::nan(""));
  out.famc_codec.assign(n, "");
  out.bd_rate.reason = "no comparison";
  const auto it = famc.find(sequence);
  if (it == famc.end()) {
    out.note = "no FAMC anchors for this sequence";
    return out;
  }
  const FamcEnvelope envelope(it->second);
  out.famc_frames = envelope.frames();
  if (out.frames != out.famc_frames) {
    out.note = "d3dmc coded " + std::to_string(out.frames) + " frames, FAMC " + std::to_string(out.famc_frames) +
               ": not comparable";
    return out;
  }
  const std::vector<RdPoint> ours = rd_curve(rows, sequence, kAllToolsConfig, "kg");
  out.bd_rate = bd_rate(envelope.curve(), ours);
  for (size_t k = 0; k < n; ++k) {
    const double kg = famc_comparison_kgs()[k];
    out.d3dmc_bpvf[k] = rate_at_distortion(ours, kg);
    const BestRate best = envelope.at(kg);
    out.famc_bpvf[k] = best.bpvf;
    out.famc_codec[k] = best.codec;
  }
  return out;
}

}  // namespace

std::string proposal_config_for(const Ctc& proposal, const std::string& tools) {
  const std::string wanted = canonical_tools(tools);
  for (const CtcConfig& c : proposal.configs)
    if (c.codec == Codec::d3dmc && !c.tools.empty() && canonical_tools(c.tools) == wanted) return c.name;
  return "";
}

Ctc proposal_ctc(const Ctc& conditions) {
  const std::string where = conditions.source;
  if (conditions.configs.size() != 1 || conditions.configs[0].codec != Codec::d3dmc)
    throw CtcError(where + ": the proposal conditions need exactly one d3dmc configuration (its mode, parameters and "
                           "points); the proposal makes one configuration per tool set from it");
  const CtcConfig& base = conditions.configs[0];
  if (!base.tools.empty())
    throw CtcError(where + ":" + std::to_string(base.line) + ": [config " + base.name +
                   "] sets 'tools'; the proposal sets the tools of each configuration itself");
  Ctc out = conditions;
  out.configs.clear();
  out.anchor = add_config(&out, base, kAllToolsConfig, "all tools", "all");
  add_config(&out, base, kPaperConfig, "paper (no tools)", "paper");
  for (const enc::ToolInfo& t : enc::coding_tool_table()) {
    const std::string name = t.name;
    if (t.in_all)
      add_config(&out, base, "all-minus-" + name, "all tools but " + name, "all,-" + name);
    else
      add_config(&out, base, "all-plus-" + name, "all tools + " + name, "all," + name);
    add_config(&out, base, "paper-plus-" + name, "paper + " + name, "paper," + name);
  }
  return out;
}

const std::vector<double>& famc_comparison_kgs() {
  static const std::vector<double> kgs = {0.05, 0.1, 0.2, 0.5};
  return kgs;
}

double geometric_mean(const std::vector<double>& values) {
  double sum = 0;
  int n = 0;
  for (double v : values)
    if (std::isfinite(v) && v > 0) {
      sum += std::log(v);
      ++n;
    }
  return n > 0 ? std::exp(sum / n) : std::nan("");
}

FamcAnchors load_famc_anchors(const Ctc& ctc) {
  FamcAnchors anchors;
  if (ctc.famc_root.empty()) return anchors;
  for (const CtcSequence& s : ctc.sequences) {
    const std::string path = famc_csv_path(ctc.famc_root, s.name);
    if (std::filesystem::exists(path)) anchors[s.name] = read_famc_csv(path);
  }
  return anchors;
}

ProposalReport compute_proposal(const Ctc& proposal, const std::vector<PointResult>& rows, const FamcAnchors& famc) {
  ProposalReport report;
  for (const CtcSequence& s : proposal.sequences) report.sequences.push_back(s.name);
  report.metrics = proposal.bd_metrics;
  for (const enc::ToolInfo& t : enc::coding_tool_table()) {
    const std::string name = t.name;
    for (const bool on : {false, true}) {
      ToolTest test;
      test.tool = name;
      test.description = t.description;
      test.switched_on = on;
      test.in_all = t.in_all;
      // Off: all tools without the tool against all tools with it (for a tool not in all, all
      // against all plus the tool), so that a positive BD-rate is what the tool saves.
      test.test = proposal_config_for(proposal, on ? "paper," + name : t.in_all ? "all,-" + name : "all");
      test.reference = proposal_config_for(proposal, on ? "paper" : t.in_all ? "all" : "all," + name);
      if (test.test.empty() || test.reference.empty())
        throw std::runtime_error("the CTC is not a proposal's: no configuration runs the tools of the " + name + " test");
      for (const std::string& sequence : report.sequences) {
        ToolTestSequence entry;
        for (const std::string& metric : report.metrics)
          entry.bd_rate.push_back(bd_rate(rd_curve(rows, sequence, test.reference, metric),
                                          rd_curve(rows, sequence, test.test, metric)));
        entry.encode_ratio = time_ratio(rows, sequence, test.test, test.reference, false);
        entry.decode_ratio = time_ratio(rows, sequence, test.test, test.reference, true);
        test.sequences.push_back(entry);
      }
      report.tests.push_back(test);
    }
  }
  for (const std::string& sequence : report.sequences) report.famc.push_back(compare_with_famc(sequence, rows, famc));
  return report;
}

}  // namespace d3dmc::eval
