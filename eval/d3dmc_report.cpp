// d3dmc-report: BD tables, RD plots and the results page from a sweep's CSV.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <string>

#include "syntax.h"
#include "version.h"
#include "bd_table.h"
#include "ctc_config.h"
#include "rd_plots.h"
#include "results_csv.h"
#include "results_page.h"

namespace {

using namespace d3dmc::eval;

const char* kUsage =
    "usage: d3dmc-report CTC RESULTS.csv [options]\n"
    "  prints the BD-rate table; with --plots or --page also writes those.\n"
    "  --plots DIR            write <sequence>_<metric>.svg RD plots there\n"
    "  --page FILE            write the Markdown results page (needs --plots)\n"
    "  --linear-rate          a linear rate axis in the plots (default: logarithmic)\n"
    "  --data-root DIR        where the sweep's relative sequence paths started (for the page)\n"
    "  --command TEXT         the command the page says produced it\n"
    "  --sweep-command TEXT   the sweep's command line, for the page\n"
    "  --ctc-name TEXT        how the page names the CTC file (default: as given)\n"
    "  --machine TEXT         the machine, for the page\n"
    "  --date TEXT            the date, for the page\n"
    "  --wall-seconds S       wall time of the whole command\n"
    "  --sweep-seconds S      wall time of the sweep\n"
    "  --build-seconds S      wall time of the build\n"
    "  --proposal-link FILE   the proposal page, linked from the page (relative to it)\n"
    "Exit status: 0 done, 1 an input error, 2 usage.\n";

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "d3dmc-report: %s\n%s", message.c_str(), kUsage);
  std::exit(2);
}

double seconds_value(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v >= 0)) usage_error(option + " needs a number of seconds, not " + text);
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::string ctc_path, csv_path, plots_dir, page_path;
  std::string data_root;
  bool linear_rate = false, have_data_root = false;
  PageInfo info;
  info.command = "d3dmc-report";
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
      d3dmc::cli::print_version("d3dmc-report", "writes and reads", d3dmc::kVersionMinor);
      return 0;
    } else if (arg == "--plots") plots_dir = value();
    else if (arg == "--page") page_path = value();
    else if (arg == "--linear-rate") linear_rate = true;
    else if (arg == "--data-root") {
      data_root = value();
      have_data_root = true;
    }
    else if (arg == "--command") info.command = value();
    else if (arg == "--sweep-command") info.sweep_command = value();
    else if (arg == "--ctc-name") info.ctc_path = value();
    else if (arg == "--machine") info.machine = value();
    else if (arg == "--date") info.date = value();
    else if (arg == "--wall-seconds") info.wall_seconds = seconds_value(arg, value());
    else if (arg == "--sweep-seconds") info.sweep_seconds = seconds_value(arg, value());
    else if (arg == "--build-seconds") info.build_seconds = seconds_value(arg, value());
    else if (arg == "--proposal-link") info.proposal_link = value();
    else if (!arg.empty() && arg[0] == '-') usage_error("unknown option " + arg);
    else if (ctc_path.empty()) ctc_path = arg;
    else if (csv_path.empty()) csv_path = arg;
    else usage_error("too many arguments");
  }
  if (csv_path.empty()) usage_error("needs a CTC file and a results CSV");
  if (!page_path.empty() && plots_dir.empty()) usage_error("--page needs --plots");

  try {
    Ctc ctc = read_ctc(ctc_path);
    if (have_data_root) set_data_root(&ctc, data_root);
    const std::vector<PointResult> rows = read_results_csv(csv_path);
    std::set<std::string> missing;
    for (const PointResult& r : rows)
      if (!ctc.find_config(r.config) || !ctc.find_sequence(r.sequence)) missing.insert(r.sequence + "/" + r.config);
    for (const std::string& m : missing)
      std::fprintf(stderr, "d3dmc-report: %s is in the CSV but not in the CTC; left out\n", m.c_str());
    const std::vector<BdEntry> table = compute_bd_table(ctc, rows);
    std::cout << format_bd_text(ctc, table);
    std::vector<RdPlotFile> plots;
    if (!plots_dir.empty()) plots = write_rd_plots(ctc, rows, plots_dir, !linear_rate);
    if (!page_path.empty()) {
      if (info.ctc_path.empty()) info.ctc_path = ctc_path;
      if (info.sweep_command.empty()) info.sweep_command = "d3dmc-sweep " + info.ctc_path;
      info.csv_link = link_from_page(page_path, csv_path);
      info.plots_link = link_from_page(page_path, plots_dir);
      std::ofstream out(page_path);
      out << render_results_page(ctc, rows, table, plots, info);
      if (!out) throw std::runtime_error("cannot write " + page_path);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "d3dmc-report: %s\n", e.what());
    return 1;
  }
  return 0;
}
