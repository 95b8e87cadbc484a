#include "proposal_page.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "bd_table.h"
#include "encoder.h"
#include "rd_plots.h"
#include "results_csv.h"
#include "results_page.h"
#include "svg_plot.h"

namespace d3dmc::eval {

namespace {

// Right-aligned in width characters (UTF-8 characters, not bytes: "×" is one).
std::string right(const std::string& text, size_t width) {
  size_t chars = 0;
  for (unsigned char c : text)
    if ((c & 0xC0) != 0x80) ++chars;
  return std::string(chars < width ? width - chars : 0, ' ') + text;
}

std::string percent_text(double v) {
  if (!std::isfinite(v)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%+.1f %%", v);
  return text;
}

std::string fixed_text(double v, const char* format) {
  if (!std::isfinite(v)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

std::string transform_name(const std::string& codec) {
  if (codec == "famc-dct") return "DCT";
  if (codec == "famc-ld") return "LD";
  if (codec == "famc-lifting") return "lifting";
  return codec;
}

std::string test_text(const ToolTest& t) {
  if (t.switched_on) return "on, from the paper";
  return t.in_all ? "off, from all tools" : "off (not in all tools), against all + it";
}

// The mean over sequences of the valid BD-rates of one test and metric; *count: how many.
double mean_bd(const ToolTest& t, size_t metric, int* count) {
  double sum = 0;
  int n = 0;
  for (const ToolTestSequence& s : t.sequences)
    if (s.bd_rate[metric].valid) {
      sum += s.bd_rate[metric].percent;
      ++n;
    }
  *count = n;
  return n ? sum / double(n) : std::nan("");
}

std::string mean_bd_text(const ToolTest& t, size_t metric) {
  int count = 0;
  const double mean = mean_bd(t, metric, &count);
  std::string text = percent_text(mean);
  if (count > 0 && count < int(t.sequences.size()))
    text += " (" + std::to_string(count) + " of " + std::to_string(t.sequences.size()) + ")";
  return text;
}

double mean_ratio(const ToolTest& t, bool decode) {
  std::vector<double> ratios;
  for (const ToolTestSequence& s : t.sequences) ratios.push_back(decode ? s.decode_ratio : s.encode_ratio);
  return geometric_mean(ratios);
}

// "0.85 (8.1 / 9.5 lifting)": d3dmc's rate over FAMC's best at one KG.
std::string famc_cell(const FamcComparison& f, size_t k) {
  if (!f.note.empty()) return "n/a";
  const double ours = f.d3dmc_bpvf[k], theirs = f.famc_bpvf[k];
  if (!std::isfinite(theirs)) return "n/a (FAMC range)";
  if (!std::isfinite(ours)) return "n/a (d3dmc range)";
  char text[96];
  std::snprintf(text, sizeof text, "%.2f (%.1f / %.1f %s)", ours / theirs, ours, theirs,
                transform_name(f.famc_codec[k]).c_str());
  return text;
}

std::string famc_bd_text(const FamcComparison& f) {
  if (!f.note.empty()) return "n/a: " + f.note;
  return f.bd_rate.valid ? format_percent(f.bd_rate) : "n/a: " + f.bd_rate.reason;
}

// How the tables name a metric column: KG for kg, the others as they are.
std::string metric_name(const std::string& metric) { return metric == "kg" ? "KG" : metric; }

std::string kg_heading(double kg) { return "KG " + fixed_text(kg, "%g"); }

// A Markdown table of one value per (test, sequence), with a last column of means.
void per_sequence_table(std::ostringstream& page, const ProposalReport& r,
                        const std::function<std::string(const ToolTest&, size_t)>& cell,
                        const std::function<std::string(const ToolTest&)>& mean, const std::string& mean_name) {
  page << "| tool | test |";
  for (const std::string& s : r.sequences) page << " " << s << " |";
  page << " " << mean_name << " |\n|---|---|";
  for (size_t i = 0; i <= r.sequences.size(); ++i) page << "---:|";
  page << "\n";
  for (const ToolTest& t : r.tests) {
    page << "| " << t.tool << " | " << test_text(t) << " |";
    for (size_t s = 0; s < r.sequences.size(); ++s) page << " " << cell(t, s) << " |";
    page << " " << mean(t) << " |\n";
  }
}

std::string tools_of(const CtcConfig& c) {
  if (c.tools.empty()) return "the encoder's default";
  enc::CodingTools tools;
  std::string error;
  if (!enc::parse_tools(c.tools, &tools, &error)) return c.tools;
  std::string on;
  size_t count = 0;
  for (const enc::ToolInfo& t : enc::coding_tool_table())
    if (tools.*t.flag) {
      on += (on.empty() ? "" : ", ") + std::string(t.name);
      ++count;
    }
  if (count == 0) return "paper (none)";
  return count == enc::coding_tool_table().size() ? "all (" + on + ")" : on;
}

}  // namespace

std::vector<RdPlotFile> write_famc_plots(const Ctc& proposal, const std::vector<PointResult>& rows,
                                         const FamcAnchors& famc, const std::string& folder) {
  std::filesystem::create_directories(folder);
  std::vector<RdPlotFile> files;
  for (const CtcSequence& sequence : proposal.sequences) {
    const auto anchors = famc.find(sequence.name);
    if (anchors == famc.end()) continue;
    const auto [frames, vertices] = sequence_size(rows, sequence.name);
    PlotSpec spec;
    spec.title = sequence.name + " (" + std::to_string(vertices) + " vertices, " + std::to_string(frames) +
                 " frames): d3dmc and FAMC";
    spec.x = {"rate (bits per vertex per frame, log)", true};
    spec.y = {"Karni-Gotsman error KG (%, log)", true};
    std::vector<PlotSeries> series;
    for (const char* config : {kAllToolsConfig, kPaperConfig}) {
      const CtcConfig* c = proposal.find_config(config);
      PlotSeries s;
      s.label = "d3dmc, " + (c ? c->label : std::string(config));
      for (const PointResult& r : rows)
        if (r.sequence == sequence.name && r.config == config) s.points.push_back({r.bpvf, r.kg});
      series.push_back(std::move(s));
    }
    const FamcEnvelope envelope(anchors->second);
    for (const std::string& codec : envelope.codecs()) {
      PlotSeries s;
      s.label = "FAMC " + transform_name(codec) + " (" + std::to_string(envelope.frames()) + " frames)";
      s.dashed = true;
      for (const FamcPoint& p : anchors->second)
        if (p.codec == codec) s.points.push_back({p.bpvf, p.kg});
      series.push_back(std::move(s));
    }
    const std::string name = sequence.name + "_famc.svg";
    const std::string path = (std::filesystem::path(folder) / name).string();
    std::ofstream out(path);
    out << render_svg_plot(spec, series);
    if (!out) throw std::runtime_error("cannot write " + path);
    files.push_back({sequence.name, "kg", name});
  }
  return files;
}

std::string ratio_text(double ratio) { return std::isfinite(ratio) ? fixed_text(ratio, "×%.2f") : "n/a"; }

std::string format_proposal_text(const ProposalReport& r) {
  std::ostringstream out;
  char cell[160];
  out << "Coding tools: BD-rate (bpvf at equal distortion, PCHIP); time ratios: test over reference, geometric mean\n"
         "  off: all tools but the tool against all tools (positive: the tool saves that much)\n"
         "  on:  the paper plus the tool against the paper (negative: the tool saves that much)\n";
  std::snprintf(cell, sizeof cell, "%-14s %-4s", "tool", "test");
  out << cell;
  for (const std::string& m : r.metrics) {
    for (const std::string& s : r.sequences) {
      std::snprintf(cell, sizeof cell, " %18s", (s + " " + metric_name(m)).c_str());
      out << cell;
    }
    std::snprintf(cell, sizeof cell, " %12s", ("mean " + metric_name(m)).c_str());
    out << cell;
  }
  out << "  encode  decode\n";
  for (const ToolTest& t : r.tests) {
    std::snprintf(cell, sizeof cell, "%-14s %-4s", t.tool.c_str(), t.switched_on ? "on" : "off");
    out << cell;
    for (size_t m = 0; m < r.metrics.size(); ++m) {
      for (const ToolTestSequence& s : t.sequences) {
        std::snprintf(cell, sizeof cell, " %18s", format_percent(s.bd_rate[m]).c_str());
        out << cell;
      }
      int count = 0;
      std::snprintf(cell, sizeof cell, " %12s", percent_text(mean_bd(t, m, &count)).c_str());
      out << cell;
    }
    out << "  " << right(ratio_text(mean_ratio(t, false)), 6) << "  " << right(ratio_text(mean_ratio(t, true)), 6) << "\n";
  }

  out << "\nTime ratios per sequence, test over reference (encode / decode)\n";
  std::snprintf(cell, sizeof cell, "%-14s %-4s", "tool", "test");
  out << cell;
  for (const std::string& s : r.sequences) {
    std::snprintf(cell, sizeof cell, " %18s", s.c_str());
    out << cell;
  }
  out << "\n";
  for (const ToolTest& t : r.tests) {
    std::snprintf(cell, sizeof cell, "%-14s %-4s", t.tool.c_str(), t.switched_on ? "on" : "off");
    out << cell;
    for (const ToolTestSequence& s : t.sequences) {
      out << " " << right(ratio_text(s.encode_ratio) + " / " + ratio_text(s.decode_ratio), 18);
    }
    out << "\n";
  }

  out << "\nAll tools against FAMC's best transform (KG axis; bpvf with the first mesh; ratio = d3dmc / FAMC)\n";
  std::snprintf(cell, sizeof cell, "%-14s %10s", "sequence", "BD-rate");
  out << cell;
  for (double kg : famc_comparison_kgs()) {
    std::snprintf(cell, sizeof cell, " %26s", kg_heading(kg).c_str());
    out << cell;
  }
  out << "\n";
  for (const FamcComparison& f : r.famc) {
    std::snprintf(cell, sizeof cell, "%-14s %10s", f.sequence.c_str(),
                  f.note.empty() ? (f.bd_rate.valid ? format_percent(f.bd_rate) : "n/a").c_str() : "n/a");
    out << cell;
    for (size_t k = 0; k < famc_comparison_kgs().size(); ++k) {
      std::snprintf(cell, sizeof cell, " %26s", famc_cell(f, k).c_str());
      out << cell;
    }
    if (!f.note.empty()) out << "  (" << f.note << ")";
    else if (!f.bd_rate.valid) out << "  (" << f.bd_rate.reason << ")";
    out << "\n";
  }
  return out.str();
}

std::string render_proposal_page(const Ctc& proposal, const std::vector<PointResult>& rows,
                                 const ProposalReport& r, const PageInfo& info,
                                 const std::vector<RdPlotFile>& plots) {
  std::ostringstream page;
  page << "# Coding tools beyond the paper\n\n";
  page << "<!-- Generated by " << info.command << " from " << info.ctc_path << "; edit those, not this page. -->\n\n";
  page << "What each coding tool of the encoder's tool table is worth, under the conditions of `" << info.ctc_path
       << "`" << (proposal.title.empty() ? "" : " (" + proposal.title + ")")
       << ": every tool switched **off** from the all-tools configuration and switched **on** from the "
          "paper's configuration, with its BD-rates and its effect on encode and decode time, and the all-tools "
          "configuration against the FAMC anchors. The general results are in [results.md](results.md).\n\n"
          "Reading the tables: a BD-rate is the rate change of the test against its reference at equal "
          "distortion. *Off* tests are all tools but one against all tools, so a positive value is what the tool "
          "saves; *on* tests are the paper plus one tool against the paper, so a negative value is what it "
          "saves. Time ratios are the test's summed time over the reference's, measured in the same run.\n";

  page << "\n## Tools\n\n| tool | what it does |\n|---|---|\n";
  for (const enc::ToolInfo& t : enc::coding_tool_table()) page << "| `" << t.name << "` | " << t.description << " |\n";

  page << "\n## Summary\n\nMeans over the " << r.sequences.size()
       << " sequences (BD-rates: arithmetic mean; time ratios: geometric mean).\n\n| tool | test |";
  for (const std::string& m : r.metrics) page << " BD-rate, " << metric_name(m) << " |";
  page << " encode time | decode time |\n|---|---|";
  for (size_t i = 0; i < r.metrics.size() + 2; ++i) page << "---:|";
  page << "\n";
  for (const ToolTest& t : r.tests) {
    page << "| " << t.tool << " | " << test_text(t) << " |";
    for (size_t m = 0; m < r.metrics.size(); ++m) page << " " << mean_bd_text(t, m) << " |";
    page << " " << ratio_text(mean_ratio(t, false)) << " | " << ratio_text(mean_ratio(t, true)) << " |\n";
  }

  page << "\n## Per sequence\n";
  for (size_t m = 0; m < r.metrics.size(); ++m) {
    page << "\n**BD-rate, " << metric_title(r.metrics[m]) << "** (rate change at equal " << metric_name(r.metrics[m]) << ")\n\n";
    per_sequence_table(
        page, r, [&](const ToolTest& t, size_t s) { return format_percent(t.sequences[s].bd_rate[m]); },
        [&](const ToolTest& t) { return mean_bd_text(t, m); }, "mean");
  }
  for (const bool decode : {false, true}) {
    page << "\n**" << (decode ? "Decode" : "Encode") << " time**, test over reference"
         << (decode ? " (a stream that decodes in less than 50 ms is timed as the mean of repeated decodes)" : "")
         << "\n\n";
    per_sequence_table(
        page, r,
        [&](const ToolTest& t, size_t s) {
          return ratio_text(decode ? t.sequences[s].decode_ratio : t.sequences[s].encode_ratio);
        },
        [&](const ToolTest& t) { return ratio_text(mean_ratio(t, decode)); }, "geometric mean");
  }

  page << "\n## Against FAMC\n\nThe all-tools configuration against the FAMC anchors (MPEG-4 FAMC reference "
          "software, measured outside this project; `" << proposal.famc_root << "`). At every KG the anchor is FAMC's "
          "best transform: the least rate among its transforms there (DCT, LD, lifting), each interpolated on its own "
          "points. The BD-rate is taken on the KG axis over the KG range both curves cover. Rates are bpvf, the first "
          "mesh included in both.\n\n| sequence | frames | BD-rate at equal KG | KG range compared |\n|---|---:|---:|---|\n";
  for (const FamcComparison& f : r.famc) {
    page << "| " << f.sequence << " | " << f.frames << " | " << famc_bd_text(f) << " | ";
    if (f.note.empty() && f.bd_rate.valid)
      page << fixed_text(std::pow(10.0, f.bd_rate.overlap_lo), "%.3g") << " .. "
           << fixed_text(std::pow(10.0, f.bd_rate.overlap_hi), "%.3g") << " %";
    else page << "–";
    page << " |\n";
  }
  page << "\nRate of all tools over FAMC's best at a given KG (interpolated), with both rates in bpvf and the "
          "transform that is best there:\n\n| sequence |";
  for (double kg : famc_comparison_kgs()) page << " " << kg_heading(kg) << " |";
  page << "\n|---|";
  for (size_t k = 0; k < famc_comparison_kgs().size(); ++k) page << "---|";
  page << "\n";
  for (const FamcComparison& f : r.famc) {
    page << "| " << f.sequence << " |";
    for (size_t k = 0; k < famc_comparison_kgs().size(); ++k) page << " " << famc_cell(f, k) << " |";
    page << "\n";
  }

  if (!plots.empty()) page << "\nKG over rate, both axes logarithmic; solid lines: d3dmc, dashed: FAMC's transforms.\n\n";
  for (const RdPlotFile& p : plots)
    page << "![" << p.sequence << ": d3dmc and FAMC, KG over rate](" << info.plots_link << "/" << p.file_name << ")\n";

  page << "\n## Test conditions\n\n| sequence | vertices | frames | KG range of all tools | folder |\n"
          "|---|---:|---:|---|---|\n";
  for (const CtcSequence& s : proposal.sequences) {
    const auto [frames, vertices] = sequence_size(rows, s.name);
    double lo = INFINITY, hi = -INFINITY;
    for (const PointResult& p : rows)
      if (p.sequence == s.name && p.config == kAllToolsConfig) {
        lo = std::min(lo, p.kg);
        hi = std::max(hi, p.kg);
      }
    page << "| " << s.name << " | " << vertices << " | " << frames << " | "
         << (lo <= hi ? fixed_text(lo, "%.3g") + " .. " + fixed_text(hi, "%.3g") + " %" : "–") << " | `" << s.path
         << "` |\n";
  }
  page << "\nFrames at " << proposal.fps << " fps. One configuration per tool set, all with the same mode, "
          "parameters and points:\n\n| configuration | tools | mode | knob | points |\n|---|---|---|---|---|\n";
  for (const CtcConfig& c : proposal.configs) {
    std::string points;
    for (const std::string& p : c.point_text) points += (points.empty() ? "" : " ") + p;
    page << "| " << c.name << " | " << tools_of(c) << " | " << c.mode << " | " << c.knob << " | " << points << " |\n";
  }

  page << "\n## How this page was produced\n\n";
  page << "- Command: `" << info.command << "` (from the repository root): `" << info.sweep_command
       << "`, the sweep of every configuration above, then these tables.\n";
  if (!info.machine.empty())
    page << "- Machine: " << info.machine << ". One RD point per core at a time; every encoder and decoder runs "
            "single-threaded, and its times are the CPU time of the thread that runs it (another point's on the other core "
            "is not counted).\n";
  page << "- Wall time: " << duration_text(info.wall_seconds) << " for the whole command";
  if (info.build_seconds >= 0.05 && info.sweep_seconds > 0)
    page << " (build " << duration_text(info.build_seconds) << ", sweep " << duration_text(info.sweep_seconds) << ")";
  else if (info.sweep_seconds > 0)
    page << " (sweep " << duration_text(info.sweep_seconds) << ")";
  page << ".\n";
  if (!info.date.empty()) page << "- Date: " << info.date << ".\n";
  page << "- Every stream was decoded by the normative decoder, whose output had to equal the encoder's "
          "reconstruction. Rates count the whole stream, first mesh and headers included.\n";
  page << "- BD method: " << bd_method_description() << ".\n";
  if (!info.csv_link.empty())
    page << "- All numbers: [`" << info.csv_link << "`](" << info.csv_link << ") (columns in `eval/README.md`).\n";
  return page.str();
}

}  // namespace d3dmc::eval
