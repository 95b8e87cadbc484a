// Rate control: lambda for a rate or distortion target, from what the RD search knows.
//
// Every encode of the search also has its RD search report, for every P-mesh, the bits and the
// distortion of the plan it would choose at a grid of lambdas around the encode's own
// (EncoderConfig::lambda_grid; the plan coded does not depend on it). Summed over the meshes
// this is an open-loop model of the target's measure against lambda; it is scaled to agree with
// what the encode measured at its own lambda, and the next lambda is read from it where it
// crosses the target. Between two encodes on either side of the target the step stays inside
// them (interpolating their measures where the model would leave the bracket).
//
// A rate target is steered: a probe codes a few segments of the sequence (a short sequence
// whole) with the grid, the model from it gives a lambda, and the whole encode at that lambda
// chooses each mesh's lambda around it as the rate accrues, from the bits the probe's meshes
// took and what their RD searches would have taken at the grid's lambdas (RateSteering), so
// that it usually ends within the tolerance. A second steered encode follows where the first
// missed or spread lambda too far; whole encodes at one lambda only where that too missed.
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
// A rate target's probe: the first kProbeFrames frames, or an eighth of the sequence where that
// is more; a sequence of up to twice as many frames is probed whole.
constexpr size_t kProbeFrames = 16;
constexpr size_t kSegmentFrames = 8;  // a probe in segments of this many frames
constexpr int kMaxProbes = 3;
// A steered encode that meets a rate target is taken where its lambdas spread at most this much
// (lambda_spread: about +-35 %); else a second is steered from what its meshes took.
constexpr double kMaxSpread = 0.3;
// The second steered encode's lambdas stay within a factor of this of its own (the first's are
// allowed RateSteering::max_factor): its expectations come from a whole encode near its lambda,
// and lambda closer to one codes with less distortion at the rate.
constexpr double kSecondMaxFactor = 2;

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
  std::vector<double> grid_lambdas;  // empty: the encode reported no grid
  bool steered = false;
};

// The log of a grid's bits at grid position x (0 .. 2 kGridHalf: lambda * 2^( x - kGridHalf )),
// interpolated in log lambda.
double grid_log_bits(const std::vector<RdGridPoint>& grid, double x) {
  x = std::clamp(x, 0.0, double(2 * kGridHalf));
  const size_t j = std::min(size_t(x), size_t(2 * kGridHalf - 1));
  const double f = x - double(j);
  return std::log(std::max(grid[j].bits, 1.0)) * (1 - f) + std::log(std::max(grid[j + 1].bits, 1.0)) * f;
}

// An encode a steering is estimated from: of the whole sequence (start 0), or of a segment of
// it from frame `start` on (a probe), at `lambda`.
struct Coded {
  size_t start;
  const EncodeResult* result;
  double lambda;
};

// What an encode of frame_count frames at `lambda` steered to stream_bits expects of each mesh,
// from encodes of the sequence or of segments of it: the bits each P-mesh coded there took,
// moved as its RD search's grid says they move to `lambda` (or, without a grid, from the mesh's
// own lambda by the slope); the sequence's first I-mesh as coded (on an automatic lattice about
// a bit a coordinate more for each position bit more); each mesh no encode coded as the P-meshes
// of the segment before it on average (a segment's own I-mesh is not the sequence's). The slope
// from the grid summed over the P-meshes, else `slope`.
RateSteering steering_from(const std::vector<Coded>& coded, const EncoderConfig& config, double lambda, double stream_bits,
                           double slope, size_t frame_count) {
  RateSteering s;
  s.stream_bits = stream_bits;
  const size_t grid_size = 2 * kGridHalf + 1;
  std::vector<RdGridPoint> grid(grid_size);
  bool gridded = true;
  for (const Coded& c : coded) {
    gridded = gridded && c.result->lambda_grid.size() == grid_size && c.lambda == coded[0].lambda;
    for (size_t j = 0; gridded && j < grid_size; ++j) grid[j].bits += c.result->lambda_grid[j].bits;
  }
  const double x = std::log2(lambda / coded[0].lambda) + kGridHalf;  // grid position
  s.slope = gridded ? std::clamp(-(grid_log_bits(grid, x + 0.5) - grid_log_bits(grid, x - 0.5)) / std::log(2.0), 0.2, 3.0)
                    : slope;
  std::vector<double> steerable(frame_count, -1), fixed(frame_count, 0);
  std::vector<double> region_steerable(coded.size(), 0), region_fixed(coded.size(), 0);
  for (size_t k = 0; k < coded.size(); ++k) {
    const Coded& c = coded[k];
    EncoderConfig at = config;
    at.lambda = c.lambda;
    const int bits_there = position_bits_for(at);
    at.lambda = lambda;
    const int more_bits = position_bits_for(at) - bits_there;
    const double cx = std::log2(lambda / c.lambda) + kGridHalf;
    size_t p_meshes = 0;
    for (size_t i = 0; i < c.result->meshes.size() && c.start + i < frame_count; ++i) {
      const MeshStats& m = c.result->meshes[i];
      if (m.intra && c.start + i > 0) continue;  // a segment's own I-mesh
      double own = m.intra ? 0 : m.bits_structure + m.bits_modes + m.bits_vectors;
      double rest = 8.0 * double(m.bytes) - own;
      if (m.intra) rest = std::max(0.1 * rest, rest + 3.0 * double(m.vertex_count) * double(more_bits));
      if (!m.intra && m.lambda_grid.size() == grid_size)
        own *= std::exp(grid_log_bits(m.lambda_grid, cx) - grid_log_bits(m.lambda_grid, kGridHalf));
      else if (!m.intra && m.lambda > 0)
        own *= std::pow(m.lambda / lambda, s.slope);
      steerable[c.start + i] = own;
      fixed[c.start + i] = rest;
      if (!m.intra) {
        region_steerable[k] += own;
        region_fixed[k] += rest;
        ++p_meshes;
      }
    }
    if (p_meshes > 0) {
      region_steerable[k] /= double(p_meshes);
      region_fixed[k] /= double(p_meshes);
    }
  }
  // The meshes not coded: as the P-meshes of the segment they follow.
  size_t k = 0;
  for (size_t i = 0; i < frame_count; ++i) {
    while (k + 1 < coded.size() && coded[k + 1].start <= i) ++k;
    if (steerable[i] < 0) {
      steerable[i] = region_steerable[k];
      fixed[i] = region_fixed[k];
    }
  }
  s.steerable_from.assign(frame_count + 1, 0);
  s.fixed_from.assign(frame_count + 1, 0);
  for (size_t i = frame_count; i-- > 0;) {
    s.steerable_from[i] = s.steerable_from[i + 1] + steerable[i];
    s.fixed_from[i] = s.fixed_from[i + 1] + fixed[i];
  }
  return s;
}

// How far a steered encode's lambdas spread: the standard deviation of their logs over its
// P-meshes, each weighed by its bits.
double lambda_spread(const EncodeResult& r) {
  double sum = 0, square = 0, weight = 0;
  for (const MeshStats& m : r.meshes)
    if (!m.intra && m.lambda > 0) {
      const double w = m.bits_structure + m.bits_modes + m.bits_vectors + 1, y = std::log(m.lambda);
      sum += w * y;
      square += w * y * y;
      weight += w;
    }
  if (!(weight > 0)) return 0;
  const double mean = sum / weight;
  return std::sqrt(std::max(0.0, square / weight - mean * mean));
}

// The bits of a stream's units outside its meshes' (the sequence header, the end of stream).
double outside_meshes(const EncodeResult& r) {
  double bits = 8.0 * double(r.stream_bytes);
  for (const MeshStats& m : r.meshes) bits -= 8.0 * double(m.bytes);
  return bits;
}

// The target's measure at each grid lambda, estimated from a trial.
std::vector<double> model(const Trial& t, const EncoderConfig& config, Target::Kind kind) {
  const EncodeResult& r = t.result;
  std::vector<double> out(t.grid_lambdas.size(), t.value);
  if (t.grid_lambdas.empty() || r.lambda_grid.size() != t.grid_lambdas.size()) return out;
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

// Where estimate (at grid_lambdas) crosses the target, by interpolation in log lambda and log
// measure; the grid's end beyond which it lies when it does not.
double crossing(const std::vector<double>& grid_lambdas, const std::vector<double>& estimate, double target) {
  const size_t n = estimate.size();
  for (size_t j = 0; j + 1 < n; ++j) {
    const double a = estimate[j] - target, b = estimate[j + 1] - target;
    if (a == 0) return grid_lambdas[j];
    if ((a < 0) != (b < 0) || b == 0) {
      const double ya = std::log(estimate[j]), yb = std::log(estimate[j + 1]);
      const double f = yb != ya ? (std::log(target) - ya) / (yb - ya) : 0.5;
      return std::exp(std::log(grid_lambdas[j]) + f * (std::log(grid_lambdas[j + 1]) - std::log(grid_lambdas[j])));
    }
  }
  // Rate falls and distortion rises with lambda: the side the target lies on.
  const bool increasing = estimate.back() > estimate.front();
  const bool above = target > std::max(estimate.front(), estimate.back());
  return increasing == above ? grid_lambdas.back() : grid_lambdas.front();
}

std::vector<double> grid_around(double lambda) {
  std::vector<double> out;
  for (int k = -kGridHalf; k <= kGridHalf; ++k) out.push_back(lambda * std::exp2(double(k)));
  return out;
}

}  // namespace

double steering_factor(const RateSteering& steering, size_t mesh, double bits_so_far, double taken, double expected) {
  const size_t n = steering.steerable_from.size();
  if (mesh + 1 >= n) return 1;
  const double prior = 2.0 * steering.steerable_from[0] / double(n - 1);
  const double steerable = steering.steerable_from[mesh] * (taken + prior) / (expected + prior);
  if (!(steerable > 0)) return 1;
  // What the meshes from this one on may take beyond what lambda does not move.
  const double left = steering.stream_bits - bits_so_far - steering.fixed_from[mesh];
  const double factor = left > 0 ? std::pow(steerable / left, 1.0 / steering.slope) : steering.max_factor;
  return std::clamp(factor, 1.0 / steering.max_factor, steering.max_factor);
}

double steering_expected(const RateSteering& steering, size_t mesh, double factor) {
  if (mesh + 1 >= steering.steerable_from.size()) return 0;
  return (steering.steerable_from[mesh] - steering.steerable_from[mesh + 1]) * std::pow(factor, -steering.slope);
}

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
  const bool steer = rate && options.steer && options.max_encodes >= 2;
  // An encode at lambda, reporting the lambda grid (or not), steered (or not).
  auto run = [&](double lambda, bool grid, const RateSteering* steering) -> const Trial& {
    Trial t;
    t.lambda = lambda;
    t.steered = steering != nullptr;
    EncoderConfig trial = config;
    trial.lambda = lambda;
    trial.steering = steering;
    trial.measure_quality = config.measure_quality || target.kind == Target::area_distance;
    if (grid) t.grid_lambdas = grid_around(lambda);
    trial.lambda_grid = t.grid_lambdas;
    const int encode = int(trials.size()) + 1;
    const size_t before = meshes_done;
    // The meshes the search is expected to code in all: this encode's and, after it, none where
    // it is steered (a second steered encode adds its own), one whole encode after the first of a
    // steered search, else about three whole encodes in all.
    const size_t after = steering ? 0 : steer ? frames.size() : frames.size() * size_t(std::max(0, 3 - encode));
    trial.progress = [&, encode, before, lambda, after](size_t done, size_t total, uint64_t) {
      meshes_done = before + done;
      if (options.progress) options.progress({encode, lambda, meshes_done, before + total + after});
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
  RateSteering steering;
  bool steered = false;  // the steered encodes were tried
  int probes = 0;
  const size_t n = frames.size();
  // A rate target's stream bits: its measure is in proportion to them.
  double target_bits = 0;
  if (rate) {
    EncodeResult unit;
    unit.stream_bytes = 1;
    unit.meshes.resize(n);
    for (size_t i = 0; i < n; ++i) {
      unit.meshes[i].vertex_count = uint32_t(frames[i].positions.size());
      unit.meshes[i].mesh_time = config.mesh_times.empty() ? uint32_t(i) : config.mesh_times[i];
    }
    target_bits = 8.0 * T / target_measure(unit, config, target.kind);
  }
  // Steered encodes at `at`, from the expectation given; a second one, where the first missed,
  // from what that one's meshes took (the lattice and the I-mesh as it coded them); then, if that
  // too missed, whole encodes at one lambda from the one its rate suggests.
  auto steer_from = [&](RateSteering expected, double at) {
    steered = true;
    steering = std::move(expected);
    for (int k = 0; k < 2 && !chosen && int(trials.size()) < options.max_encodes; ++k) {
      const Trial& t = run(at, false, &steering);
      // Met with lambdas close enough to one, or met by the second: done.
      if (met(t.value) && (k == 1 || lambda_spread(t.result) <= kMaxSpread)) {
        chosen = trials.size() - 1;
      } else {
        // The next from this one's meshes, around the lambda they were coded at (weighed by
        // their bits), not the one that missed.
        double log_sum = 0, weight = 0;
        for (const MeshStats& m : t.result.meshes)
          if (!m.intra && m.lambda > 0) {
            const double bits = m.bits_structure + m.bits_modes + m.bits_vectors + 1;
            log_sum += bits * std::log(m.lambda);
            weight += bits;
          }
        if (weight > 0) at = std::clamp(std::exp(log_sum / weight) * std::pow(t.value / T, 1.0 / steering.slope), kMinLambda, kMaxLambda);
        steering = steering_from({{0, &t.result, t.lambda}}, config, at, target_bits, steering.slope, n);
        steering.max_factor = kSecondMaxFactor;
      }
    }
    // The first met, where the second did not.
    for (size_t i = 0; i < trials.size() && !chosen; ++i)
      if (trials[i].steered && met(trials[i].value)) chosen = i;
    lambda = std::clamp(at * std::pow(trials.back().value / T, 1.0 / steering.slope), kMinLambda, kMaxLambda);
  };
  const size_t probe_frames = n <= kProbeFrames * 2 ? n : std::max(kProbeFrames, n / 8);
  if (steer) {
    // A probe: frames of the sequence (all of a short one) at lambda with the grid, from which
    // what the whole sequence takes at each grid lambda is estimated; again from the grid's end
    // where the target lies beyond it.
    for (int p = 0; p < kMaxProbes && !steered && !chosen; ++p) {
      std::vector<EncodeResult> segment_results;
      std::vector<Coded> probe;
      if (probe_frames == n) {
        const Trial& t = run(lambda, true, nullptr);
        if (met(t.value)) {
          chosen = trials.size() - 1;
          break;
        }
        probe.push_back({0, &t.result, lambda});
      } else {
        // Segments of kSegmentFrames spread evenly over the sequence, each from an I-mesh of its own.
        const size_t segments = (probe_frames + kSegmentFrames - 1) / kSegmentFrames;
        segment_results.resize(segments);
        const size_t probe_start = meshes_done;
        for (size_t k = 0; k < segments; ++k) {
          const size_t start = k * n / segments, count = std::min(kSegmentFrames, n - start);
          std::vector<meshio::Mesh> part(frames.begin() + ptrdiff_t(start), frames.begin() + ptrdiff_t(start + count));
          EncoderConfig trial = config;
          trial.lambda = lambda;
          trial.measure_quality = false;
          trial.lambda_grid = grid_around(lambda);
          // Only the P-meshes count, and the first segment's I-mesh (the sequence's): the other
          // segments' I-meshes at one Draco speed and on the lattice itself, no I-mesh weighed.
          trial.intra_switch = false;
          if (k > 0) {
            trial.tools.intra_shift = false;
            if (trial.draco_speed == kDracoSpeedSmallest) trial.draco_speed = 0;
          }
          if (!trial.mesh_times.empty())
            trial.mesh_times.assign(config.mesh_times.begin() + ptrdiff_t(start), config.mesh_times.begin() + ptrdiff_t(start + count));
          const size_t before = meshes_done;
          const double at = lambda;
          trial.progress = [&, before, at](size_t done, size_t, uint64_t) {
            meshes_done = before + done;
            if (options.progress)
              options.progress({0, at, meshes_done, probe_start + segments * kSegmentFrames + n});
          };
          segment_results[k] = encode_sequence(part, trial);
          meshes_done = before + count;
          probe.push_back({start, &segment_results[k], lambda});
        }
        ++probes;
      }
      const std::vector<double> grid = grid_around(lambda);
      std::vector<double> estimate(grid.size());
      for (size_t j = 0; j < grid.size(); ++j) {
        const RateSteering e = steering_from(probe, config, grid[j], 0, 1, n);
        estimate[j] = outside_meshes(*probe[0].result) + e.fixed_from[0] + e.steerable_from[0];
      }
      const double next = std::clamp(crossing(grid, estimate, target_bits), kMinLambda, kMaxLambda);
      if (next > grid.front() && next < grid.back()) {
        steer_from(steering_from(probe, config, next, target_bits, 1, n), next);
      } else if (next == lambda) {
        break;  // the target lies beyond the range of lambda: the whole encodes below say so
      } else {
        lambda = next;
      }
    }
  }
  while (!chosen && int(trials.size()) < std::max(1, options.max_encodes)) {
    const Trial& t = run(lambda, true, nullptr);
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
    if (trials.size() >= 2 && !trials[trials.size() - 2].grid_lambdas.empty()) {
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
    double next = crossing(t.grid_lambdas, estimate, std::exp(std::log(t.value) + std::log(T / t.value) / gain));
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
    // A rate target: steered encodes at the lambda the model gives, once it crosses the target
    // inside its grid, where the probes did not get there.
    if (steer && !steered && next > t.grid_lambdas.front() && next < t.grid_lambdas.back())
      steer_from(steering_from({{0, &t.result, t.lambda}}, config, next, target_bits, 1, n), next);
  }

  TargetOutcome out;
  out.target = target;
  out.encodes = int(trials.size());
  out.probes = probes;
  out.probe_frames = probes > 0 ? probe_frames : 0;
  if (!chosen) chosen = closest();
  const Trial& c = trials[*chosen];
  out.lambda = c.lambda;
  out.reached = c.value;
  out.met = met(c.value) || (!rate && !at_end && c.value <= T && c.lambda >= kMaxLambda) || stepped;
  out.stepped = stepped;
  out.steered = c.steered;
  if (c.steered) {
    out.lambda_low = INFINITY;
    for (const MeshStats& m : c.result.meshes) {
      out.lambda_low = std::min(out.lambda_low, m.lambda);
      out.lambda_high = std::max(out.lambda_high, m.lambda);
    }
  }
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
