// The arithmetic decoder alone, for the benchmarks: the bins/s it reaches on bins the encoder
// engine wrote, with no binarization, parsing or reconstruction around it, the bound that a
// stream's bins/s is to be read against.
#pragma once

#include <time.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "bit_writer.h"
#include "cabac_decoder.h"
#include "cabac_encoder.h"

namespace d3dmc::bench {

// The CPU time of this thread: what another process on the same core takes is not counted.
inline double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Bins of each kind as the encoder engine wrote them.
struct EngineBins {
  std::vector<uint8_t> decisions, bypass;  // the CABAC data of each
  uint64_t count = 0;
};

inline EngineBins engine_bins(uint64_t count) {
  EngineBins out;
  out.count = count;
  uint64_t state = 0x9E3779B97F4A7C15u;  // xorshift: the same bins every run
  auto next = [&state] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  };
  {
    enc::BitWriter writer;
    enc::CabacEncoder cabac(&writer);
    ContextState contexts[4] = {};
    for (uint64_t i = 0; i < count; ++i) cabac.encode_decision(contexts[i & 3], next() % 10 == 0 ? 1 : 0);
    cabac.encode_terminate(1);
    while (!writer.byte_aligned()) writer.write_bit(0);
    out.decisions = writer.bytes();
  }
  {
    enc::BitWriter writer;
    enc::CabacEncoder cabac(&writer);
    for (uint64_t i = 0; i < count; ++i) cabac.encode_bypass(int(next() & 1));
    cabac.encode_terminate(1);
    while (!writer.byte_aligned()) writer.write_bit(0);
    out.bypass = writer.bytes();
  }
  return out;
}

// Seconds of CPU time for kind 0: the decisions, 1: the bypass bins one at a time, 2: 8 at a time;
// *sum receives the bins' sum (so that the decoding is not optimized away).
inline double engine_seconds(const EngineBins& bins, int kind, uint64_t* sum) {
  const std::vector<uint8_t>& data = kind == 0 ? bins.decisions : bins.bypass;
  dec::BitReader reader(data.data(), data.size());
  dec::CabacDecoder cabac;
  if (!cabac.init(&reader)) throw std::runtime_error("engine bins: CABAC initialization failed");
  ContextState contexts[4] = {};
  uint64_t total = 0;
  const double start = thread_seconds();
  if (kind == 0) {
    for (uint64_t i = 0; i < bins.count; ++i) total += uint64_t(cabac.decision(contexts[i & 3]));
  } else if (kind == 1) {
    for (uint64_t i = 0; i < bins.count; ++i) total += uint64_t(cabac.bypass());
  } else {
    for (uint64_t i = 0; i < bins.count; i += 8) total += cabac.bypass_bins(8);
  }
  const double seconds = thread_seconds() - start;
  if (cabac.decode_terminate() != 1) throw std::runtime_error("engine bins: decoded past their end");
  *sum = total;
  return seconds;
}

// Prints the three rates, each the median of `repeats` runs over 2^23 bins.
inline void print_engine_rates(int repeats) {
  const EngineBins bins = engine_bins(uint64_t{1} << 23);
  const char* const names[] = {"decisions (10 % LPS)", "bypass, one at a time", "bypass, 8 at a time"};
  std::printf("arithmetic decoder alone, %llu bins each:\n", static_cast<unsigned long long>(bins.count));
  for (int kind = 0; kind < 3; ++kind) {
    std::vector<double> times;
    uint64_t sum = 0;
    for (int r = 0; r < repeats; ++r) times.push_back(engine_seconds(bins, kind, &sum));
    std::sort(times.begin(), times.end());
    const double t = times[times.size() / 2];
    std::printf("  %-24s %12.4e bins/s  (bins' sum %llu)\n", names[kind], double(bins.count) / t,
                static_cast<unsigned long long>(sum));
  }
}

}  // namespace d3dmc::bench
