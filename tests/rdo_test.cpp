// The RD-optimized encoder: its reconstruction equals the decoder's output for every variant
// and lambda; the stream does not depend on the thread count; the paper's claim that the full
// RDO is nowhere worse than the other coders at matched distortion; and the quantization chosen
// with the error it leaves in later meshes' reference, not once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "decode_frames.h"
#include "decoder.h"
#include "encoder.h"
#include "rd_curve.h"
#include "test_sequences.h"

using namespace d3dmc;

namespace {


void expect_decoder_matches(const enc::EncodeResult& result) {
  const std::vector<dec::DecodedFrame> decoded = test::decode(result.stream, test::verifying());
  ASSERT_EQ(decoded.size(), result.reconstruction.size());
  for (size_t i = 0; i < decoded.size(); ++i) {
    ASSERT_EQ(decoded[i].frame.positions, result.reconstruction[i].positions) << "frame " << i;
    ASSERT_EQ(*decoded[i].frame.faces, *result.reconstruction[i].faces) << "frame " << i;
  }
}

class EverySequence : public testing::TestWithParam<test::NamedSequence> {};

TEST_P(EverySequence, EveryVariantAndLambdaDecodesToTheReconstruction) {
  const std::vector<meshio::Mesh> frames = test::load_frames(GetParam().folder, 6);
  for (enc::Mode mode : {enc::Mode::rdo, enc::Mode::rdo_trilinear_direct, enc::Mode::rdo_trilinear, enc::Mode::direct})
    for (double lambda : {0.0, 3e-6, 3e-5, 3e-4}) {
      enc::EncoderConfig config;
      config.mode = mode;
      config.lambda = lambda;
      config.measure_quality = false;
      SCOPED_TRACE(std::string(enc::mode_name(mode)) + " lambda " + std::to_string(lambda));
      expect_decoder_matches(enc::encode_sequence(frames, config));
    }
}

INSTANTIATE_TEST_SUITE_P(Rdo, EverySequence, testing::ValuesIn(test::test_sequences()),
                         [](const testing::TestParamInfo<test::NamedSequence>& info) { return info.param.name; });

std::vector<meshio::Mesh> sample(size_t n) { return test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/fox-walk", n); }

TEST(Rdo, StreamDoesNotDependOnTheThreadCount) {
  std::vector<std::vector<meshio::Mesh>> sequences = {sample(8)};
  const std::string horse = std::string(D3DMC_SHARED_DATA) + "/horse-gallop";
  if (std::filesystem::is_directory(horse)) sequences.push_back(test::load_frames(horse, 4));
  for (const auto& frames : sequences) {
    enc::EncoderConfig one, two, three;
    one.threads = 1;
    two.threads = 2;
    three.threads = 3;
    const std::vector<uint8_t> reference = enc::encode_sequence(frames, one).stream;
    EXPECT_EQ(enc::encode_sequence(frames, two).stream, reference);
    EXPECT_EQ(enc::encode_sequence(frames, three).stream, reference);
  }
}

TEST(Rdo, LambdaTradesRateForDistortion) {
  const std::vector<meshio::Mesh> frames = sample(8);
  double previous_bits = 1e300, previous_error = -1;
  for (double lambda : {1e-7, 1e-6, 1e-5, 1e-4, 1e-3}) {
    enc::EncoderConfig config;
    config.lambda = lambda;
    const enc::EncodeResult r = enc::encode_sequence(frames, config);
    EXPECT_LE(double(r.stream.size()), previous_bits) << "lambda " << lambda;
    EXPECT_GE(enc::result_mean_error(r), previous_error) << "lambda " << lambda;
    previous_bits = double(r.stream.size());
    previous_error = enc::result_mean_error(r);
  }
}

// Rate control: the measure lands within the tolerance, from the planner's lambda grid in a
// few encodes (not a bisection of a dozen), and the outcome says so. A rate target's second
// encode is steered: each mesh's lambda chosen as the rate accrues; with one lambda for every
// mesh (TargetOptions::steer false) the search takes whole encodes.
TEST(Rdo, TargetsAreMetInFewEncodes) {
  const std::vector<meshio::Mesh> frames = sample(22);
  const enc::EncoderConfig config;
  enc::TargetOutcome outcome;
  // Targets away from the rate steps where the automatic lattice changes (12 to 11 position bits
  // between lambda 1.36e-3 and 1.46e-3 takes these frames from 6.3 to 5.9 bpvf with every tool).
  for (const bool steer : {true, false})
    for (double bpvf : {7.0, 15.0}) {
      SCOPED_TRACE(std::string(steer ? "steered, " : "one lambda, ") + std::to_string(bpvf) + " bpvf");
      enc::TargetOptions options;
      options.steer = steer;
      const enc::EncodeResult rate = enc::encode_to_target(frames, config, {enc::Target::bpvf, bpvf}, options, &outcome);
      EXPECT_TRUE(outcome.met) << outcome.advice;
      EXPECT_NEAR(enc::result_bpvf(rate), bpvf, 0.02 * bpvf);
      EXPECT_DOUBLE_EQ(outcome.reached, enc::result_bpvf(rate));
      EXPECT_LE(outcome.encodes, steer ? 2 : 4);
      expect_decoder_matches(rate);
      if (outcome.steered) {
        // Each mesh's lambda is recorded, within the range the outcome gives, and they differ.
        double low = 1e300, high = 0;
        for (const enc::MeshStats& m : rate.meshes) {
          low = std::min(low, m.lambda);
          high = std::max(high, m.lambda);
        }
        EXPECT_DOUBLE_EQ(low, outcome.lambda_low);
        EXPECT_DOUBLE_EQ(high, outcome.lambda_high);
        EXPECT_LT(low, high);
        EXPECT_GE(low, outcome.lambda / 4);
        EXPECT_LE(high, outcome.lambda * 4);
      } else {
        EXPECT_FALSE(steer && outcome.encodes == 2) << "a second encode that is not steered";
        // The stream returned is the one an encode at the chosen lambda gives.
        enc::EncoderConfig at = config;
        at.lambda = outcome.lambda;
        EXPECT_EQ(enc::encode_sequence(frames, at).stream, rate.stream);
      }
    }
  const enc::EncodeResult quality =
      enc::encode_to_target(frames, config, {enc::Target::mean_error, 0.05}, {}, &outcome);
  EXPECT_TRUE(outcome.met) << outcome.advice;
  EXPECT_LE(enc::result_mean_error(quality), 0.05);
  // d_m of eight meshes moves in steps (a mesh's quantizer or prediction changing) between
  // lambdas a few per cent apart, some wider than the 4 % the target allows: there the search
  // ends at the step, with the lower side, and names the distortion just past it.
  if (outcome.stepped) {
    EXPECT_GT(outcome.step_above, 0.05);
  } else {
    EXPECT_GE(enc::result_mean_error(quality), 0.05 * 0.96);
  }
  EXPECT_LE(outcome.encodes, 8);
}

// A sequence longer than twice kProbeFrames is probed in segments (16 frames of 44 here, two
// segments of 8 spread over it) before its first whole encode, which is steered to the target.
TEST(Rdo, LongSequencesAreProbedThenSteered) {
  std::vector<meshio::Mesh> frames = sample(22);
  for (size_t i = 22; i-- > 0;) frames.push_back(frames[i]);  // there and back
  for (const double bpvf : {5.0, 9.0}) {
    SCOPED_TRACE(std::to_string(bpvf) + " bpvf");
    enc::TargetOutcome outcome;
    const enc::EncodeResult r = enc::encode_to_target(frames, enc::EncoderConfig{}, {enc::Target::bpvf, bpvf}, {}, &outcome);
    EXPECT_TRUE(outcome.met) << outcome.advice;
    EXPECT_NEAR(enc::result_bpvf(r), bpvf, 0.02 * bpvf);
    EXPECT_GE(outcome.probes, 1);
    EXPECT_EQ(outcome.probe_frames, 16u);
    EXPECT_TRUE(outcome.steered);
    EXPECT_LE(outcome.encodes, 2);
    EXPECT_EQ(r.meshes.size(), frames.size());
    expect_decoder_matches(r);
  }
}

// Steering: a mesh's lambda moves by the factor that brings the bits expected of it and the
// meshes after it to what is left, within the range allowed.
TEST(Rdo, SteeringMovesLambdaByWhatIsLeft) {
  enc::RateSteering s;
  s.stream_bits = 1000;
  s.steerable_from = {600, 400, 200, 0};  // three meshes of 200 steerable bits
  s.fixed_from = {300, 100, 50, 0};       // 200, 50 and 50 bits that lambda does not move
  s.slope = 0.5;
  s.max_factor = 4;
  // On course: mesh 1 with 100 bits of header and 500 of mesh 0 spent leaves 400 for 400.
  EXPECT_DOUBLE_EQ(enc::steering_factor(s, 1, 500), 1.0);
  // 50 bits over: 350 left for 400 expected: lambda up by (400 / 350)^2.
  EXPECT_NEAR(enc::steering_factor(s, 1, 550), std::pow(400.0 / 350.0, 2.0), 1e-12);
  // 100 bits under at mesh 2: 300 left for 200: lambda down.
  EXPECT_NEAR(enc::steering_factor(s, 2, 650), std::pow(200.0 / 300.0, 2.0), 1e-12);
  // Nothing left, or far too much: the range's ends.
  EXPECT_DOUBLE_EQ(enc::steering_factor(s, 2, 990), 4.0);
  EXPECT_DOUBLE_EQ(enc::steering_factor(s, 0, -1e6), 0.25);
  // Nothing to steer, or beyond the meshes known: lambda as it is.
  EXPECT_DOUBLE_EQ(enc::steering_factor(s, 3, 500), 1.0);
  EXPECT_DOUBLE_EQ(enc::steering_factor(s, 7, 500), 1.0);
}

// An encode steered to half its own rate takes lambda up mesh by mesh and spends less; the
// stream still decodes to the encoder's reconstruction.
TEST(Rdo, SteeredEncodeSpendsWhatItIsSteeredTo) {
  const std::vector<meshio::Mesh> frames = sample(8);
  enc::EncoderConfig config;
  config.measure_quality = false;
  const enc::EncodeResult free = enc::encode_sequence(frames, config);
  enc::RateSteering s;
  s.stream_bits = 0.6 * 8.0 * double(free.stream_bytes);
  s.steerable_from.assign(frames.size() + 1, 0);
  s.fixed_from.assign(frames.size() + 1, 0);
  for (size_t i = frames.size(); i-- > 0;) {
    const enc::MeshStats& m = free.meshes[i];
    const double steerable = m.intra ? 0 : m.bits_structure + m.bits_modes + m.bits_vectors;
    s.steerable_from[i] = s.steerable_from[i + 1] + steerable;
    s.fixed_from[i] = s.fixed_from[i + 1] + 8.0 * double(m.bytes) - steerable;
  }
  config.steering = &s;
  const enc::EncodeResult steered = enc::encode_sequence(frames, config);
  EXPECT_LT(double(steered.stream_bytes), 0.8 * double(free.stream_bytes));
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_GT(steered.meshes[i].lambda, config.lambda) << "mesh " << i;
  expect_decoder_matches(steered);
}

// A target no lambda reaches is an error that says what was reached and what would help; with
// best effort the closest encode is returned, marked as not met.
TEST(Rdo, UnreachableTargetsAreErrorsUnlessBestEffort) {
  const std::vector<meshio::Mesh> frames = sample(4);
  enc::TargetOutcome outcome;
  try {
    enc::encode_to_target(frames, enc::EncoderConfig{}, {enc::Target::bpvf, 0.01}, {}, &outcome);
    ADD_FAILURE() << "0.01 bpvf was accepted";
  } catch (const enc::TargetNotMet& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("reached"), std::string::npos) << message;
    EXPECT_NE(message.find("--position-bits"), std::string::npos) << message;
    EXPECT_FALSE(error.outcome().met);
    EXPECT_GT(error.outcome().reached, 0.01);
  }
  enc::TargetOptions best_effort;
  best_effort.best_effort = true;
  const enc::EncodeResult r =
      enc::encode_to_target(frames, enc::EncoderConfig{}, {enc::Target::bpvf, 0.01}, best_effort, &outcome);
  EXPECT_FALSE(outcome.met);
  EXPECT_DOUBLE_EQ(outcome.reached, enc::result_bpvf(r));
  EXPECT_GT(outcome.lambda, 1e-2) << "the closest rate is at the largest lambdas";
  EXPECT_THROW(enc::encode_to_target(frames, enc::EncoderConfig{}, {enc::Target::mean_error, 1e-12}, {}, &outcome),
               enc::TargetNotMet);
}

// The lambda grid is informative only: the stream does not depend on it, and its point at the
// encode's own lambda is the plan coded.
TEST(Rdo, LambdaGridLeavesTheStreamUnchanged) {
  const std::vector<meshio::Mesh> frames = sample(5);
  enc::EncoderConfig config;
  const enc::EncodeResult plain = enc::encode_sequence(frames, config);
  config.lambda_grid = {config.lambda / 4, config.lambda, config.lambda * 4};
  const enc::EncodeResult gridded = enc::encode_sequence(frames, config);
  EXPECT_EQ(plain.stream, gridded.stream);
  ASSERT_EQ(gridded.lambda_grid.size(), 3u);
  EXPECT_GT(gridded.lambda_grid[0].bits, gridded.lambda_grid[2].bits) << "more lambda, fewer bits";
  EXPECT_LT(gridded.lambda_grid[0].distortion, gridded.lambda_grid[2].distortion);
}

using test::RdPoint;  // bits: the P-mesh bits (the I-mesh is the same for every coder)
using test::rate_at;

std::vector<RdPoint> curve(const std::vector<meshio::Mesh>& frames, enc::Mode mode) {
  std::vector<RdPoint> points;
  auto add = [&](const enc::EncoderConfig& config) {
    const enc::EncodeResult r = enc::encode_sequence(frames, config);
    double bits = 0;
    for (const enc::MeshStats& m : r.meshes)
      if (!m.intra) bits += 8.0 * double(m.bytes);
    points.push_back({bits, enc::result_mean_error(r)});
  };
  enc::EncoderConfig config;
  config.mode = mode;
  config.frame_hash = false;
  config.measure_quality = false;
  config.intra_switch = false;  // the P-mesh coders compared: every mesh but the first a P-mesh
  if (mode == enc::Mode::direct) {
    for (int b = kMinQuantBits; b <= kMaxQuantBits; ++b) {
      config.mv_quant_bits = b;
      add(config);
    }
  } else if (mode == enc::Mode::fixed) {
    for (int b : {6, 8, 10})
      for (double threshold : {0.01, 0.03, 0.1, 0.3}) {
        config.mv_quant_bits = b;
        config.fixed_threshold = threshold;
        add(config);
      }
  } else {
    for (double lambda = 1e-7; lambda < 3e-3; lambda *= 1.6) {
      config.lambda = lambda;
      add(config);
    }
  }
  return points;
}


TEST(Rdo, FullRdoIsNowhereWorseThanTheOtherCoders) {
  const std::vector<meshio::Mesh> frames = sample(10);
  const std::vector<RdPoint> full = curve(frames, enc::Mode::rdo);
  double full_min = 1e300, full_max = 0;
  for (const RdPoint& p : full) {
    full_min = std::min(full_min, p.error);
    full_max = std::max(full_max, p.error);
  }
  for (enc::Mode other : {enc::Mode::direct, enc::Mode::fixed, enc::Mode::rdo_trilinear, enc::Mode::rdo_trilinear_direct}) {
    int compared = 0;
    for (const RdPoint& p : curve(frames, other)) {
      if (p.error < full_min || p.error > full_max) continue;  // outside the full RDO's measured range
      ++compared;
      // 2%: the search estimates rates at frozen context states; the coder adapts them.
      EXPECT_LE(rate_at(full, p.error), p.bits * 1.02)
          << enc::mode_name(other) << " reaches d_m " << p.error << " with " << p.bits << " bits";
    }
    EXPECT_GE(compared, 3) << enc::mode_name(other) << ": too few points inside the full RDO's range";
  }
}

}  // namespace

// The quantization of each P-mesh chosen with its error counted more than once (the error stays
// in the reference of the meshes after it): less rate at equal KG than the greedy choice, which
// counts it once, over the sample's range of lambdas.
TEST(Rdo, PersistentErrorWeighsOnTheQuantization) {
  const std::vector<meshio::Mesh> frames = sample(23);
  auto curve = [&](double weight) {
    std::vector<test::RdPoint> points;
    for (double lambda : {5e-5, 1e-4, 2e-4, 3.5e-4, 6e-4, 1.1e-3}) {
      enc::EncoderConfig config;
      config.lambda = lambda;
      config.quant_distortion_weight = weight;
      const enc::EncodeResult r = enc::encode_sequence(frames, config);
      EXPECT_TRUE(r.quality_measured);
      points.push_back({double(r.stream.size()), r.quality.karni_gotsman});
    }
    return points;
  };
  const std::vector<test::RdPoint> greedy = curve(1.0), weighed = curve(enc::EncoderConfig{}.quant_distortion_weight);
  // The mean log-rate ratio at KGs spread evenly in log over the range both curves measured.
  double lo = 0, hi = 1e300;
  for (const auto* points : {&greedy, &weighed}) {
    const auto [a, b] = std::minmax_element(points->begin(), points->end(),
                                            [](const test::RdPoint& x, const test::RdPoint& y) { return x.error < y.error; });
    lo = std::max(lo, a->error);
    hi = std::min(hi, b->error);
  }
  ASSERT_LT(lo, hi);
  double sum = 0;
  const int steps = 32;
  for (int k = 0; k <= steps; ++k) {
    const double error = std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * k / steps);
    sum += std::log(test::rate_at(weighed, error) / test::rate_at(greedy, error));
  }
  EXPECT_LT(std::exp(sum / (steps + 1)), 0.999);
}

// With the paper's Euclidean error the quantizations are compared by D + lambda R, as the paper
// does, whatever the weight: the stream is the one of weight 1.
TEST(Rdo, TheEuclideanErrorKeepsThePapersQuantizationChoice) {
  const std::vector<meshio::Mesh> frames = sample(12);
  int differs = 0;  // lambdas where, with the squared error, the weight changes the stream
  for (double lambda : {5e-5, 1e-4, 2e-4, 6e-4}) {
    enc::EncoderConfig config;
    config.lambda = lambda;
    config.squared_error = false;
    config.measure_quality = false;
    ASSERT_GT(config.quant_distortion_weight, 1.0);
    const std::vector<uint8_t> weighed = enc::encode_sequence(frames, config).stream;
    config.quant_distortion_weight = 1;
    EXPECT_EQ(weighed, enc::encode_sequence(frames, config).stream) << "lambda " << lambda;
    config.squared_error = true;
    const std::vector<uint8_t> greedy = enc::encode_sequence(frames, config).stream;
    config.quant_distortion_weight = 1.5;
    differs += greedy != enc::encode_sequence(frames, config).stream;
  }
  EXPECT_GE(differs, 1) << "the weight changes no stream: the comparison above shows nothing";
}
