#include "outliers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace d3dmc::enc {

namespace {

constexpr size_t kOutliersKept = 8;

// The value of rank `k` (0-based) of `values`, which it reorders.
double rank(std::vector<double>& values, size_t k) {
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
  return values[k];
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace

OutlierReport find_outliers(const std::vector<meshio::Mesh>& frames) {
  OutlierReport report;
  size_t total = 0;
  for (const meshio::Mesh& frame : frames) total += frame.positions.size();
  if (total < 4) return report;
  std::vector<double> values(total);
  double spread = 0;
  for (int c = 0; c < 3; ++c) {
    size_t i = 0;
    for (const meshio::Mesh& frame : frames)
      for (const auto& x : frame.positions) values[i++] = x[c];
    const double q1 = rank(values, (total - 1) / 4);
    const double q3 = rank(values, (3 * (total - 1) + 3) / 4);
    report.median[c] = rank(values, (total - 1) / 2);
    spread = std::max(spread, q3 - q1);
  }
  report.spread = spread;
  if (!(spread > 0) || !std::isfinite(spread)) return report;
  for (int c = 0; c < 3; ++c) {
    report.low[c] = report.median[c] - kOutlierFactor * spread;
    report.high[c] = report.median[c] + kOutlierFactor * spread;
  }
  for (size_t f = 0; f < frames.size(); ++f)
    for (size_t v = 0; v < frames[f].positions.size(); ++v) {
      bool outlying = false;
      for (int c = 0; c < 3; ++c) {
        const double x = frames[f].positions[v][c];
        if (x >= report.low[c] && x <= report.high[c]) continue;
        outlying = true;
        ++report.count;
        if (report.first.size() < kOutliersKept) report.first.push_back({f, v, c, x});
      }
      report.vertices += outlying;
    }
  return report;
}

namespace {

// Doubles as unsigned integers of the same order (negative ones reversed), so that the leading
// bits of a value are the coarse bins of a histogram.
uint64_t order_key(double x) {
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits >> 63 ? ~bits : bits | (uint64_t{1} << 63);
}

double from_order_key(uint64_t key) {
  const uint64_t bits = key >> 63 ? key & ~(uint64_t{1} << 63) : ~key;
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// The first pass's histograms have kBinBits-bit bins; a quantile's bin that holds too many values
// to collect is narrowed by kRefineBits per pass (16 + 4 * 12 = 64), with histograms of 4,096
// bins, so that the search holds less than 300 KB for them however long the sequence.
constexpr int kBinBits = 16;
constexpr size_t kBins = size_t{1} << kBinBits;
constexpr int kRefineBits = 12;
constexpr size_t kRefineBins = size_t{1} << kRefineBits;
// A quantile whose bin holds at most this many values is found exactly in the next pass.
constexpr uint64_t kCollectAtMost = uint64_t{1} << 16;

}  // namespace

// One quantile of one axis, narrowed pass by pass: its value has the key prefix `prefix` of
// `bits` bits, and is the value of rank `rank` among the `count` values that have it.
struct OutlierFinder::State {
  struct Quantile {
    int axis = 0;
    uint64_t rank = 0;
    uint64_t prefix = 0;
    int bits = 0;
    uint64_t count = 0;
    bool done = false;
    double value = 0;
    bool collecting = false;
    std::vector<double> collected;
    std::vector<uint64_t> histogram;
    // The least and greatest value with the prefix seen in the pass: when they are equal, every
    // value of the bin is that value, and so is the quantile (a grid's integer coordinates).
    bool seen = false;
    double seen_min = 0, seen_max = 0;
  };
  enum class Phase { first, quantiles, count, done } phase = Phase::first;
  uint64_t total = 0;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  double first_vertex[3] = {0, 0, 0};
  std::vector<uint64_t> first_histogram[3];
  Quantile quantiles[9];  // per axis: q1, q3, median
  bool inside_any = false;
  double inside_lo[3] = {0, 0, 0}, inside_hi[3] = {0, 0, 0};

  // Narrows q to the bin of `histogram` that holds its rank.
  static void narrow(Quantile& q, const std::vector<uint64_t>& histogram, int bin_bits) {
    uint64_t before = 0;
    size_t bin = 0;
    while (bin + 1 < histogram.size() && before + histogram[bin] <= q.rank) before += histogram[bin++];
    q.prefix = (q.prefix << bin_bits) | bin;
    q.bits += bin_bits;
    q.rank -= before;
    q.count = histogram[bin];
    if (q.bits == 64) {
      q.done = true;
      q.value = from_order_key(q.prefix);
    }
    q.collecting = !q.done && q.count <= kCollectAtMost;
    if (!q.done && !q.collecting) q.histogram.assign(kRefineBins, 0);
    q.seen = false;
  }

  // The least and the greatest value q may still have.
  void bounds(const Quantile& q, double* low, double* high) const {
    if (q.done) {
      *low = *high = q.value;
      return;
    }
    const int free_bits = 64 - q.bits;
    const uint64_t first = q.prefix << free_bits;
    const uint64_t last = first | ((uint64_t{1} << free_bits) - 1);
    const double a = from_order_key(first), b = from_order_key(last);
    *low = std::isfinite(a) ? std::max(a, lo[q.axis]) : lo[q.axis];
    *high = std::isfinite(b) ? std::min(b, hi[q.axis]) : hi[q.axis];
  }

  // After a pass: the report when it is known, else the next pass.
  void decide(OutlierReport& report) {
    bool all_done = true;
    for (const Quantile& q : quantiles) all_done = all_done && q.done;
    if (all_done) {
      double spread = 0;
      for (int c = 0; c < 3; ++c) {
        spread = std::max(spread, quantiles[3 * c + 1].value - quantiles[3 * c].value);
        report.median[c] = quantiles[3 * c + 2].value;
      }
      report.spread = spread;
      if (!(spread > 0) || !std::isfinite(spread)) return finish_without();
      bool outside = false;
      for (int c = 0; c < 3; ++c) {
        report.low[c] = report.median[c] - kOutlierFactor * spread;
        report.high[c] = report.median[c] + kOutlierFactor * spread;
        outside = outside || !(lo[c] >= report.low[c] && hi[c] <= report.high[c]);
      }
      if (!outside) return finish_without();
      phase = Phase::count;
      return;
    }
    // Bounds that leave no outlier possible end the search: the spread at its least and the
    // median at either end (floating-point rounding is monotonic, so the exact test agrees).
    double spread_low = 0, spread_high = 0;
    double median_low[3], median_high[3];
    for (int c = 0; c < 3; ++c) {
      double q1_low, q1_high, q3_low, q3_high;
      bounds(quantiles[3 * c], &q1_low, &q1_high);
      bounds(quantiles[3 * c + 1], &q3_low, &q3_high);
      bounds(quantiles[3 * c + 2], &median_low[c], &median_high[c]);
      spread_low = std::max(spread_low, q3_low - q1_high);
      spread_high = std::max(spread_high, q3_high - q1_low);
    }
    bool none = !(spread_high > 0);
    if (!none && spread_low > 0 && std::isfinite(spread_low)) {
      none = true;
      for (int c = 0; c < 3; ++c)
        none = none && lo[c] >= median_high[c] - kOutlierFactor * spread_low &&
               hi[c] <= median_low[c] + kOutlierFactor * spread_low;
    }
    if (none) return finish_without();
    phase = Phase::quantiles;
  }

  void finish_without() {
    phase = Phase::done;
    inside_any = total > 0;
    for (int c = 0; c < 3; ++c) {
      inside_lo[c] = lo[c];
      inside_hi[c] = hi[c];
    }
  }
};

OutlierFinder::OutlierFinder() : state_(std::make_unique<State>()) {
  for (auto& h : state_->first_histogram) h.assign(kBins, 0);
}

OutlierFinder::~OutlierFinder() = default;

void OutlierFinder::add(const meshio::Mesh& frame) {
  State& s = *state_;
  for (const auto& x : frame.positions) {
    for (int c = 0; c < 3; ++c) {
      if (s.total == 0) {
        s.lo[c] = s.hi[c] = s.first_vertex[c] = x[c];
      } else {
        s.lo[c] = std::min(s.lo[c], x[c]);
        s.hi[c] = std::max(s.hi[c], x[c]);
      }
      ++s.first_histogram[c][order_key(x[c]) >> (64 - kBinBits)];
    }
    ++s.total;
  }
}

bool OutlierFinder::needs_pass() {
  State& s = *state_;
  if (s.phase == State::Phase::first) {
    if (s.total < 4) {
      s.finish_without();
    } else {
      const uint64_t n = s.total - 1;
      const uint64_t ranks[3] = {n / 4, (3 * n + 3) / 4, n / 2};
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k) {
          State::Quantile& q = s.quantiles[3 * c + k];
          q.axis = c;
          q.rank = ranks[k];
          State::narrow(q, s.first_histogram[c], kBinBits);
        }
      s.decide(report_);
    }
    for (auto& h : s.first_histogram) std::vector<uint64_t>().swap(h);
  }
  return s.phase == State::Phase::quantiles || s.phase == State::Phase::count;
}

void OutlierFinder::pass_frame(size_t index, const meshio::Mesh& frame) {
  State& s = *state_;
  if (s.phase == State::Phase::quantiles) {
    for (const auto& x : frame.positions)
      for (State::Quantile& q : s.quantiles) {
        if (q.done) continue;
        const uint64_t key = order_key(x[q.axis]);
        if (key >> (64 - q.bits) != q.prefix) continue;
        if (q.collecting) {
          q.collected.push_back(x[q.axis]);
          continue;
        }
        ++q.histogram[(key >> (64 - q.bits - kRefineBits)) & (kRefineBins - 1)];
        if (!q.seen) {
          q.seen = true;
          q.seen_min = q.seen_max = x[q.axis];
        } else {
          q.seen_min = std::min(q.seen_min, x[q.axis]);
          q.seen_max = std::max(q.seen_max, x[q.axis]);
        }
      }
    return;
  }
  if (s.phase != State::Phase::count) return;
  // As find_outliers counts them, frame by frame.
  OutlierReport& report = report_;
  for (size_t v = 0; v < frame.positions.size(); ++v) {
    bool outlying = false;
    const auto& p = frame.positions[v];
    for (int c = 0; c < 3; ++c) {
      const double x = p[c];
      if (x >= report.low[c] && x <= report.high[c]) continue;
      outlying = true;
      ++report.count;
      if (report.first.size() < kOutliersKept) report.first.push_back({index, v, c, x});
    }
    report.vertices += outlying;
    if (outlying) continue;
    for (int c = 0; c < 3; ++c) {
      if (!s.inside_any) {
        s.inside_lo[c] = s.inside_hi[c] = p[c];
      } else {
        s.inside_lo[c] = std::min(s.inside_lo[c], p[c]);
        s.inside_hi[c] = std::max(s.inside_hi[c], p[c]);
      }
    }
    s.inside_any = true;
  }
}

void OutlierFinder::end_pass() {
  State& s = *state_;
  if (s.phase == State::Phase::count) {
    s.phase = State::Phase::done;
    return;
  }
  if (s.phase != State::Phase::quantiles) return;
  for (State::Quantile& q : s.quantiles) {
    if (q.done) continue;
    if (q.collecting) {
      q.value = rank(q.collected, size_t(q.rank));
      q.done = true;
      std::vector<double>().swap(q.collected);
    } else if (q.seen && q.seen_min == q.seen_max) {
      q.value = q.seen_min;
      q.done = true;
      std::vector<uint64_t>().swap(q.histogram);
    } else {
      std::vector<uint64_t> histogram = std::move(q.histogram);
      State::narrow(q, histogram, kRefineBits);
    }
  }
  s.decide(report_);
}

bool OutlierFinder::inside_box(double lo[3], double hi[3]) const {
  const State& s = *state_;
  for (int c = 0; c < 3; ++c) {
    lo[c] = s.inside_any ? s.inside_lo[c] : s.first_vertex[c];
    hi[c] = s.inside_any ? s.inside_hi[c] : s.first_vertex[c];
  }
  return s.inside_any;
}

std::string describe_outliers(const OutlierReport& report) {
  if (report.first.empty()) return "no outliers";
  const Outlier& o = report.first.front();
  static constexpr const char* axis_names[] = {"x", "y", "z"};
  const double distance = std::fabs(o.value - report.median[o.axis]);
  std::string text = "frame " + std::to_string(o.frame) + " vertex " + std::to_string(o.vertex) + ": " +
                     axis_names[o.axis] + " = " + number(o.value) + " lies " + number(distance) +
                     " from the median " + axis_names[o.axis] + " (" + number(report.median[o.axis]) +
                     "), " + number(distance / report.spread) + " times the spread of the sequence (" +
                     number(report.spread) + ", the largest interquartile range)";
  if (report.count > 1)
    text += "; " + std::to_string(report.count - 1) + " more coordinate" + (report.count > 2 ? "s" : "") +
            " beyond " + number(kOutlierFactor) + " times the spread, in " + std::to_string(report.vertices) +
            " vertex-frame" + (report.vertices > 1 ? "s" : "") + " in all";
  return text;
}

}  // namespace d3dmc::enc
