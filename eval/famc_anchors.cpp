#include "famc_anchors.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "results_csv.h"

namespace d3dmc::eval {

namespace {

const char* kHeader = "codec,qcoord,frames,vertices,bytes,bpvf,kg,d_m";

std::string trim_cr(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

// Where g = f_a - f_b changes sign inside (lo, hi): the root, by bisection.
double crossing(const std::function<double(double)>& g, double lo, double hi) {
  double g_lo = g(lo);
  for (int i = 0; i < 100 && hi - lo > 1e-14; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double g_mid = g(mid);
    if ((g_mid < 0) == (g_lo < 0)) {
      lo = mid;
      g_lo = g_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

std::vector<FamcPoint> read_famc_csv(std::istream& in, const std::string& source) {
  std::string line;
  int line_number = 1;
  auto fail = [&](const std::string& message) {
    throw std::runtime_error(source + ":" + std::to_string(line_number) + ": " + message);
  };
  if (!std::getline(in, line)) fail("empty file");
  if (trim_cr(line) != kHeader) fail(std::string("the header is not '") + kHeader + "'");
  std::vector<FamcPoint> points;
  while (std::getline(in, line)) {
    ++line_number;
    line = trim_cr(line);
    if (line.empty()) continue;
    const std::vector<std::string> f = split_commas(line);
    if (f.size() != 8) fail("expected 8 fields, not " + std::to_string(f.size()));
    auto real = [&](size_t i, const char* column) {
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(f[i].c_str(), &end);
      if (f[i].empty() || errno != 0 || *end != '\0' || !std::isfinite(v) || v < 0)
        fail("'" + f[i] + "' in column " + column + " is not a number >= 0");
      return v;
    };
    FamcPoint p;
    p.codec = f[0];
    if (p.codec.empty()) fail("no codec");
    p.qcoord = int(real(1, "qcoord"));
    p.frames = size_t(real(2, "frames"));
    p.vertices = size_t(real(3, "vertices"));
    p.bytes = uint64_t(real(4, "bytes"));
    p.bpvf = real(5, "bpvf");
    p.kg = real(6, "kg");
    p.d_m = real(7, "d_m");
    if (!points.empty() && (p.frames != points[0].frames || p.vertices != points[0].vertices))
      fail("the frame and vertex counts differ from the first row's");
    points.push_back(p);
  }
  if (points.empty()) fail("no points");
  return points;
}

std::vector<FamcPoint> read_famc_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return read_famc_csv(in, path);
}

std::string famc_csv_path(const std::string& famc_root, const std::string& sequence) {
  return (std::filesystem::path(famc_root) / ("famc-" + sequence + ".csv")).string();
}

FamcEnvelope::FamcEnvelope(const std::vector<FamcPoint>& points) {
  if (!points.empty()) {
    frames_ = points[0].frames;
    vertices_ = points[0].vertices;
  }
  for (const FamcPoint& p : points)
    if (std::find(codecs_.begin(), codecs_.end(), p.codec) == codecs_.end()) codecs_.push_back(p.codec);
  for (const std::string& codec : codecs_) {
    std::vector<RdPoint> rd;
    for (const FamcPoint& p : points)
      if (p.codec == codec) rd.push_back({p.bpvf, p.kg});
    std::optional<Pchip> f = rate_over_distortion(rd);
    if (f) transforms_.push_back({codec, std::move(*f)});
  }

  // The KGs of the envelope's points: every transform's own, then where two transforms cross
  // between two neighbouring KGs of that set.
  std::vector<double> xs;
  for (const FamcPoint& p : points)
    if (p.kg > 0 && p.bpvf > 0 && std::isfinite(p.kg)) xs.push_back(std::log10(p.kg));
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::vector<double> crossings;
  for (size_t a = 0; a < transforms_.size(); ++a)
    for (size_t b = a + 1; b < transforms_.size(); ++b) {
      const Pchip& fa = transforms_[a].log_rate;
      const Pchip& fb = transforms_[b].log_rate;
      const double lo = std::max(fa.x_min(), fb.x_min()), hi = std::min(fa.x_max(), fb.x_max());
      const std::function<double(double)> g = [&](double x) { return fa(x) - fb(x); };
      double previous = std::nan("");
      for (double x : xs) {
        if (x < lo || x > hi) continue;
        if (std::isfinite(previous) && ((g(previous) < 0 && g(x) > 0) || (g(previous) > 0 && g(x) < 0)))
          crossings.push_back(crossing(g, previous, x));
        previous = x;
      }
    }
  xs.insert(xs.end(), crossings.begin(), crossings.end());
  std::sort(xs.begin(), xs.end());
  for (double x : xs) {
    if (!curve_.empty() && x - std::log10(curve_.back().distortion) < 1e-12) continue;
    const BestRate best = at_log(x);
    if (!std::isfinite(best.bpvf)) continue;
    curve_.push_back({best.bpvf, std::pow(10.0, x)});
    curve_codecs_.push_back(best.codec);
  }
}

BestRate FamcEnvelope::at_log(double x) const {
  BestRate best;
  for (const Transform& t : transforms_) {
    if (x < t.log_rate.x_min() - 1e-12 || x > t.log_rate.x_max() + 1e-12) continue;
    const double rate = std::pow(10.0, t.log_rate(x));
    if (!std::isfinite(best.bpvf) || rate < best.bpvf) best = {rate, t.codec};
  }
  return best;
}

BestRate FamcEnvelope::at(double kg) const {
  if (!(kg > 0)) return BestRate();
  return at_log(std::log10(kg));
}

}  // namespace d3dmc::eval
