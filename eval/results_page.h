// The results page (Markdown): test conditions, BD-rate tables, RD plots, speeds and how the
// page was produced.
#pragma once

#include <string>
#include <vector>

#include "bd_table.h"
#include "ctc_config.h"
#include "point_runner.h"
#include "rd_plots.h"

namespace d3dmc::eval {

struct PageInfo {
  std::string command;       // what produced the page, e.g. scripts/results.sh
  std::string ctc_path;      // as the reader should see it, relative to the repository
  std::string machine;       // e.g. "2 cores, <CPU model>"
  std::string date;
  std::string csv_link;      // relative to the page
  std::string plots_link;    // folder of the SVGs, relative to the page
  std::string sweep_command; // the sweep's own command line
  double wall_seconds = 0;   // the whole command
  double sweep_seconds = 0;  // the sweep alone
  double build_seconds = 0;  // the build step
  std::string proposal_link; // the proposal page (docs/proposal.md), relative to the page; empty: none
};

// A link from the page's folder to path.
std::string link_from_page(const std::string& page, const std::string& path);
// "12.3 s" or "2 min 05 s".
std::string duration_text(double seconds);

std::string render_results_page(const Ctc& ctc, const std::vector<PointResult>& rows, const std::vector<BdEntry>& table,
                                const std::vector<RdPlotFile>& plots, const PageInfo& info);

}  // namespace d3dmc::eval
