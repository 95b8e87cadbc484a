// Rate control: lambda for a rate or distortion target, from what the RD search knows.
//
// Every encode of the search also has its RD search report, for every P-mesh, the bits and the
// distortion of the plan it would choose at a grid of lambdas around the encode's own
// (EncoderConfig::lambda_grid; the plan coded does not depend on it). Summed over the meshes
// this is an open-loop model of the target's measure against lambda; it is scaled to agree with
// what the encode measured at its own lambda, and the next lambda is read from it where it
// crosses the target. Between two encodes on either side of the target the step stays inside
// them (interpolating their measures where the model would leave the bracket).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "encoder.h"

namespace d3dmc::enc {

namespace {

constexpr double kMinLambda = 1e-9, kMaxLambda = 1e-1;
// The grid: lambda * 2^k, k = -kGridHalf .. kGridHalf (a factor 64 either way).
constexpr int kGridHalf = 6;
// TargetOutcome::stepped: trials on either side of a distortion target this close in lambda.
constexpr double kStepLambdaRatio = 1.03;

bool rate_kind(Target::Kind kind) { return kind == Target::bpvf || kind == Target::kbps; }

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

struct Trial {
  double lambda;
  double value;  // the target's measure
  EncodeResult result;
  std::vector<double> grid_lambdas;
};

// The target's measure at each grid lambda, estimated from a trial.
std::vector<double> model(const Trial& t, const EncoderConfig& config, Target::Kind kind) {
  const EncodeResult& r = t.result;
  std::vector<double> out(t.grid_lambdas.size(), t.value);
  if (r.lambda_grid.size() != t.grid_lambdas.size()) return out;
  const RdGridPoint& own = r.lambda_grid[size_t(kGridHalf)];
  if (rate_kind(kind)) {
    double p_bits = 0, intra_vertices = 0;
    for (size_t i = 0; i < r.meshes.size(); ++i) {
      const MeshStats& m = r.meshes[i];
      if (m.intra) intra_vertices += double(m.vertex_count);
      else p_bits += m.bits_structure + m.bits_modes + m.bits_vectors;
    }
    const double total = 8.0 * double(r.stream_bytes);
    const double fixed = total - p_bits;  // I-meshes, headers, hashes
    const double scale = own.bits > 0 ? p_bits / own.bits : 1;
    EncoderConfig at = config;
    at.lambda = t.lambda;
    const int bits_here = position_bits_for(at);
    for (size_t j = 0; j < out.size(); ++j) {
      at.lambda = t.grid_lambdas[j];
      // An automatic lattice one bit finer or coarser: about a bit per coordinate in the I-mesh.
      const double intra = std::max(0.1 * fixed, fixed + 3.0 * intra_vertices * double(position_bits_for(at) - bits_here));
      out[j] = t.value * (intra + scale * r.lambda_grid[j].bits) / total;
    }
  } else {
    if (!(own.distortion > 0)) return out;
    const double power = config.squared_error ? 0.5 : 1.0;  // the measures are distances
    for (size_t j = 0; j < out.size(); ++j)
      out[j] = t.value * std::pow(std::max(r.lambda_grid[j].distortion, 1e-3 * own.distortion) / own.distortion, power);
  }
  return out;
}

// Where the model crosses the target, by interpolation in log lambda and log measure; the
// grid's end beyond which it lies when it does not.
double model_lambda(const Trial& t, const std::vector<double>& estimate, double target) {
  const size_t n = estimate.size();
  for (size_t j = 0; j + 1 < n; ++j) {
    const double a = estimate[j] - target, b = estimate[j + 1] - target;
    if (a == 0) return t.grid_lambdas[j];
    if ((a < 0) != (b < 0) || b == 0) {
      const double ya = std::log(estimate[j]), yb = std::log(estimate[j + 1]);
      const double f = yb != ya ? (std::log(target) - ya) / (yb - ya) : 0.5;
      return std::exp(std::log(t.grid_lambdas[j]) + f * (std::log(t.grid_lambdas[j + 1]) - std::log(t.grid_lambdas[j])));
    }
  }
  // Rate falls and distortion rises with lambda: the side the target lies on.
  const bool increasing = estimate.back() > estimate.front();
  const bool above = target > std::max(estimate.front(), estimate.back());
  return increasing == above ? t.grid_lambdas.back() : t.grid_lambdas.front();
}

}  // namespace

const char* target_name(Target::Kind kind) {
  switch (kind) {
    case Target::bpvf: return "bpvf";
    case Target::kbps: return "kbps";
    case Target::mean_error: return "dm";
    case Target::area_distance: return "da";
    default: return "none";
  }
}

double target_measure(const EncodeResult& result, const EncoderConfig& config, Target::Kind kind) {
  switch (kind) {
    case Target::bpvf: return result_bpvf(result);
    case Target::kbps: return result_kbps(result, config);
    case Target::area_distance: return result.quality.area_normalized;
    default: return result_mean_error(result);
  }
}

EncodeResult encode_to_target(const std::vector<meshio::Mesh>& frames, const EncoderConfig& config, const Target& target,
                              const TargetOptions& options, TargetOutcome* outcome) {
  if (target.kind == Target::none || !(target.value > 0) || !std::isfinite(target.value))
    throw EncodeError("a target must be a positive number");
  if (config.mode == Mode::fixed || config.mode == Mode::direct)
    throw EncodeError(std::string("a target needs an RDO mode; ") + mode_name(config.mode) + " has no lambda");
  const bool rate = rate_kind(target.kind);
  const double T = target.value, tol = options.tolerance;
  // Too much rate or too little distortion: lambda must grow.
  auto lambda_too_small = [&](double v) { return rate ? v > T : v < T; };
  auto met = [&](double v) { return rate ? std::abs(v - T) <= tol * T : v <= T && v >= (1 - 2 * tol) * T; };

  std::vector<Trial> trials;
  size_t meshes_done = 0;
  // The trial the search ends with when no trial meets the target: the closest, preferring one
  // on the side the target allows (rate at or below it, or distortion at or below it).
  auto closest = [&]() {
    auto allowed = [&](double v) { return v <= T; };
    size_t best = 0;
    for (size_t i = 1; i < trials.size(); ++i) {
      const double a = std::abs(std::log(trials[i].value / T)), b = std::abs(std::log(trials[best].value / T));
      if (allowed(trials[i].value) != allowed(trials[best].value) ? allowed(trials[i].value) : a < b) best = i;
    }
    return best;
  };
  // The stream and reconstruction of a trial that can no longer be the result are released, so
  // that the search holds at most three of them (the newest, the closest, the closest with too
  // small a lambda: the result when a distortion target lies in a step) besides the frames.
  auto release_unneeded = [&]() {
    std::optional<size_t> below;
    for (size_t i = 0; i < trials.size(); ++i)
      if (lambda_too_small(trials[i].value) && (!below || trials[i].lambda > trials[*below].lambda)) below = i;
    const size_t keep = closest();
    for (size_t i = 0; i + 1 < trials.size(); ++i) {
      if (i == keep || (below && i == *below)) continue;
      std::vector<uint8_t>().swap(trials[i].result.stream);
      std::vector<LatticeFrame>().swap(trials[i].result.reconstruction);
    }
  };
  auto run = [&](double lambda) -> const Trial& {
    Trial t;
    t.lambda = lambda;
    EncoderConfig trial = config;
    trial.lambda = lambda;
    trial.measure_quality = config.measure_quality || target.kind == Target::area_distance;
    for (int k = -kGridHalf; k <= kGridHalf; ++k) t.grid_lambdas.push_back(lambda * std::exp2(double(k)));
    trial.lambda_grid = t.grid_lambdas;
    const int encode = int(trials.size()) + 1;
    const size_t before = meshes_done;
    trial.progress = [&, encode, before, lambda](size_t done, size_t total, uint64_t) {
      meshes_done = before + done;
      if (options.progress)
        options.progress({encode, lambda, meshes_done, total * size_t(std::max(3, encode))});
    };
    t.result = encode_sequence(frames, trial);
    meshes_done = before + frames.size();
    t.value = target_measure(t.result, trial, target.kind);
    trials.push_back(std::move(t));
    release_unneeded();
    return trials.back();
  };

  double lambda = std::clamp(config.lambda > 0 ? config.lambda : 2e-5, kMinLambda, kMaxLambda);
  std::optional<size_t> chosen;
  bool at_end = false;  // the range's end was tried and the target lies beyond it
  bool stepped = false;  // a distortion target inside a step of the measure
  double gain = 1;  // the measure's move per move the model promised, in logs
  while (int(trials.size()) < std::max(1, options.max_encodes)) {
    const Trial& t = run(lambda);
    if (met(t.value)) {
      chosen = trials.size() - 1;
      break;
    }
    const bool grow = lambda_too_small(t.value);
    if ((grow && lambda >= kMaxLambda) || (!grow && lambda <= kMinLambda)) {
      // A distortion target that even the largest lambda stays within: met at the least rate.
      if (!rate && !grow) {
        chosen = trials.size() - 1;
      } else {
        at_end = true;
      }
      break;
    }
    // The closest trials on either side of the target.
    std::optional<size_t> below, above;  // lambda too small / too large
    for (size_t i = 0; i < trials.size(); ++i) {
      if (lambda_too_small(trials[i].value)) {
        if (!below || trials[i].lambda > trials[*below].lambda) below = i;
      } else if (!above || trials[i].lambda < trials[*above].lambda) {
        above = i;
      }
    }
    // A distortion that jumps over the band between lambdas this close: the target lies in a step
    // of the measure (a mesh's quantizer or prediction changing), and the side within it is met.
    if (!rate && below && above && trials[*above].lambda / trials[*below].lambda < kStepLambdaRatio) {
      chosen = *below;
      stepped = true;
      break;
    }
    // The model from this encode, its steps scaled by how far the last step's measure moved
    // against how far the model of the encode before promised (closed-loop coding moves less,
    // or more, than one mesh planned against a fixed reference).
    const std::vector<double> estimate = model(t, config, target.kind);
    if (trials.size() >= 2) {
      const Trial& previous = trials[trials.size() - 2];
      const std::vector<double> promised = model(previous, config, target.kind);
      const double x = std::log2(t.lambda / previous.lambda) + kGridHalf;  // grid position
      if (x >= 0 && x <= 2 * kGridHalf) {
        const size_t j = std::min(size_t(x), size_t(2 * kGridHalf - 1));
        const double f = x - double(j);
        const double y = std::log(promised[j]) * (1 - f) + std::log(promised[j + 1]) * f;
        const double moved = std::log(t.value / previous.value), promise = y - std::log(previous.value);
        if (std::abs(promise) > 1e-6 && moved / promise > 0) gain = std::clamp(moved / promise, 0.3, 3.0);
      }
    }
    double next = model_lambda(t, estimate, std::exp(std::log(t.value) + std::log(T / t.value) / gain));
    if (below && above) {
      const Trial &lo = trials[*below], &hi = trials[*above];
      if (!(next > lo.lambda && next < hi.lambda)) {
        const double y_lo = std::log(lo.value), y_hi = std::log(hi.value);
        const double f = y_hi != y_lo ? (std::log(T) - y_lo) / (y_hi - y_lo) : 0.5;
        next = std::exp(std::log(lo.lambda) + std::clamp(f, 0.1, 0.9) * (std::log(hi.lambda) - std::log(lo.lambda)));
      }
    }
    next = std::clamp(next, kMinLambda, kMaxLambda);
    // A step that would repeat a lambda tried: half way to the other side instead.
    for (const Trial& done : trials)
      if (std::abs(std::log(next / done.lambda)) < 1e-3) next = grow ? std::min(kMaxLambda, next * 2) : std::max(kMinLambda, next / 2);
    lambda = next;
  }

  TargetOutcome out;
  out.target = target;
  out.encodes = int(trials.size());
  if (!chosen) chosen = closest();
  const Trial& c = trials[*chosen];
  out.lambda = c.lambda;
  out.reached = c.value;
  out.met = met(c.value) || (!rate && !at_end && c.value <= T && c.lambda >= kMaxLambda) || stepped;
  out.stepped = stepped;
  if (stepped)
    for (const Trial& t : trials)
      if (t.value > T && (out.step_above == 0 || t.value < out.step_above)) out.step_above = t.value;
  if (!out.met) {
    const EncodeResult& r = c.result;
    double intra_bits = 0;
    size_t intra_meshes = 0;
    for (const MeshStats& m : r.meshes)
      if (m.intra) {
        intra_bits += m.bits_intra;
        ++intra_meshes;
      }
    const double intra_share = 100.0 * intra_bits / (8.0 * double(r.stream_bytes));
    std::string text = std::string("--target-") + target_name(target.kind) + " " + number(T) + " not met: reached " +
                       number(c.value) + " at lambda " + number(c.lambda) + " with " + std::to_string(r.position_bits) +
                       " position bits after " + std::to_string(trials.size()) + " encodes";
    if (!at_end) {
      text += "; the measure does not reach the target within " + number(100 * tol) + " % at any lambda tried";
    } else if (rate && lambda_too_small(c.value)) {
      text += " (the largest lambda; I-meshes take " + number(intra_share) + " % of the bits). What would help: a coarser lattice (--position-bits " +
              std::to_string(std::max(1, r.position_bits - 2)) + ")";
      if (config.preserve_order) text += ", --no-preserve-order";
      if (config.frame_hash) text += ", --no-hash";
      if (intra_meshes > 1 || config.gom_length > 0) text += ", fewer I-meshes (a longer --gom)";
    } else if (rate) {
      text += " (the smallest lambda: the most rate the coder spends). What would help: a finer lattice (--position-bits " +
              std::to_string(std::min(kMaxPositionBits, r.position_bits + 2)) + ")";
    } else {
      text += " (the smallest lambda: the least distortion the lattice allows). What would help: a finer lattice (--position-bits " +
              std::to_string(std::min(kMaxPositionBits, r.position_bits + 2)) + ")";
    }
    out.advice = text;
  }
  *outcome = out;
  if (!out.met && !options.best_effort) throw TargetNotMet(out.advice, out);
  return std::move(trials[*chosen].result);
}

}  // namespace d3dmc::enc
