// The sweep's CSV: one row per RD point, in CTC order. eval/README.md lists the columns.
#pragma once

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "point_runner.h"

namespace d3dmc::eval {

const std::vector<std::string>& results_csv_columns();

void write_results_csv(std::ostream& out, const std::vector<PointResult>& rows);
void write_results_csv(const std::string& path, const std::vector<PointResult>& rows);

// The frame and vertex counts of a sequence, as its rows give them (0, 0 when it has none).
struct SequenceSize {
  size_t frames = 0;
  size_t vertices = 0;
};
SequenceSize sequence_size(const std::vector<PointResult>& rows, const std::string& sequence);

// Throws std::runtime_error naming the source and line on a malformed file.
std::vector<PointResult> read_results_csv(std::istream& in, const std::string& source);
// The fields of one CSV line (RFC 4180: a field in double quotes may hold commas; "" is a quote).
std::vector<std::string> split_commas(const std::string& line);
// A field as write_results_csv writes it: quoted when it holds a comma, a quote or a newline.
std::string csv_field(const std::string& text);
std::vector<PointResult> read_results_csv(const std::string& path);

}  // namespace d3dmc::eval
