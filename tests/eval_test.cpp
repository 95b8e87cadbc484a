// The evaluation tools: Bjøntegaard deltas on curves with known answers, the CTC parser on good
// and broken input (the coding tools too), the tool set in the CSV, the baselines' round trips
// and one tiny sweep on the bundled sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "baselines.h"
#include "bd_table.h"
#include "bjontegaard.h"
#include "connectivity_check.h"
#include "ctc_config.h"
#include "encoder.h"
#include "pchip.h"
#include "results_csv.h"
#include "results_page.h"
#include "svg_plot.h"
#include "sweep.h"

using namespace d3dmc;
using namespace d3dmc::eval;

namespace {

// A power law R = c * D^-slope, the shape of a real RD curve over log axes, sampled at the
// given distortions.
std::vector<RdPoint> power_law(double c, double slope, const std::vector<double>& distortions) {
  std::vector<RdPoint> out;
  for (double d : distortions) out.push_back({c * std::pow(d, -slope), d});
  return out;
}

// A curve that is not a straight line on log axes, so the interpolation matters.
std::vector<RdPoint> bent_curve(double rate_factor, double distortion_factor) {
  const std::vector<double> d = {1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2};
  std::vector<RdPoint> out;
  for (double x : d) {
    const double l = std::log10(x);
    out.push_back({rate_factor * std::pow(10.0, 0.15 * l * l - 0.2 * l), distortion_factor * x});
  }
  return out;
}

std::string ctc_error(const std::string& text) {
  try {
    parse_ctc(text, "test.ctc", "");
  } catch (const CtcError& e) {
    return e.what();
  }
  return "";
}

const char* kGoodCtc = R"(# a comment
[ctc]
title = tiny
fps = 25
anchor = base
bd_metrics = d_m D_A kg
data_root = /data

[sequence walk]
path = fox-walk      # relative to data_root
frames = 4

[sequence other]
path = /elsewhere/seq

[config base]
codec = d3dmc
mode = direct
knob = qbits
points = 6 8

[config search]
label = RDO search
codec = d3dmc
mode = rdo
position_bits = 12
knob = lambda
points = 1e-5 1e-4 1e-3

[config mo]
codec = meshopt
level = 6
knob = qbits
points = 10 12
)";

std::string sample_folder() { return std::string(D3DMC_SAMPLE_DIR) + "/fox-walk"; }

LoadedSequence sample_sequence(size_t frames) {
  CtcSequence s;
  s.name = "fox";
  s.path = sample_folder();
  s.max_frames = frames;
  return load_sequence(s, 30);
}

double max_vertex_error(const std::vector<meshio::Mesh>& frames, const BaselineDecoded& decoded) {
  double worst = 0;
  for (size_t n = 0; n < frames.size(); ++n)
    for (size_t v = 0; v < frames[n].positions.size(); ++v) {
      double sq = 0;
      for (int c = 0; c < 3; ++c) sq += std::pow(frames[n].positions[v][c] - decoded.frames[n][v][c], 2);
      worst = std::max(worst, std::sqrt(sq));
    }
  return worst;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// PCHIP

TEST(Pchip, ReproducesAStraightLineAndItsIntegral) {
  const Pchip p({0, 1, 3, 4}, {1, 3, 7, 9});  // y = 2x + 1
  for (double x : {0.0, 0.5, 1.7, 3.9}) EXPECT_NEAR(p(x), 2 * x + 1, 1e-12);
  EXPECT_NEAR(p.integral(0, 4), 20.0, 1e-12);
  EXPECT_NEAR(p.integral(0.5, 2.5), (2.5 * 2.5 + 2.5) - (0.25 + 0.5), 1e-12);
}

TEST(Pchip, KeepsMonotoneDataMonotoneAndIntegratesExactly) {
  const Pchip p({0, 1, 2, 3, 5}, {0, 0.1, 2, 2.05, 6});
  double previous = p(0);
  for (double x = 0; x <= 5; x += 0.01) {
    EXPECT_GE(p(x), previous - 1e-12) << x;
    previous = p(x);
  }
  // Simpson's rule on the interpolant itself: a cubic per interval, so exact up to rounding.
  auto simpson = [&](double a, double b) {
    const int n = 2000;
    const double h = (b - a) / n;
    double s = p(a) + p(b);
    for (int i = 1; i < n; ++i) s += p(a + i * h) * (i % 2 ? 4 : 2);
    return s * h / 3;
  };
  EXPECT_NEAR(p.integral(0, 5), simpson(0, 5), 1e-6);
  EXPECT_NEAR(p.integral(0.3, 4.2), simpson(0.3, 4.2), 1e-6);
  EXPECT_NEAR(p.integral(1.25, 1.75), simpson(1.25, 1.75), 1e-9);
}

TEST(Pchip, RejectsUnsortedOrTooFewPoints) {
  EXPECT_THROW(Pchip({0}, {1}), std::invalid_argument);
  EXPECT_THROW(Pchip({0, 2, 1}, {1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(Pchip({0, 1}, {1, NAN}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Bjøntegaard deltas

TEST(Bjontegaard, IdenticalCurvesGiveZero) {
  const std::vector<RdPoint> a = bent_curve(1, 1);
  const BdResult r = bd_rate(a, a), d = bd_distortion(a, a);
  ASSERT_TRUE(r.valid);
  ASSERT_TRUE(d.valid);
  EXPECT_NEAR(r.percent, 0.0, 1e-9);
  EXPECT_NEAR(d.percent, 0.0, 1e-9);
}

TEST(Bjontegaard, FourFifthsOfTheRateIsMinusTwentyPercent) {
  // The same distortions: the interpolants differ by exactly log10(0.8) everywhere.
  const BdResult same = bd_rate(bent_curve(1, 1), bent_curve(0.8, 1));
  ASSERT_TRUE(same.valid);
  EXPECT_NEAR(same.percent, -20.0, 1e-9);
  // Other distortions on a power law: PCHIP reproduces straight lines on log axes exactly.
  const BdResult other = bd_rate(power_law(2, 0.5, {1e-4, 1e-3, 1e-2, 1e-1}),
                                 power_law(1.6, 0.5, {2e-4, 7e-4, 5e-3, 3e-2, 2e-1}));
  ASSERT_TRUE(other.valid);
  EXPECT_NEAR(other.percent, -20.0, 1e-9);
  // And the other way round.
  EXPECT_NEAR(bd_rate(bent_curve(0.8, 1), bent_curve(1, 1)).percent, 25.0, 1e-9);
}

TEST(Bjontegaard, HalvedDistortionGivesMinusFiftyPercentBdDistortion) {
  const BdResult d = bd_distortion(bent_curve(1, 1), bent_curve(1, 0.5));
  ASSERT_TRUE(d.valid);
  EXPECT_NEAR(d.percent, -50.0, 1e-9);
  // On R = c / D, half the distortion at the same rate is half the rate at the same distortion.
  const std::vector<double> ds = {1e-3, 3e-3, 1e-2, 3e-2};
  std::vector<RdPoint> shifted = power_law(1, 1, ds);
  for (RdPoint& p : shifted) p.distortion *= 0.5;
  EXPECT_NEAR(bd_rate(power_law(1, 1, ds), shifted).percent, -50.0, 1e-9);
  EXPECT_NEAR(bd_distortion(power_law(1, 1, ds), shifted).percent, -50.0, 1e-9);
}

TEST(Bjontegaard, OnlyTheOverlapCounts) {
  // The test curve spans a decade of the anchor's three; 0.5x rate over it.
  const BdResult r = bd_rate(power_law(1, 1, {1e-4, 1e-3, 1e-2, 1e-1}), power_law(0.5, 1, {1e-3, 3e-3, 1e-2}));
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.percent, -50.0, 1e-9);
  EXPECT_NEAR(r.overlap_lo, -3.0, 1e-12);
  EXPECT_NEAR(r.overlap_hi, -2.0, 1e-12);
}

TEST(Bjontegaard, CurvesThatDoNotOverlapAreNotAvailable) {
  const std::vector<RdPoint> anchor = power_law(1, 1, {1e-3, 3e-3, 1e-2});
  const std::vector<RdPoint> test = power_law(1, 1, {1e-5, 3e-5, 1e-4});
  const BdResult r = bd_rate(anchor, test);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("do not overlap"), std::string::npos) << r.reason;
  EXPECT_EQ(format_percent(r), "n/a");
  // Touching at one point is no interval either.
  EXPECT_FALSE(bd_rate(anchor, power_law(1, 1, {1e-4, 1e-3})).valid);
  // Rates that do not overlap leave BD-distortion undefined too.
  EXPECT_FALSE(bd_distortion(power_law(1, 1, {1e-3, 1e-2}), power_law(1000, 1, {1e-3, 1e-2})).valid);
}

TEST(Bjontegaard, TooFewUsablePointsAreNotAvailable) {
  EXPECT_FALSE(bd_rate({{10, 1e-3}}, power_law(1, 1, {1e-3, 1e-2})).valid);
  // A zero distortion (lossless) cannot be on a log axis; one usable point is left.
  EXPECT_FALSE(bd_rate(power_law(1, 1, {1e-3, 1e-2}), {{5, 0}, {3, 1e-2}}).valid);
}

// ---------------------------------------------------------------------------------------------
// The CTC format

TEST(Ctc, ParsesAGoodFile) {
  const Ctc ctc = parse_ctc(kGoodCtc, "test.ctc", "");
  EXPECT_EQ(ctc.title, "tiny");
  EXPECT_EQ(ctc.fps, 25);
  EXPECT_EQ(ctc.anchor, "base");
  EXPECT_EQ(ctc.bd_metrics, (std::vector<std::string>{"d_m", "D_A", "kg"}));
  ASSERT_EQ(ctc.sequences.size(), 2u);
  EXPECT_EQ(ctc.sequences[0].path, "/data/fox-walk");
  EXPECT_EQ(ctc.sequences[0].max_frames, 4u);
  EXPECT_EQ(ctc.sequences[1].path, "/elsewhere/seq");
  EXPECT_EQ(ctc.sequences[1].max_frames, 0u);
  ASSERT_EQ(ctc.configs.size(), 3u);
  const CtcConfig& search = ctc.configs[1];
  EXPECT_EQ(search.label, "RDO search");
  EXPECT_EQ(search.codec, Codec::d3dmc);
  EXPECT_EQ(search.mode, "rdo");
  EXPECT_EQ(search.knob, "lambda");
  EXPECT_EQ(search.point_values, (std::vector<double>{1e-5, 1e-4, 1e-3}));
  EXPECT_EQ(search.point_name(1), "lambda=1e-4");
  EXPECT_EQ(search.param("position_bits", 14), 12);
  EXPECT_EQ(ctc.configs[0].label, "base");
  EXPECT_EQ(ctc.configs[2].codec, Codec::meshopt);
  EXPECT_EQ(ctc.configs[2].param("level", 9), 6);
  EXPECT_EQ(ctc.job_count(), 2u * (2 + 3 + 2));
  Ctc moved = ctc;
  set_data_root(&moved, "/mnt");
  EXPECT_EQ(moved.sequences[0].path, "/mnt/fox-walk");
  EXPECT_EQ(moved.sequences[1].path, "/elsewhere/seq");
}

TEST(Ctc, ErrorsNameTheLine) {
  const std::string good = kGoodCtc;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {with("level = 6", "lvl = 6"), "test.ctc:32: unknown key 'lvl' in [config mo]"},
      {with("fps = 25", "fps 25"), "test.ctc:4: expected 'key = value'"},
      {with("frames = 4", "frames = four"), "test.ctc:11: 'frames' must be a number"},
      {with("frames = 4", "frames = 2.5"), "test.ctc:11: 'frames' must be a whole number"},
      {with("codec = meshopt", "codec = mpeg"), "test.ctc:31: unknown codec 'mpeg'"},
      {with("points = 10 12", "points = 10 20"), "test.ctc:34: 'qbits' must be in [1, 16], not 20"},
      {with("points = 10 12", "points = 10 10"), "test.ctc:34: the point 10 is given twice"},
      {with("mode = direct", "mode = turbo"), "test.ctc:18: unknown d3dmc mode 'turbo'"},
      {with("knob = qbits\npoints = 6 8", "knob = lambda\npoints = 6 8"), "test.ctc:19: lambda is a knob of the rdo modes only"},
      {with("level = 6\nknob = qbits", "level = 6\nknob = speed"), "test.ctc:33: codec meshopt has no knob 'speed'"},
      {with("anchor = base", "anchor = nothing"), "test.ctc:5: the anchor 'nothing' is not a configuration"},
      {with("bd_metrics = d_m D_A kg", "bd_metrics = d_m psnr"), "test.ctc:6: unknown BD metric 'psnr'"},
      {with("[sequence other]", "[sequnce other]"), "test.ctc:13: expected [ctc], [sequence NAME] or [config NAME]"},
      {with("[sequence other]", "[sequence other"), "test.ctc:13: a section header must end with ']'"},
      {with("[config mo]", "[config base]"), "test.ctc:30: configuration 'base' is defined twice"},
      {with("path = /elsewhere/seq", "where = /elsewhere/seq"), "test.ctc:14: unknown key 'where'"},
      {with("frames = 4\n", "frames = 4\nframes = 5\n"), "test.ctc:12: 'frames' is given twice"},
      {with("[config mo]\ncodec = meshopt\nlevel = 6\nknob = qbits\npoints = 10 12\n", "[config mo]\ncodec = meshopt\nknob = qbits\n"),
       "test.ctc:30: [config mo] needs 'points = ...'"},
      {"fps = 30\n", "test.ctc:1: 'fps' comes before any [section]"},
      {"[ctc]\nanchor = a\n", "test.ctc: no [sequence NAME] section"},
  };
  for (const Case& c : cases) {
    const std::string message = ctc_error(c.text);
    EXPECT_EQ(message.rfind(c.expected, 0), 0u) << "expected: " << c.expected << "\n     got: " << message;
  }
}

TEST(Ctc, TheBundledConditionsParse) {
  const Ctc ctc = read_ctc(std::string(D3DMC_SOURCE_DIR) + "/eval/ctc/main.ctc");
  EXPECT_EQ(ctc.anchor, "direct");
  EXPECT_EQ(ctc.sequences.size(), 3u);
  EXPECT_EQ(ctc.configs.size(), 10u);  // five paper coders, the coder with every tool, four baselines
  for (const CtcConfig& c : ctc.configs) EXPECT_GE(c.point_values.size(), 4u) << c.name;
}

// ---------------------------------------------------------------------------------------------
// Baselines

TEST(Baselines, EveryBaselineDecodesToTheInputWithinItsQuantization) {
  const LoadedSequence s = sample_sequence(3);
  double extent = 0;
  for (int c = 0; c < 3; ++c) {
    double lo = 1e300, hi = -1e300;
    for (const meshio::Mesh& f : s.frames)
      for (const auto& x : f.positions) {
        lo = std::min(lo, x[c]);
        hi = std::max(hi, x[c]);
      }
    extent = std::max(extent, hi - lo);
  }
  const int qbits = 12;
  // One lattice step of the whole sequence's box bounds every quantization here (Draco's boxes
  // are per frame or per track, so smaller); float32 adds a little.
  const double bound = extent / double((1 << qbits) - 1) * std::sqrt(3.0) / 2 * 1.01 + 1e-5 * extent;
  const std::vector<std::pair<std::string, BaselineDecoded>> decoded = {
      {"draco-static", decode_draco_static(encode_draco_static(s.frames, qbits, 5))},
      {"draco-keyframe", decode_draco_keyframe(encode_draco_keyframe(s.frames, qbits, 5, 85, 30))},
      {"meshopt", decode_meshopt(encode_meshopt(s.frames, qbits, 9))},
      {"zlib", decode_zlib_delta(encode_zlib_delta(s.frames, qbits, 9))},
  };
  for (const auto& [name, d] : decoded) {
    SCOPED_TRACE(name);
    ASSERT_EQ(d.frames.size(), s.frames.size());
    EXPECT_TRUE(same_triangles(d.faces, s.frames[0].faces));
    const double error = max_vertex_error(s.frames, d);
    EXPECT_GT(error, 0);
    EXPECT_LE(error, bound);
  }
}

TEST(Baselines, ACorruptStreamIsRejected) {
  const LoadedSequence s = sample_sequence(2);
  std::vector<uint8_t> stream = encode_meshopt(s.frames, 10, 9);
  stream.resize(stream.size() / 2);
  EXPECT_THROW(decode_meshopt(stream), BaselineError);
  std::vector<uint8_t> draco = encode_draco_static(s.frames, 10, 5);
  draco.resize(draco.size() - 7);
  EXPECT_THROW(decode_draco_static(draco), BaselineError);
}

TEST(Baselines, TrianglesCompareWhateverTheOrderAndFirstCorner) {
  const std::vector<Face> a = {{0, 1, 2}, {2, 1, 3}};
  EXPECT_TRUE(same_triangles(a, {{1, 3, 2}, {2, 0, 1}}));
  EXPECT_FALSE(same_triangles(a, {{0, 2, 1}, {2, 1, 3}}));  // one face flipped
  EXPECT_FALSE(same_triangles(a, {{0, 1, 2}}));
}

// ---------------------------------------------------------------------------------------------
// A tiny sweep on the bundled sample

TEST(Sweep, ATinySweepWritesSaneRows) {
  const std::string text = "[ctc]\nanchor = rdo\n"
                           "[sequence fox]\npath = " + sample_folder() + "\nframes = 4\n"
                           "[config rdo]\ncodec = d3dmc\nmode = rdo\nknob = lambda\npoints = 1e-5 1e-3\n"
                           "[config meshopt]\ncodec = meshopt\nknob = qbits\npoints = 12 8\n";
  const Ctc ctc = parse_ctc(text, "tiny.ctc", "");
  SweepOptions options;
  options.threads = 2;
  const std::vector<PointResult> rows = run_sweep(ctc, load_sequences(ctc, options), options);
  ASSERT_EQ(rows.size(), 4u);
  // CTC order, whatever order the threads finished in.
  EXPECT_EQ(rows[0].config + " " + rows[0].point, "rdo lambda=1e-5");
  EXPECT_EQ(rows[1].config + " " + rows[1].point, "rdo lambda=1e-3");
  EXPECT_EQ(rows[2].config + " " + rows[2].point, "meshopt qbits=12");
  EXPECT_EQ(rows[3].config + " " + rows[3].point, "meshopt qbits=8");
  for (const PointResult& r : rows) {
    SCOPED_TRACE(r.config + " " + r.point);
    EXPECT_EQ(r.sequence, "fox");
    EXPECT_EQ(r.frames, 4u);
    EXPECT_EQ(r.vertices, 290u);
    EXPECT_GT(r.bytes, 100u);
    EXPECT_NEAR(r.bpvf, 8.0 * double(r.bytes) / (4 * 290), 1e-9);
    EXPECT_NEAR(r.kbps, 8.0 * double(r.bytes) / 1000 / (4 / 30.0), 1e-9);
    EXPECT_GT(r.bpvf, 1);
    EXPECT_LT(r.bpvf, 200);  // the first mesh dominates four frames
    EXPECT_GT(r.d_m, 0);
    EXPECT_LT(r.d_m, 5);  // the fox is about 150 units long
    EXPECT_GT(r.d_a, 0);
    EXPECT_LT(r.d_a, 0.01);
    EXPECT_GE(r.hausdorff, 0);
    EXPECT_GT(r.kg, 0);
    EXPECT_GT(r.rmse, 0);
    EXPECT_GE(r.encode_s, 0);
    EXPECT_GE(r.decode_s, 0);
  }
  // The coarser point costs less and errs more.
  EXPECT_LT(rows[1].bytes, rows[0].bytes);
  EXPECT_GT(rows[1].d_m, rows[0].d_m);
  EXPECT_LT(rows[3].bytes, rows[2].bytes);
  EXPECT_GT(rows[3].d_m, rows[2].d_m);

  std::stringstream csv;
  write_results_csv(csv, rows);
  const std::vector<PointResult> back = read_results_csv(csv, "memory");
  ASSERT_EQ(back.size(), rows.size());
  EXPECT_EQ(back[2].bytes, rows[2].bytes);
  EXPECT_NEAR(back[2].d_m, rows[2].d_m, 1e-8 * rows[2].d_m);
  const std::vector<BdEntry> table = compute_bd_table(ctc, back);
  EXPECT_EQ(table.size(), 2u);  // meshopt against rdo, for D_A and d_m
}

TEST(Sweep, AMissingSequenceFailsNamingIt) {
  const Ctc ctc = parse_ctc("[ctc]\nanchor = a\n[sequence gone]\npath = /no/such/folder\n"
                            "[config a]\ncodec = zlib\nknob = qbits\npoints = 8\n",
                            "gone.ctc", "");
  try {
    load_sequences(ctc, SweepOptions());
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/folder"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// The CTC's tools parameter and the CSV's tools column

TEST(CtcTools, AreParsedAndCheckedWithTheLine) {
  const std::string base = "[ctc]\nanchor = a\n[sequence s]\npath = s\n[config a]\ncodec = d3dmc\nmode = rdo\n";
  const Ctc ctc = parse_ctc(base + "tools = all,-temporal\nknob = lambda\npoints = 1e-4\n"
                                   "[config b]\ncodec = d3dmc\nmode = direct\nknob = qbits\npoints = 8\n",
                            "test.ctc", "");
  EXPECT_EQ(ctc.configs[0].tools, "all,-temporal");
  EXPECT_EQ(ctc.configs[1].tools, "");  // the encoder's default
  EXPECT_EQ(ctc_error(base + "tools = all,-bogus\nknob = lambda\npoints = 1e-4\n"),
            "test.ctc:8: 'tools = all,-bogus': unknown coding tool 'bogus' (paper, all, " +
                [] {
                  std::string names;
                  for (const enc::ToolInfo& t : enc::coding_tool_table()) names += (names.empty() ? "" : ", ") + std::string(t.name);
                  return names;
                }() + ")");
  EXPECT_EQ(ctc_error(base + "tools = spatial,all\nknob = lambda\npoints = 1e-4\n").rfind("test.ctc:8: 'tools = spatial,all': ", 0), 0u);
  EXPECT_EQ(ctc_error("[ctc]\nanchor = z\n[sequence s]\npath = s\n[config z]\ncodec = zlib\ntools = all\nknob = qbits\npoints = 8\n"),
            "test.ctc:7: unknown key 'tools' in [config z]");
}

TEST(CtcTools, ThePointRunsThemAndTheCsvRecordsThem) {
  CtcSequence s;
  s.name = "fox";
  s.path = sample_folder();
  s.max_frames = 3;
  const LoadedSequence sequence = load_sequence(s, 30);
  const Ctc ctc = parse_ctc("[ctc]\nanchor = all\n[sequence fox]\npath = x\n"
                            "[config all]\ncodec = d3dmc\nmode = rdo\ntools = all\nknob = lambda\npoints = 1e-4\n"
                            "[config paper]\ncodec = d3dmc\nmode = rdo\ntools = paper\nknob = lambda\npoints = 1e-4\n"
                            "[config zlib]\ncodec = zlib\nknob = qbits\npoints = 10\n",
                            "t.ctc", "");
  std::vector<PointResult> rows;
  for (const CtcConfig& c : ctc.configs) rows.push_back(run_point(sequence, c, 0, 30));
  EXPECT_EQ(rows[0].tools, "all");
  EXPECT_EQ(rows[1].tools, "paper");
  EXPECT_EQ(rows[2].tools, "");
  // The tool flags are in the stream's header, so the streams differ.
  EXPECT_NE(rows[0].bytes, 0u);

  std::stringstream csv;
  write_results_csv(csv, rows);
  EXPECT_EQ(csv.str().rfind("sequence,config,tools,point,", 0), 0u);
  const std::vector<PointResult> back = read_results_csv(csv, "memory");
  ASSERT_EQ(back.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].tools, rows[i].tools);
    EXPECT_EQ(back[i].point, rows[i].point);
    EXPECT_EQ(back[i].bytes, rows[i].bytes);
  }
  // A tool list with commas (all but one tool, as the proposal runs it) is one quoted field.
  rows[0].tools = "spatial,temporal,order-map";
  rows[1].config = "say \"x\", then y";
  std::stringstream quoted;
  write_results_csv(quoted, rows);
  EXPECT_NE(quoted.str().find(",\"spatial,temporal,order-map\","), std::string::npos) << quoted.str();
  const std::vector<PointResult> unquoted = read_results_csv(quoted, "memory");
  ASSERT_EQ(unquoted.size(), 3u);
  EXPECT_EQ(unquoted[0].tools, "spatial,temporal,order-map");
  EXPECT_EQ(unquoted[1].config, "say \"x\", then y");
  EXPECT_EQ(unquoted[0].bytes, rows[0].bytes);
  EXPECT_EQ(split_commas("a,,\"b,c\","), (std::vector<std::string>{"a", "", "b,c", ""}));
  // A CSV from before the tools column still reads.
  std::istringstream old("sequence,config,point,frames,vertices,bytes,bpvf,kbps,d_m,D_A,hausdorff,kg,rmse,encode_s,decode_s\n"
                         "fox,rdo,lambda=1e-4,3,290,500,4.6,1.2,0.1,1e-4,0.2,0.3,0.1,0.01,0.002\n");
  const std::vector<PointResult> legacy = read_results_csv(old, "old.csv");
  ASSERT_EQ(legacy.size(), 1u);
  EXPECT_EQ(legacy[0].tools, "");
  EXPECT_EQ(legacy[0].point, "lambda=1e-4");
  EXPECT_EQ(legacy[0].bytes, 500u);
  EXPECT_DOUBLE_EQ(legacy[0].decode_s, 0.002);
}

// ---------------------------------------------------------------------------------------------
// Plots

TEST(SvgPlot, DrawsEverySeriesWithLegendAndTicks) {
  PlotSpec spec;
  spec.title = "a <title> & more";
  spec.x = {"rate", true};
  spec.y = {"error", true};
  const std::string svg = render_svg_plot(spec, {{"one", {{1, 1e-2}, {4, 1e-3}}, false},
                                                 {"two", {{2, 2e-2}, {8, 2e-3}, {-1, 1}}, true}});
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("a &lt;title&gt; &amp; more"), std::string::npos);
  EXPECT_NE(svg.find(">one</text>"), std::string::npos);
  EXPECT_NE(svg.find(">two</text>"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  size_t polylines = 0;
  for (size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++polylines;
  EXPECT_EQ(polylines, 2u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

TEST(SvgPlot, TicksFollowTheAxisKind) {
  EXPECT_EQ(axis_ticks(5e-5, 2e-1, true), (std::vector<double>{1e-4, 1e-3, 1e-2, 1e-1}));
  // One decade only: 1-2-5 steps.
  EXPECT_EQ(axis_ticks(3, 40, true), (std::vector<double>{5, 10, 20}));
  EXPECT_EQ(axis_ticks(0, 30, false), (std::vector<double>{0, 5, 10, 15, 20, 25, 30}));
}

// The results page says what its own run had: the coders, baselines and sequences of its CTC,
// and no machine or wall time it was not given.
TEST(ResultsPage, DescribesItsOwnRunOnly) {
  const Ctc ctc = parse_ctc("[ctc]\nanchor = direct\n[sequence fox]\npath = x\n"
                            "[config direct]\ncodec = d3dmc\nmode = direct\nknob = qbits\npoints = 8\n"
                            "[config zlib]\ncodec = zlib\nknob = qbits\npoints = 10\n",
                            "mine.ctc", "");
  PageInfo info;
  info.command = "make-page";
  info.ctc_path = "mine.ctc";
  const std::string page = render_results_page(ctc, {}, {}, {}, info);
  EXPECT_NE(page.find("1 d3dmc coder and 1 baseline on 1 sequence (fox)"), std::string::npos) << page;
  EXPECT_EQ(page.find("five"), std::string::npos);
  EXPECT_EQ(page.find("Machine"), std::string::npos);
  EXPECT_EQ(page.find("Wall time"), std::string::npos);

  info.machine = "2 cores";
  info.wall_seconds = 75;
  const std::string timed = render_results_page(ctc, {}, {}, {}, info);
  EXPECT_NE(timed.find("- Machine: 2 cores."), std::string::npos);
  EXPECT_NE(timed.find("- Wall time: "), std::string::npos);
}
