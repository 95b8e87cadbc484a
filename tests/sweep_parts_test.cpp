// A sweep split into parts (d3dmc-sweep --points / --shard) and merged (--merge) gives the rows
// of one run of the whole sweep.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "ctc_config.h"
#include "results_csv.h"
#include "sweep.h"

namespace d3dmc::eval {
namespace {

Ctc tiny_ctc() {
  const std::string text = "[ctc]\nanchor = rdo\n"
                           "[sequence fox]\npath = " + std::string(D3DMC_SAMPLE_DIR) + "/fox-walk\nframes = 3\n"
                           "[sequence fox2]\npath = " + std::string(D3DMC_SAMPLE_DIR) + "/fox-walk\nframes = 2\n"
                           "[config rdo]\ncodec = d3dmc\nmode = rdo\nknob = lambda\npoints = 1e-5 1e-3\n"
                           "[config zlib]\ncodec = zlib\nknob = qbits\npoints = 12 8 6\n";
  return parse_ctc(text, "tiny.ctc", "");
}

std::vector<PointResult> run(const Ctc& ctc, std::vector<size_t> selection) {
  SweepOptions options;
  options.threads = 2;
  options.selection = std::move(selection);
  return run_sweep(ctc, load_sequences(ctc, options), options);
}

// Every column but the times, which no two runs share.
std::string without_times(const std::vector<PointResult>& rows) {
  std::vector<PointResult> copy = rows;
  for (PointResult& r : copy) r.encode_s = r.decode_s = 0;
  std::ostringstream out;
  write_results_csv(out, copy);
  return out.str();
}

TEST(SweepParts, PointsAreNumberedInCtcOrderAndSelectedByListOrShard) {
  const Ctc ctc = tiny_ctc();
  const std::vector<SweepPoint> points = sweep_points(ctc);
  ASSERT_EQ(points.size(), 10u);
  EXPECT_EQ(points[0].name, "fox rdo lambda=1e-5");
  EXPECT_EQ(points[4].name, "fox zlib qbits=6");
  EXPECT_EQ(points[5].name, "fox2 rdo lambda=1e-5");
  EXPECT_EQ(select_points(10, "", ""), (std::vector<size_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(select_points(10, "0-2,7", ""), (std::vector<size_t>{0, 1, 2, 7}));
  EXPECT_EQ(select_points(10, "", "1/3"), (std::vector<size_t>{1, 4, 7}));
  EXPECT_EQ(select_points(10, "0-5", "1/3"), (std::vector<size_t>{1, 4}));
  for (const auto& [list, shard, says] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"10", "", "beyond the sweep's 10 points"}, {"3-1", "", "runs backwards"}, {"a", "", "not a whole number"},
           {"", "3/3", "below n"}, {"", "1", "not i/n"}, {"1,,2", "", "not a whole number"}}) {
    try {
      select_points(10, list, shard);
      ADD_FAILURE() << "no error for '" << list << "' '" << shard << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
}

TEST(SweepParts, ShardsMergedAreTheWholeSweep) {
  const Ctc ctc = tiny_ctc();
  const std::vector<PointResult> whole = run(ctc, {});
  ASSERT_EQ(whole.size(), 10u);
  const std::vector<PointResult> part0 = run(ctc, select_points(10, "", "0/2"));
  const std::vector<PointResult> part1 = run(ctc, select_points(10, "", "1/2"));
  EXPECT_EQ(part0.size() + part1.size(), 10u);
  // Through the CSV, as the parts come back from other machines, in any order.
  auto through_csv = [](const std::vector<PointResult>& rows) {
    std::stringstream csv;
    write_results_csv(csv, rows);
    return read_results_csv(csv, "part");
  };
  std::stringstream whole_csv;
  write_results_csv(whole_csv, whole);
  const std::vector<PointResult> merged = merge_sweep_parts(ctc, {through_csv(part1), through_csv(part0)});
  EXPECT_EQ(without_times(merged), without_times(read_results_csv(whole_csv, "whole")));

  try {
    merge_sweep_parts(ctc, {through_csv(part0)});
    ADD_FAILURE() << "a missing part was not noticed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("point 1 (fox rdo lambda=1e-3) is in no part"), std::string::npos) << e.what();
  }
  try {
    merge_sweep_parts(ctc, {part0, part1, part0});
    ADD_FAILURE() << "a point in two parts was not noticed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is in two parts"), std::string::npos) << e.what();
  }
  std::vector<PointResult> stranger = part0;
  stranger[0].config = "other";
  EXPECT_THROW(merge_sweep_parts(ctc, {stranger, part1}), std::runtime_error);
}

TEST(SweepParts, APartLoadsOnlyTheSequencesItNeeds) {
  Ctc ctc = tiny_ctc();
  ctc.sequences[1].path = "/no/such/folder";  // fox2: points 5-9
  SweepOptions options;
  options.selection = select_points(10, "0-4", "");
  const std::vector<LoadedSequence> loaded = load_sequences(ctc, options);
  EXPECT_FALSE(loaded[0].frames.empty());
  EXPECT_TRUE(loaded[1].frames.empty());
  options.selection = select_points(10, "4-5", "");
  EXPECT_THROW(load_sequences(ctc, options), std::exception);
}

}  // namespace
}  // namespace d3dmc::eval
