// Bjøntegaard deltas between two RD curves: the mean rate difference at equal distortion
// (BD-rate) and the mean distortion difference at equal rate (BD-distortion). Both curves are
// interpolated with PCHIP over logarithmic axes and integrated exactly over the interval where
// both are defined, as JVET and VCEG compute BD-rate today (the piecewise cubic variant of
// VCEG-M33's method, instead of its single cubic polynomial fit).
//
// The distortion here is an error (smaller is better: d_m, D_A, ...), so log10(distortion)
// takes the place of PSNR.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pchip.h"

namespace d3dmc::eval {

struct RdPoint {
  double rate = 0;        // any rate unit (bpvf, kbit/s, bytes): the deltas do not depend on it
  double distortion = 0;  // an error measure, > 0
};

struct BdResult {
  bool valid = false;
  double percent = 0;     // (10^mean_log_difference - 1) * 100; negative: the test is better
  double overlap_lo = 0;  // the interval integrated over, in log10 of the interpolation axis
  double overlap_hi = 0;
  std::string reason;     // why it is not valid
};

// Rate of test against anchor at equal distortion: -20 means 20 % less rate.
BdResult bd_rate(const std::vector<RdPoint>& anchor, const std::vector<RdPoint>& test);

// Distortion of test against anchor at equal rate: -50 means half the error.
BdResult bd_distortion(const std::vector<RdPoint>& anchor, const std::vector<RdPoint>& test);

// The interpolant BD-rate integrates: log10 rate over log10 distortion through the usable
// points (as bd_rate takes them); none when fewer than two are usable.
std::optional<Pchip> rate_over_distortion(const std::vector<RdPoint>& curve);

// The rate of a curve at a distortion, read off that interpolant; NaN outside the curve's
// distortion range or without an interpolant.
double rate_at_distortion(const std::vector<RdPoint>& curve, double distortion);

// The method, for reports.
const char* bd_method_description();

}  // namespace d3dmc::eval
