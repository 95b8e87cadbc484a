// Affine prediction (version 1.4, clause 8.4.7.1): the spec's worked example, the decoder's and
// the encoder's fits against each other on random and extreme neighbourhoods, and every ridge
// decoded to the encoder's reconstruction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "affine_fit.h"
#include "affine_prediction.h"
#include "decode_frames.h"
#include "encoder.h"
#include "test_sequences.h"

using namespace d3dmc;

namespace {

std::vector<meshio::Mesh> sample(size_t n) { return test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/fox-walk", n); }

struct Neighbourhood {
  std::vector<std::array<int64_t, 3>> reference, motion;
  std::array<int64_t, 3> reference_v{};
};

// The rounded mean of 8.4.7 over every neighbour.
std::array<int64_t, 3> rounded_mean(const Neighbourhood& h) {
  std::array<int64_t, 3> mean{0, 0, 0};
  const int64_t n = int64_t(h.motion.size());
  if (n == 0) return mean;
  for (int c = 0; c < 3; ++c) {
    int64_t sum = 0;
    for (const auto& m : h.motion) sum += m[c];
    const int64_t q = (std::llabs(sum) + n / 2) / n;
    mean[size_t(c)] = sum < 0 ? -q : q;
  }
  return mean;
}

std::array<int64_t, 3> decoder_correction(int ridge, const Neighbourhood& h) {
  dec::AffineNeighbours k;
  for (size_t i = 0; i < h.reference.size() && k.count < kAffineMaxNeighbours; ++i, ++k.count)
    for (int c = 0; c < 3; ++c) {
      k.reference[k.count][c] = h.reference[i][size_t(c)];
      k.motion[k.count][c] = h.motion[i][size_t(c)];
    }
  const std::array<int64_t, 3> mean = rounded_mean(h);
  std::array<int64_t, 3> out{};
  dec::affine_correction(ridge, k, h.reference_v.data(), mean.data(), out.data());
  return out;
}

std::array<int64_t, 3> encoder_correction(int ridge, const Neighbourhood& h) {
  enc::FitNeighbours fit;
  for (size_t i = 0; i < h.reference.size(); ++i) {
    const int32_t point[3] = {int32_t(h.reference[i][0]), int32_t(h.reference[i][1]), int32_t(h.reference[i][2])};
    fit.add(point, h.motion[i].data());
  }
  const int32_t v[3] = {int32_t(h.reference_v[0]), int32_t(h.reference_v[1]), int32_t(h.reference_v[2])};
  const std::array<int64_t, 3> mean = rounded_mean(h);
  std::array<int64_t, 3> out{};
  enc::affine_fit_correction(ridge, fit, v, mean.data(), out.data());
  return out;
}

Neighbourhood spec_example() {
  Neighbourhood h;
  h.reference = {{1000, 1000, 1000}, {1200, 1000, 1000}, {1000, 1200, 1000}};
  h.motion = {{25, -18, 2}, {25, 22, 2}, {-15, -18, 2}};
  h.reference_v = {1200, 1200, 1000};
  return h;
}

TEST(AffinePrediction, TheSpecExampleGivesItsCorrection) {
  const Neighbourhood h = spec_example();
  const std::array<int64_t, 3> mean = rounded_mean(h);
  EXPECT_EQ(mean, (std::array<int64_t, 3>{12, -5, 2}));
  EXPECT_EQ(decoder_correction(2, h), (std::array<int64_t, 3>{-20, 20, 0})) << "clause 8.4.7.1, G = 4";
  EXPECT_EQ(encoder_correction(2, h), (std::array<int64_t, 3>{-20, 20, 0}));
}

TEST(AffinePrediction, ATranslationOrTooFewNeighboursGiveNoCorrection) {
  Neighbourhood h = spec_example();
  for (auto& m : h.motion) m = {7, -3, 11};  // the neighbourhood only moves
  for (int ridge = 1; ridge < 4; ++ridge) EXPECT_EQ(decoder_correction(ridge, h), (std::array<int64_t, 3>{0, 0, 0}));
  h = spec_example();
  h.reference.resize(1);
  h.motion.resize(1);
  EXPECT_EQ(decoder_correction(3, h), (std::array<int64_t, 3>{0, 0, 0})) << "one known neighbour: the mean alone";
  // All neighbours at one reference position: no shape to fit.
  h = spec_example();
  for (auto& r : h.reference) r = {500, 500, 500};
  EXPECT_EQ(decoder_correction(1, h), (std::array<int64_t, 3>{0, 0, 0}));
}

// A neighbourhood rotated about its centre: the weaker the ridge, the nearer the prediction
// comes to the vertex's true motion, and every ridge is nearer than the mean alone.
TEST(AffinePrediction, ARotationIsCarriedToTheVertex) {
  const double angle = 0.05;
  Neighbourhood h;
  const int64_t ring[6][2] = {{400, 0}, {200, 346}, {-200, 346}, {-400, 0}, {-200, -346}, {200, -346}};
  auto rotated = [&](int64_t x, int64_t y) {
    return std::array<int64_t, 3>{std::llround(x * std::cos(angle) - y * std::sin(angle)) - x,
                                  std::llround(x * std::sin(angle) + y * std::cos(angle)) - y, 0};
  };
  // Five of the six ring vertices are known; v is the sixth, moved as they are.
  for (int i = 0; i < 5; ++i) {
    h.reference.push_back({10000 + ring[i][0], 10000 + ring[i][1], 10000});
    h.motion.push_back(rotated(ring[i][0], ring[i][1]));
  }
  h.reference_v = {10000 + ring[5][0], 10000 + ring[5][1], 10000};
  const std::array<int64_t, 3> truth = rotated(ring[5][0], ring[5][1]);
  const std::array<int64_t, 3> mean = rounded_mean(h);
  auto error = [&](const std::array<int64_t, 3>& correction) {
    double e = 0;
    for (int c = 0; c < 3; ++c) e += std::pow(double(mean[c] + correction[c] - truth[c]), 2);
    return std::sqrt(e);
  };
  const double without = error({0, 0, 0});
  ASSERT_GT(without, 10) << "the mean misses the rotation";
  double previous = without;
  for (int ridge = 1; ridge < 4; ++ridge) {
    const double e = error(decoder_correction(ridge, h));
    EXPECT_LT(e, previous) << "ridge " << ridge;
    previous = e;
  }
  EXPECT_LT(previous, 0.2 * without) << "the weakest ridge recovers most of the rotation";
}

// The decoder's fit (normative) and the encoder's mirror agree everywhere, including the largest
// positions and motions a stream can carry and more than eight known neighbours.
TEST(AffinePrediction, DecoderAndEncoderFitsAgree) {
  std::mt19937_64 random(20261216);
  const int64_t lattice_max = (int64_t{1} << 24) - 1;
  for (int trial = 0; trial < 20000; ++trial) {
    Neighbourhood h;
    const int count = int(random() % 11);
    const int64_t spread = int64_t{1} << (random() % 25);
    const int64_t centre = int64_t(random() % uint64_t(lattice_max + 1));
    auto position = [&]() {
      std::array<int64_t, 3> p;
      for (auto& x : p)
        x = std::clamp<int64_t>(centre + int64_t(random() % uint64_t(2 * spread + 1)) - spread, 0, lattice_max);
      return p;
    };
    const int64_t motion_spread = int64_t{1} << (random() % 25);
    for (int i = 0; i < count; ++i) {
      h.reference.push_back(position());
      std::array<int64_t, 3> m;
      for (auto& x : m) x = int64_t(random() % uint64_t(2 * motion_spread + 1)) - motion_spread;
      h.motion.push_back(m);
    }
    h.reference_v = position();
    const int ridge = 1 + int(random() % 3);
    ASSERT_EQ(decoder_correction(ridge, h), encoder_correction(ridge, h)) << "trial " << trial;
  }
}

TEST(AffinePrediction, EveryRidgeDecodesToTheReconstruction) {
  const std::vector<meshio::Mesh> frames = sample(5);
  std::vector<std::vector<uint8_t>> streams;
  for (int ridge = 0; ridge < 4; ++ridge) {
    enc::StreamOverrides overrides;
    overrides.affine_ridge = [ridge](uint32_t) { return ridge; };
    enc::EncoderConfig config;
    config.tools = enc::CodingTools::all();
    config.overrides = &overrides;
    config.lambda = 5e-6;
    config.measure_quality = false;
    const enc::EncodeResult result = enc::encode_sequence(frames, config);
    EXPECT_EQ(result.stream[5], 7) << "version_minor (all tools: affine prediction with its key geometry, the lean and compact headers)";
    const std::vector<dec::DecodedFrame> decoded = test::decode(result.stream, test::verifying());
    ASSERT_EQ(decoded.size(), frames.size());
    for (size_t i = 0; i < decoded.size(); ++i)
      ASSERT_EQ(decoded[i].frame.positions, result.reconstruction[i].positions) << "ridge " << ridge << " frame " << i;
    streams.push_back(result.stream);
  }
  for (int ridge = 1; ridge < 4; ++ridge) EXPECT_NE(streams[size_t(ridge)], streams[0]) << "ridge " << ridge;
}

TEST(AffinePrediction, WithoutSpatialPredictionTheStreamIsNotVersion14) {
  enc::EncoderConfig config;
  config.tools = enc::CodingTools::paper();
  config.tools.affine_prediction = config.tools.temporal_prediction = true;
  config.measure_quality = false;
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 1) << "affine prediction corrects spatial prediction";
}

}  // namespace
