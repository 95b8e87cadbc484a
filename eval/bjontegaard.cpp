#include "bjontegaard.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "pchip.h"

namespace d3dmc::eval {

namespace {

struct Curve {
  std::vector<double> x, y;
};

// log10 of both coordinates, sorted by x. Points that cannot be on a log axis (zero rate or
// zero error) are left out; of points with the same x the one with the least y is kept, which
// for a rate over distortion is the cheaper point (and for distortion over rate the better one).
Curve log_curve(const std::vector<RdPoint>& points, bool x_is_distortion) {
  std::map<double, double> by_x;
  for (const RdPoint& p : points) {
    if (!(p.rate > 0) || !(p.distortion > 0) || !std::isfinite(p.rate) || !std::isfinite(p.distortion)) continue;
    const double x = std::log10(x_is_distortion ? p.distortion : p.rate);
    const double y = std::log10(x_is_distortion ? p.rate : p.distortion);
    const auto it = by_x.find(x);
    if (it == by_x.end() || y < it->second) by_x[x] = y;
  }
  Curve c;
  for (const auto& [x, y] : by_x) {
    c.x.push_back(x);
    c.y.push_back(y);
  }
  return c;
}

BdResult delta(const std::vector<RdPoint>& anchor, const std::vector<RdPoint>& test, bool x_is_distortion) {
  BdResult r;
  const Curve a = log_curve(anchor, x_is_distortion), t = log_curve(test, x_is_distortion);
  if (a.x.size() < 2) {
    r.reason = "the anchor has fewer than two usable points";
    return r;
  }
  if (t.x.size() < 2) {
    r.reason = "the curve has fewer than two usable points";
    return r;
  }
  const Pchip fa(a.x, a.y), ft(t.x, t.y);
  r.overlap_lo = std::max(fa.x_min(), ft.x_min());
  r.overlap_hi = std::min(fa.x_max(), ft.x_max());
  if (!(r.overlap_hi > r.overlap_lo)) {
    r.reason = x_is_distortion ? "the distortion ranges do not overlap" : "the rate ranges do not overlap";
    return r;
  }
  const double width = r.overlap_hi - r.overlap_lo;
  const double mean_difference =
      (ft.integral(r.overlap_lo, r.overlap_hi) - fa.integral(r.overlap_lo, r.overlap_hi)) / width;
  r.percent = (std::pow(10.0, mean_difference) - 1.0) * 100.0;
  r.valid = true;
  return r;
}

}  // namespace

std::optional<Pchip> rate_over_distortion(const std::vector<RdPoint>& curve) {
  const Curve c = log_curve(curve, true);
  if (c.x.size() < 2) return std::nullopt;
  return Pchip(c.x, c.y);
}

double rate_at_distortion(const std::vector<RdPoint>& curve, double distortion) {
  const std::optional<Pchip> f = rate_over_distortion(curve);
  if (!f || !(distortion > 0)) return std::nan("");
  const double x = std::log10(distortion);
  if (x < f->x_min() || x > f->x_max()) return std::nan("");
  return std::pow(10.0, (*f)(x));
}

BdResult bd_rate(const std::vector<RdPoint>& anchor, const std::vector<RdPoint>& test) {
  return delta(anchor, test, true);
}

BdResult bd_distortion(const std::vector<RdPoint>& anchor, const std::vector<RdPoint>& test) {
  return delta(anchor, test, false);
}

const char* bd_method_description() {
  return "Bjøntegaard delta with piecewise cubic Hermite interpolation (PCHIP) of log10 rate over "
         "log10 distortion (BD-rate) and of log10 distortion over log10 rate (BD-distortion), integrated "
         "exactly over the overlap of both curves; n/a where the curves do not overlap";
}

}  // namespace d3dmc::eval
