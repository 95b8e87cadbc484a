// d3dmc-sweep: runs every RD point of a common-test-conditions file and writes one CSV.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "syntax.h"
#include "version.h"
#include "bd_table.h"
#include "ctc_config.h"
#include "results_csv.h"
#include "sweep.h"

namespace {

using namespace d3dmc::eval;

const char* kUsage =
    "usage: d3dmc-sweep CTC -o RESULTS.csv [options]\n"
    "       d3dmc-sweep CTC --list\n"
    "       d3dmc-sweep CTC --merge -o RESULTS.csv PART.csv... [--bd FILE]\n"
    "  CTC                  common test conditions (eval/README.md describes the format)\n"
    "  -o, --output FILE    the CSV, one row per (sequence, configuration, point)\n"
    "  --list               print the sweep's points, numbered in CTC order, and run nothing\n"
    "  --points LIST        run only these points: numbers and ranges, e.g. 0-9,15\n"
    "  --shard I/N          run only the points whose number is I modulo N (0 <= I < N); each\n"
    "                       shard writes its own CSV\n"
    "  --merge              build the sweep's CSV (and --bd table) from the CSVs of its parts,\n"
    "                       checking that every point is in exactly one; runs nothing\n"
    "  --threads N          points run at once (default: the machine's cores)\n"
    "  --data-root DIR      where relative sequence paths start (default: the CTC's data_root,\n"
    "                       relative to the CTC file)\n"
    "  --bd FILE            also write the BD-rate table as text\n"
    "  -q, --quiet          no progress lines\n"
    "Every d3dmc point is decoded and must equal the encoder's reconstruction; every baseline is\n"
    "decoded by its own decoder. Exit status: 0 done, 1 an input, coding or decoding error, 2 usage.\n";

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "d3dmc-sweep: %s\n%s", message.c_str(), kUsage);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::string ctc_path, output, data_root, bd_path, points, shard;
  std::vector<std::string> parts;
  bool have_data_root = false, quiet = false, list = false, merge = false;
  int threads = 0;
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
      d3dmc::cli::print_version("d3dmc-sweep", "writes and reads", d3dmc::kVersionMinor);
      return 0;
    } else if (arg == "-o" || arg == "--output") {
      output = value();
    } else if (arg == "--threads") {
      const std::string v = value();
      char* end = nullptr;
      threads = int(std::strtol(v.c_str(), &end, 10));
      if (*end != '\0' || threads < 1) usage_error("--threads needs a positive whole number, not " + v);
    } else if (arg == "--data-root") {
      data_root = value();
      have_data_root = true;
    } else if (arg == "--bd") {
      bd_path = value();
    } else if (arg == "-q" || arg == "--quiet") {
      quiet = true;
    } else if (arg == "--list") {
      list = true;
    } else if (arg == "--merge") {
      merge = true;
    } else if (arg == "--points") {
      points = value();
    } else if (arg == "--shard") {
      shard = value();
    } else if (!arg.empty() && arg[0] == '-') {
      usage_error("unknown option " + arg);
    } else if (ctc_path.empty()) {
      ctc_path = arg;
    } else if (merge) {
      parts.push_back(arg);
    } else {
      usage_error("one CTC file only (part CSVs follow --merge)");
    }
  }
  if (ctc_path.empty()) usage_error("no CTC file");
  if (list && merge) usage_error("--list and --merge exclude each other");
  if ((list || merge) && (!points.empty() || !shard.empty())) usage_error("--points and --shard select points to run");
  if (!list && output.empty()) usage_error("no output CSV (-o)");
  if (merge && parts.empty()) usage_error("--merge needs the parts' CSVs");

  try {
    Ctc ctc = read_ctc(ctc_path);
    if (have_data_root) set_data_root(&ctc, data_root);
    const std::vector<SweepPoint> all_points = sweep_points(ctc);
    if (list) {
      for (size_t k = 0; k < all_points.size(); ++k) std::printf("%zu %s\n", k, all_points[k].name.c_str());
      return 0;
    }
    SweepOptions options;
    options.threads = threads;
    options.progress = quiet ? nullptr : &std::cout;
    try {
      options.selection = select_points(all_points.size(), points, shard);
    } catch (const std::invalid_argument& e) {
      usage_error(e.what());
    }
    if (!points.empty() || !shard.empty()) {
      if (options.selection.empty()) usage_error("the selection has no point");
    } else {
      options.selection.clear();  // every point
    }
    const bool partial = !options.selection.empty() && options.selection.size() < all_points.size();
    if (partial && !bd_path.empty()) usage_error("--bd needs the whole sweep (build it with --merge)");
    const auto start = std::chrono::steady_clock::now();
    std::vector<PointResult> rows;
    if (merge) {
      std::vector<std::vector<PointResult>> read;
      for (const std::string& part : parts) read.push_back(read_results_csv(part));
      rows = merge_sweep_parts(ctc, read);
    } else {
      const std::vector<LoadedSequence> sequences = load_sequences(ctc, options);
      rows = run_sweep(ctc, sequences, options);
    }
    write_results_csv(output, rows);
    if (partial) {
      std::printf("%zu of the sweep's %zu points in %.1f s; results in %s (merge the parts with --merge)\n", rows.size(),
                  all_points.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                  output.c_str());
      return 0;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string bd = format_bd_text(ctc, compute_bd_table(ctc, rows));
    if (!bd_path.empty()) {
      std::ofstream out(bd_path);
      out << bd;
      if (!out) throw std::runtime_error("cannot write " + bd_path);
    }
    if (!quiet) std::cout << "\n" << bd;
    std::printf("%zu points in %.1f s; results in %s\n", rows.size(), seconds, output.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "d3dmc-sweep: %s\n", e.what());
    return 1;
  }
  return 0;
}
