// The RD sweep: every (sequence, configuration, point) of a CTC on a pool of threads, one
// point per thread, with a progress line per finished point. Results come back in CTC order
// (sequences, then configurations, then points) whatever order the threads finish in.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "ctc_config.h"
#include "point_runner.h"

namespace d3dmc::eval {

// A sweep's points in CTC order (sequences, then configurations, then points), numbered from 0:
// the numbers --list prints and --points and --shard select.
struct SweepPoint {
  size_t sequence = 0, config = 0, point = 0;
  std::string name;  // "<sequence> <config> <point>"
};
std::vector<SweepPoint> sweep_points(const Ctc& ctc);

// The points a part of a sweep runs, in increasing order: a list of numbers and ranges
// ("0-9,15"), or a shard "i/n" (the points whose number is i modulo n), or both (their
// intersection); every point when both are empty. Throws std::invalid_argument naming what is
// wrong (a number beyond the sweep, a malformed range, i not below n).
std::vector<size_t> select_points(size_t count, const std::string& points, const std::string& shard);

struct SweepOptions {
  int threads = 0;                  // 0: the machine's cores
  std::ostream* progress = nullptr; // a line per finished point, and one per loaded sequence
  std::vector<size_t> selection;    // the points to run (select_points); empty: all
};

// Reads every sequence of the CTC that a selected point needs (in parallel over the same number
// of threads); the others are left empty.
std::vector<LoadedSequence> load_sequences(const Ctc& ctc, const SweepOptions& options);

// The rows of the parts of a sweep (each the CSV of one run of a selection), in CTC order, as
// one run of the whole sweep writes them. Throws std::runtime_error naming a point that no part
// has, a point two parts have, or a row that is no point of the CTC.
std::vector<PointResult> merge_sweep_parts(const Ctc& ctc, const std::vector<std::vector<PointResult>>& parts);

// Runs the selected points (options.selection; all when empty) and returns their results in CTC
// order. Throws std::runtime_error naming the point when any point fails; the other threads stop
// taking new points.
std::vector<PointResult> run_sweep(const Ctc& ctc, const std::vector<LoadedSequence>& sequences,
                                   const SweepOptions& options);

}  // namespace d3dmc::eval
