// The proposal's tables: as plain text for a terminal and as the Markdown page a reviewer of a
// syntax proposal reads (docs/proposal.md). Both show the same figures.
#pragma once

#include <string>
#include <vector>

#include "ctc_config.h"
#include "point_runner.h"
#include "rd_plots.h"
#include "proposal.h"
#include "results_page.h"

namespace d3dmc::eval {

// "×1.03", or "n/a" for NaN.
std::string ratio_text(double ratio);

std::string format_proposal_text(const ProposalReport& report);

// Writes <sequence>_famc.svg into folder (created if missing) for every sequence with FAMC
// anchors: KG over rate for all tools, the paper's configuration and every FAMC transform.
// Returns the files written.
std::vector<RdPlotFile> write_famc_plots(const Ctc& proposal, const std::vector<PointResult>& rows,
                                         const FamcAnchors& famc, const std::string& folder);

// info: command, ctc_path, machine, date, csv_link, plots_link, sweep_command and the times, as
// the results page takes them; plots: write_famc_plots' files, shown under "Against FAMC".
std::string render_proposal_page(const Ctc& proposal, const std::vector<PointResult>& rows,
                                 const ProposalReport& report, const PageInfo& info,
                                 const std::vector<RdPlotFile>& plots = {});

}  // namespace d3dmc::eval
