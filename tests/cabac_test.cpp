// The CABAC engine (9.3) and binarizations (9.2): encoder and decoder round trips, and the
// engine tables against ITU-T H.264 Tables 9-44 and 9-45.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "bit_reader.h"
#include "bit_writer.h"
#include "cabac_decoder.h"
#include "cabac_encoder.h"
#include "cabac_tables.h"
#include "syntax.h"

using namespace d3dmc;

namespace {

// H.264 Table 9-44 (rangeTabLPS) as the standard prints it, a column per qCodIRangeIdx,
// transcribed independently of lib/cabac_tables.cpp.
const int kH264RangeTabLps[4][64] = {
    {128, 128, 128, 123, 116, 111, 105, 100, 95, 90, 85, 81, 77, 73, 69, 66, 62, 59, 56, 53, 51, 48,
     46,  43,  41,  39,  37,  35,  33,  32,  30, 29, 27, 26, 24, 23, 22, 21, 20, 19, 18, 17, 16, 15,
     14,  14,  13,  12,  12,  11,  11,  10,  10, 9,  9,  8,  8,  7,  7,  7,  6,  6,  6,  2},
    {176, 167, 158, 150, 142, 135, 128, 122, 116, 110, 104, 99, 94, 89, 85, 80, 76, 72, 69, 65, 62, 59,
     56,  53,  50,  48,  45,  43,  41,  39,  37,  35,  33,  31, 30, 28, 27, 26, 24, 23, 22, 21, 20, 19,
     18,  17,  16,  15,  14,  14,  13,  12,  12,  11,  11,  10, 9,  9,  9,  8,  8,  7,  7,  2},
    {208, 197, 187, 178, 169, 160, 152, 144, 137, 130, 123, 117, 111, 105, 100, 95, 90, 86, 81, 77, 73, 69,
     66,  63,  59,  56,  54,  51,  48,  46,  43,  41,  39,  37,  35,  33,  32,  30, 29, 27, 26, 25, 23, 22,
     21,  20,  19,  18,  17,  16,  15,  15,  14,  13,  12,  12,  11,  11,  10, 10, 9,  9,  8,  2},
    {240, 227, 216, 205, 195, 185, 175, 166, 158, 150, 142, 135, 128, 122, 116, 110, 104, 99, 94, 89, 85, 80,
     76,  72,  69,  65,  62,  59,  56,  53,  50,  48,  45,  43,  41,  39,  37,  35,  33,  31, 30, 28, 27, 25,
     24,  23,  22,  21,  20,  19,  18,  17,  16,  15,  14,  14,  13,  12,  12,  11,  11,  10, 9,  2},
};

// H.264 Table 9-45 transIdxLPS; transIdxMPS is Min( pStateIdx + 1, 62 ) below 63, and 63 at 63.
const int kH264TransIdxLps[64] = {0,  0,  1,  2,  2,  4,  4,  5,  6,  7,  8,  9,  9,  11, 11, 12,
                                  13, 13, 15, 15, 16, 16, 18, 18, 19, 19, 21, 21, 22, 22, 23, 24,
                                  24, 25, 26, 26, 27, 27, 28, 29, 29, 30, 30, 30, 31, 32, 32, 33,
                                  33, 33, 34, 34, 35, 35, 35, 36, 36, 36, 37, 37, 37, 38, 38, 63};

TEST(CabacTables, RangeTabLpsEqualsH264) {
  for (int s = 0; s < 64; ++s)
    for (int q = 0; q < 4; ++q) EXPECT_EQ(kRangeTabLps[s][q], kH264RangeTabLps[q][s]) << "pStateIdx " << s << " qCodIRangeIdx " << q;
}

TEST(CabacTables, TransitionsEqualH264) {
  for (int s = 0; s < 64; ++s) {
    EXPECT_EQ(kTransIdxLps[s], kH264TransIdxLps[s]) << "transIdxLPS " << s;
    EXPECT_EQ(kTransIdxMps[s], s == 63 ? 63 : std::min(s + 1, 62)) << "transIdxMPS " << s;
  }
}

enum class BinKind { regular, bypass, terminate };
struct Bin {
  BinKind kind;
  int context;
  int value;
};

// Encodes bins, then decodes them with a fresh context table and compares.
void round_trip(const std::vector<Bin>& bins, int contexts_used) {
  std::vector<ContextState> enc_ctx(contexts_used, ContextState{0, 0}), dec_ctx = enc_ctx;
  enc::BitWriter writer;
  enc::CabacEncoder encoder(&writer);
  for (const Bin& b : bins) {
    if (b.kind == BinKind::regular) encoder.encode_decision(enc_ctx[b.context], b.value);
    else if (b.kind == BinKind::bypass) encoder.encode_bypass(b.value);
    else encoder.encode_terminate(0);
  }
  encoder.encode_terminate(1);
  while (!writer.byte_aligned()) writer.write_bit(0);
  const std::vector<uint8_t>& bytes = writer.bytes();

  dec::BitReader reader(bytes.data(), bytes.size());
  dec::CabacDecoder decoder;
  ASSERT_TRUE(decoder.init(&reader));
  for (size_t i = 0; i < bins.size(); ++i) {
    const Bin& b = bins[i];
    int got;
    if (b.kind == BinKind::regular) got = decoder.decode_decision(dec_ctx[b.context]);
    else if (b.kind == BinKind::bypass) got = decoder.decode_bypass();
    else got = decoder.decode_terminate();
    ASSERT_EQ(got, b.kind == BinKind::terminate ? 0 : b.value) << "bin " << i;
  }
  EXPECT_EQ(decoder.decode_terminate(), 1);
  // The engine reads the data on its own; the reader goes on where the engine stopped.
  EXPECT_FALSE(decoder.read_past_end()) << "the decoder read past the end of the data";
  reader.rewind_to(decoder.consumed_bits());
  EXPECT_FALSE(reader.error());
  // After the terminating bin only the alignment bits (all zero) remain.
  EXPECT_LT(reader.bits_left(), 8u);
  while (reader.bits_left()) EXPECT_EQ(reader.read_bit(), 0u);
  for (int c = 0; c < contexts_used; ++c) {
    EXPECT_EQ(enc_ctx[c].p_state_idx, dec_ctx[c].p_state_idx);
    EXPECT_EQ(enc_ctx[c].val_mps, dec_ctx[c].val_mps);
  }
}

TEST(Cabac, EmptyDataRoundTrips) { round_trip({}, 1); }

TEST(Cabac, RegularBinsRoundTripAtEverySkew) {
  std::mt19937 rng(7);
  for (double p_one : {0.0, 0.01, 0.2, 0.5, 0.8, 0.99, 1.0}) {
    std::bernoulli_distribution one(p_one);
    std::vector<Bin> bins;
    for (int i = 0; i < 20000; ++i) bins.push_back({BinKind::regular, i % 3, int(one(rng))});
    round_trip(bins, 3);
  }
}

TEST(Cabac, MixedRegularBypassTerminateRoundTrip) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> kind(0, 9), ctx(0, 7), bit(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Bin> bins;
    const int count = 1 + trial * 97;
    for (int i = 0; i < count; ++i) {
      const int k = kind(rng);
      if (k < 6) bins.push_back({BinKind::regular, ctx(rng), bit(rng) | (k < 3)});
      else if (k < 9) bins.push_back({BinKind::bypass, 0, bit(rng)});
      else bins.push_back({BinKind::terminate, 0, 0});
    }
    round_trip(bins, 8);
  }
}

TEST(Cabac, LongRunsOfBypassBinsRoundTrip) {
  // Long bypass runs exercise the encoder's outstanding-bit handling.
  std::vector<Bin> bins;
  for (int i = 0; i < 5000; ++i) bins.push_back({BinKind::bypass, 0, i % 2});
  for (int i = 0; i < 5000; ++i) bins.push_back({BinKind::bypass, 0, 1});
  round_trip(bins, 1);
}

// Bypass bins decoded n at a time (a long division) give what n single DecodeBypass calls give,
// interleaved with regular bins at every codIRange the contexts lead to.
TEST(Cabac, BypassBinsDecodedTogetherEqualSingleBins) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> bit(0, 1), run(1, 16);
  struct Group {
    int context_bin;  // a regular bin before the group, context 0
    std::vector<int> bypass;
  };
  std::vector<Group> groups(3000);
  std::vector<ContextState> enc_ctx(1, ContextState{0, 0}), dec_ctx = enc_ctx;
  enc::BitWriter writer;
  enc::CabacEncoder encoder(&writer);
  for (Group& g : groups) {
    g.context_bin = bit(rng) & bit(rng);  // skewed, so that codIRange varies
    encoder.encode_decision(enc_ctx[0], g.context_bin);
    g.bypass.resize(size_t(run(rng)));
    for (int& b : g.bypass) encoder.encode_bypass(b = bit(rng));
  }
  encoder.encode_terminate(1);
  while (!writer.byte_aligned()) writer.write_bit(0);
  dec::BitReader reader(writer.bytes().data(), writer.bytes().size());
  dec::CabacDecoder decoder;
  ASSERT_TRUE(decoder.init(&reader));
  for (size_t i = 0; i < groups.size(); ++i) {
    ASSERT_EQ(decoder.decode_decision(dec_ctx[0]), groups[i].context_bin) << "group " << i;
    const int n = int(groups[i].bypass.size());
    uint32_t expected = 0;
    for (int b : groups[i].bypass) expected = (expected << 1) | uint32_t(b);
    ASSERT_EQ(decoder.decode_bypass_bins(n), expected) << "group " << i << ", " << n << " bins";
  }
  EXPECT_EQ(decoder.decode_terminate(), 1);
  EXPECT_FALSE(decoder.read_past_end());
}

TEST(Cabac, CodIOffsetOf510IsRejectedAtInit) {
  const uint8_t data[2] = {0xFF, 0x00};  // first nine bits 111111110 = 510
  dec::BitReader reader(data, 2);
  dec::CabacDecoder decoder;
  EXPECT_FALSE(decoder.init(&reader));
}

// One coded value through UEGk and back.
int64_t uegk_round_trip(int unary_cutoff, int eg_order, int64_t value, uint64_t* bins = nullptr) {
  std::vector<ContextState> enc_ctx(kMaxUnaryCutoff, ContextState{0, 0}), dec_ctx = enc_ctx;
  enc::BitWriter writer;
  enc::CabacEncoder encoder(&writer);
  enc::encode_uegk(encoder, enc_ctx.data(), unary_cutoff, eg_order, value);
  if (bins) *bins = encoder.bin_count();
  encoder.encode_terminate(1);
  while (!writer.byte_aligned()) writer.write_bit(0);
  dec::BitReader reader(writer.bytes().data(), writer.bytes().size());
  dec::CabacDecoder decoder;
  EXPECT_TRUE(decoder.init(&reader));
  int64_t decoded = 0;
  EXPECT_TRUE(dec::decode_uegk(decoder, dec_ctx.data(), unary_cutoff, eg_order, &decoded));
  EXPECT_EQ(decoder.decode_terminate(), 1);
  return decoded;
}

TEST(Binarization, UegkRoundTripsAtItsEdges) {
  for (int u : {0, 1, 2, 5, kMaxUnaryCutoff})
    for (int k : {0, 1, 3, kMaxEgOrder}) {
      std::vector<int64_t> values = {0, 1, 2, u - 1, u, u + 1, u + (1 << k) - 1, u + (1 << k), u + (1 << k) + 1,
                                     u + 3 * (1 << k), 2047};
      for (int64_t v : values) {
        if (v < 0) continue;
        EXPECT_EQ(uegk_round_trip(u, k, v), v) << "u " << u << " k " << k;
        EXPECT_EQ(uegk_round_trip(u, k, -v), -v) << "u " << u << " k " << k;
      }
    }
}

TEST(Binarization, UegkBinCountsFollowTheDefinition) {
  uint64_t bins = 0;
  // Below the cut-off: magnitude ones, a zero, a sign.
  uegk_round_trip(4, 0, 3, &bins);
  EXPECT_EQ(bins, 3u + 1 + 1);
  uegk_round_trip(4, 0, 0, &bins);
  EXPECT_EQ(bins, 1u);  // one zero bin, no sign
  // At the cut-off with k = 0: four ones, EG0 of 0 is "0", a sign.
  uegk_round_trip(4, 0, 4, &bins);
  EXPECT_EQ(bins, 4u + 1 + 1);
  // EG2 of 5: 5 >= 4 -> "1", 1 < 8 -> "0", then three bits of 1 -> "001".
  uegk_round_trip(0, 2, 5, &bins);
  EXPECT_EQ(bins, 1u + 1 + 3 + 1);
}

TEST(Binarization, OverlongExpGolombPrefixIsAnError) {
  // All-ones bypass bins never end the Exp-Golomb prefix.
  enc::BitWriter writer;
  enc::CabacEncoder encoder(&writer);
  for (int i = 0; i < 40; ++i) encoder.encode_bypass(1);
  encoder.encode_terminate(1);
  while (!writer.byte_aligned()) writer.write_bit(0);
  dec::BitReader reader(writer.bytes().data(), writer.bytes().size());
  dec::CabacDecoder decoder;
  ASSERT_TRUE(decoder.init(&reader));
  int64_t value = 0;
  EXPECT_FALSE(dec::decode_uegk(decoder, nullptr, 0, 0, &value));
}

TEST(Binarization, CellModeRoundTrips) {
  for (int mode = 0; mode < 3; ++mode) {
    ContextState enc_ctx[2] = {}, dec_ctx[2] = {};
    enc::BitWriter writer;
    enc::CabacEncoder encoder(&writer);
    enc::encode_cell_mode_bins(encoder, enc_ctx, nullptr, mode);
    EXPECT_EQ(encoder.bin_count(), mode == 0 ? 1u : 2u);
    encoder.encode_terminate(1);
    while (!writer.byte_aligned()) writer.write_bit(0);
    dec::BitReader reader(writer.bytes().data(), writer.bytes().size());
    dec::CabacDecoder decoder;
    ASSERT_TRUE(decoder.init(&reader));
    EXPECT_EQ(dec::decode_cell_mode_bins(decoder, dec_ctx, nullptr), mode);
  }
}

}  // namespace
