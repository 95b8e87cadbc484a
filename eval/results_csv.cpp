#include "results_csv.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace d3dmc::eval {

namespace {

std::string number(double v, const char* format = "%.9g") {
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

}  // namespace

std::vector<std::string> split_commas(const std::string& line) {
  // RFC 4180: a field in double quotes may hold commas, and "" is a quote within it.
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        field += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += ch;
    }
  }
  if (!line.empty()) fields.push_back(field);
  return fields;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char ch : text) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

const std::vector<std::string>& results_csv_columns() {
  static const std::vector<std::string> columns = {"sequence", "config", "tools",  "point",     "frames",
                                                   "vertices", "bytes",  "bpvf",   "kbps",      "d_m",
                                                   "D_A",      "hausdorff", "kg",  "rmse",      "encode_s",
                                                   "decode_s"};
  return columns;
}

void write_results_csv(std::ostream& out, const std::vector<PointResult>& rows) {
  const std::vector<std::string>& columns = results_csv_columns();
  for (size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << "\n";
  for (const PointResult& r : rows)
    out << csv_field(r.sequence) << ',' << csv_field(r.config) << ',' << csv_field(r.tools) << ',' << csv_field(r.point)
        << ',' << r.frames << ',' << r.vertices
        << ',' << r.bytes << ',' << number(r.bpvf) << ',' << number(r.kbps) << ',' << number(r.d_m) << ','
        << number(r.d_a) << ',' << number(r.hausdorff) << ',' << number(r.kg) << ',' << number(r.rmse) << ','
        << number(r.encode_s, "%.4f") << ',' << number(r.decode_s, "%.4f") << "\n";
}

void write_results_csv(const std::string& path, const std::vector<PointResult>& rows) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  write_results_csv(out, rows);
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::vector<PointResult> read_results_csv(std::istream& in, const std::string& source) {
  std::string line;
  int line_number = 1;
  auto fail = [&](const std::string& message) -> void {
    throw std::runtime_error(source + ":" + std::to_string(line_number) + ": " + message);
  };
  if (!std::getline(in, line)) fail("empty file");
  // The sweep's header, or the one before the tools column (then every tools field is empty).
  std::vector<std::string> header = results_csv_columns();
  const bool has_tools = split_commas(line) == header;
  header.erase(header.begin() + 2);
  if (!has_tools && split_commas(line) != header) fail("the header is not the sweep's");
  const size_t shift = has_tools ? 1 : 0;  // the columns after config move by one
  const size_t width = header.size() + shift;
  std::vector<PointResult> rows;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> f = split_commas(line);
    if (f.size() != width) fail("expected " + std::to_string(width) + " fields");
    auto real = [&](size_t column) {
      const size_t i = column + shift;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(f[i].c_str(), &end);
      if (f[i].empty() || errno != 0 || *end != '\0') fail("'" + f[i] + "' in column " + header[column] + " is not a number");
      return v;
    };
    PointResult r;
    r.sequence = f[0];
    r.config = f[1];
    if (has_tools) r.tools = f[2];
    r.point = f[2 + shift];
    r.frames = size_t(real(3));
    r.vertices = size_t(real(4));
    r.bytes = uint64_t(real(5));
    r.bpvf = real(6);
    r.kbps = real(7);
    r.d_m = real(8);
    r.d_a = real(9);
    r.hausdorff = real(10);
    r.kg = real(11);
    r.rmse = real(12);
    r.encode_s = real(13);
    r.decode_s = real(14);
    rows.push_back(r);
  }
  return rows;
}

std::vector<PointResult> read_results_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return read_results_csv(in, path);
}

SequenceSize sequence_size(const std::vector<PointResult>& rows, const std::string& sequence) {
  SequenceSize size;
  for (const PointResult& r : rows)
    if (r.sequence == sequence) size = {r.frames, r.vertices};
  return size;
}

}  // namespace d3dmc::eval
