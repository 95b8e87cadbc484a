// d3dmc-proposal: every coding tool switched off from all tools and on from the paper, with
// BD-rates, time ratios and the all-tools configuration against FAMC; terminal tables and the
// Markdown page of docs/proposal.md.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <string>

#include "syntax.h"
#include "version.h"
#include "ctc_config.h"
#include "proposal.h"
#include "proposal_page.h"
#include "results_csv.h"
#include "sweep.h"

namespace {

using namespace d3dmc::eval;

const char* kUsage =
    "usage: d3dmc-proposal CTC (-o RESULTS.csv | --from-csv RESULTS.csv) [options]\n"
    "  CTC                  proposal conditions: sequences and one d3dmc configuration (mode,\n"
    "                       parameters, points); one configuration per tool set is made from it\n"
    "  -o, --output FILE    run the sweep and write its CSV there\n"
    "  --from-csv FILE      no sweep: the tables of an earlier run's CSV\n"
    "  --page FILE          write the Markdown page\n"
    "  --plots DIR          write <sequence>_famc.svg there (KG over rate, d3dmc and FAMC)\n"
    "  --threads N          points run at once (default: the machine's cores)\n"
    "  --data-root DIR      where relative sequence paths start (default: the CTC's data_root)\n"
    "  --famc-root DIR      the folder of famc-<sequence>.csv (default: the CTC's famc_root)\n"
    "  -q, --quiet          no progress lines\n"
    "  for the page: --command TEXT, --ctc-name TEXT, --machine TEXT, --date TEXT,\n"
    "                --build-seconds S, --start-time EPOCH (of the whole command; default: now)\n"
    "Exit status: 0 done, 1 an input, coding or decoding error, 2 usage.\n";

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "d3dmc-proposal: %s\n%s", message.c_str(), kUsage);
  std::exit(2);
}

double number_value(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v >= 0)) usage_error(option + " needs a number >= 0, not " + text);
  return v;
}

double epoch_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string ctc_path, output, from_csv, page_path, plots_dir, data_root, famc_root;
  bool have_data_root = false, have_famc_root = false, quiet = false;
  int threads = 0;
  double start_time = epoch_now();
  PageInfo info;
  info.command = "d3dmc-proposal";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "--version") {
      d3dmc::cli::print_version("d3dmc-proposal", "writes and reads", d3dmc::kVersionMinor);
      return 0;
    } else if (arg == "-o" || arg == "--output") output = value();
    else if (arg == "--from-csv") from_csv = value();
    else if (arg == "--page") page_path = value();
    else if (arg == "--plots") plots_dir = value();
    else if (arg == "--threads") {
      const std::string v = value();
      char* end = nullptr;
      threads = int(std::strtol(v.c_str(), &end, 10));
      if (*end != '\0' || threads < 1) usage_error("--threads needs a positive whole number, not " + v);
    } else if (arg == "--data-root") {
      data_root = value();
      have_data_root = true;
    } else if (arg == "--famc-root") {
      famc_root = value();
      have_famc_root = true;
    } else if (arg == "-q" || arg == "--quiet") quiet = true;
    else if (arg == "--command") info.command = value();
    else if (arg == "--ctc-name") info.ctc_path = value();
    else if (arg == "--machine") info.machine = value();
    else if (arg == "--date") info.date = value();
    else if (arg == "--build-seconds") info.build_seconds = number_value(arg, value());
    else if (arg == "--start-time") start_time = number_value(arg, value());
    else if (!arg.empty() && arg[0] == '-') usage_error("unknown option " + arg);
    else if (ctc_path.empty()) ctc_path = arg;
    else usage_error("one CTC file only");
  }
  if (ctc_path.empty()) usage_error("no CTC file");
  if (output.empty() == from_csv.empty()) usage_error("give either -o (run the sweep) or --from-csv (use a CSV)");

  try {
    Ctc conditions = read_ctc(ctc_path);
    if (have_data_root) set_data_root(&conditions, data_root);
    if (have_famc_root) set_famc_root(&conditions, famc_root);
    const Ctc proposal = proposal_ctc(conditions);
    const FamcAnchors famc = load_famc_anchors(proposal);
    for (const CtcSequence& s : proposal.sequences)
      if (!famc.count(s.name))
        std::fprintf(stderr, "d3dmc-proposal: no FAMC anchors for %s (%s)\n", s.name.c_str(),
                     proposal.famc_root.empty() ? "the CTC has no famc_root"
                                                : famc_csv_path(proposal.famc_root, s.name).c_str());

    std::vector<PointResult> rows;
    const std::string csv_path = output.empty() ? from_csv : output;
    if (output.empty()) {
      rows = read_results_csv(from_csv);
      std::set<std::string> missing;
      for (const CtcConfig& c : proposal.configs)
        if (std::none_of(rows.begin(), rows.end(), [&](const PointResult& r) { return r.config == c.name; }))
          missing.insert(c.name);
      for (const std::string& m : missing)
        std::fprintf(stderr, "d3dmc-proposal: %s has no rows in %s\n", m.c_str(), from_csv.c_str());
    } else {
      SweepOptions options;
      options.threads = threads;
      options.progress = quiet ? nullptr : &std::cout;
      const auto sweep_start = std::chrono::steady_clock::now();
      const std::vector<LoadedSequence> sequences = load_sequences(proposal, options);
      rows = run_sweep(proposal, sequences, options);
      write_results_csv(output, rows);
      info.sweep_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sweep_start).count();
      std::printf("%zu points in %.1f s; results in %s\n\n", rows.size(), info.sweep_seconds, output.c_str());
    }

    const ProposalReport report = compute_proposal(proposal, rows, famc);
    std::cout << format_proposal_text(report);
    std::vector<RdPlotFile> plots;
    if (!plots_dir.empty()) {
      plots = write_famc_plots(proposal, rows, famc, plots_dir);
      info.plots_link = page_path.empty() ? plots_dir : link_from_page(page_path, plots_dir);
    }
    if (!page_path.empty()) {
      if (info.ctc_path.empty()) info.ctc_path = ctc_path;
      info.sweep_command = "build/eval/d3dmc-proposal " + info.ctc_path + " -o " + csv_path;
      info.csv_link = link_from_page(page_path, csv_path);
      info.wall_seconds = epoch_now() - start_time;
      std::ofstream out(page_path);
      out << render_proposal_page(proposal, rows, report, info, plots);
      if (!out) throw std::runtime_error("cannot write " + page_path);
      std::printf("\nwrote %s\n", page_path.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "d3dmc-proposal: %s\n", e.what());
    return 1;
  }
  return 0;
}
