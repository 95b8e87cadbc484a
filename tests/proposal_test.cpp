// The proposal workflow: the FAMC anchor reader and its lower envelope, the KG-axis BD-rate
// against hand-made curves with known answers, the configurations made from the tool table, and
// the tables on synthetic results. The CTC's tools parameter is tested in eval_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bjontegaard.h"
#include "ctc_config.h"
#include "encoder.h"
#include "famc_anchors.h"
#include "point_runner.h"
#include "proposal.h"
#include "proposal_page.h"
#include "results_csv.h"

using namespace d3dmc;
using namespace d3dmc::eval;

namespace {

// Two FAMC transforms with power-law curves, bpvf = c * KG^-s: "famc-ld" is cheaper below the
// crossing, "famc-dct" above it.
double ld_rate(double kg) { return 10 * std::pow(kg, -0.5); }
double dct_rate(double kg) { return 5 * std::pow(kg, -0.8); }
const double kCrossing = std::pow(0.5, 1 / 0.3);  // 10 kg^-0.5 = 5 kg^-0.8

std::vector<FamcPoint> famc_points(const std::string& codec, double (*rate)(double), const std::vector<double>& kgs,
                                   size_t frames = 10) {
  std::vector<FamcPoint> out;
  int q = 16;
  for (double kg : kgs) {
    FamcPoint p;
    p.codec = codec;
    p.qcoord = q--;
    p.frames = frames;
    p.vertices = 100;
    p.bpvf = rate(kg);
    p.bytes = uint64_t(p.bpvf * 1000 / 8);
    p.kg = kg;
    p.d_m = kg / 100;
    out.push_back(p);
  }
  return out;
}

std::vector<FamcPoint> two_transforms() {
  std::vector<FamcPoint> points = famc_points("famc-ld", ld_rate, {0.01, 0.03, 0.07, 0.2, 0.5});
  const std::vector<FamcPoint> dct = famc_points("famc-dct", dct_rate, {0.02, 0.05, 0.15, 0.4, 1.0});
  points.insert(points.end(), dct.begin(), dct.end());
  return points;
}

const std::string kConditions =
    "[ctc]\nanchor = rdo\nbd_metrics = kg D_A\nfamc_root = anchors\n"
    "[sequence a]\npath = a\n[sequence b]\npath = b\n[sequence c]\npath = c\n"
    "[config rdo]\ncodec = d3dmc\nmode = rdo\nknob = lambda\npoints = 1e-5 1e-4\n";

bool tool_on(const CtcConfig& c, const enc::ToolInfo& tool) {
  enc::CodingTools tools;
  std::string error;
  EXPECT_TRUE(enc::parse_tools(c.tools, &tools, &error)) << c.name << ": " << error;
  return tools.*tool.flag;
}

// Per tool: how it scales the rate and the encode and decode times when it is on.
double rate_factor(size_t tool) { return 0.9 - 0.05 * double(tool); }
double time_factor(size_t tool) { return 1.2 + 0.1 * double(tool); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// The FAMC anchors

TEST(FamcAnchors, ReadsTheRows) {
  std::istringstream in("codec,qcoord,frames,vertices,bytes,bpvf,kg,d_m\r\n"
                        "famc-dct,4,198,366,37657,4.1571,8.76129,1.13779\n"
                        "famc-ld,5,198,366,31970,3.5293,6.46579,0.839624\n");
  const std::vector<FamcPoint> points = read_famc_csv(in, "famc-x.csv");
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].codec, "famc-dct");
  EXPECT_EQ(points[0].qcoord, 4);
  EXPECT_EQ(points[0].frames, 198u);
  EXPECT_EQ(points[0].vertices, 366u);
  EXPECT_EQ(points[0].bytes, 37657u);
  EXPECT_DOUBLE_EQ(points[1].bpvf, 3.5293);
  EXPECT_DOUBLE_EQ(points[1].kg, 6.46579);
  EXPECT_DOUBLE_EQ(points[1].d_m, 0.839624);
  EXPECT_EQ(famc_csv_path("root", "fox-walk"), "root/famc-fox-walk.csv");
}

TEST(FamcAnchors, ErrorsNameTheLine) {
  const std::string header = "codec,qcoord,frames,vertices,bytes,bpvf,kg,d_m\n";
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {"codec,qcoord,frames\n", "f.csv:1: the header is not"},
      {header + "famc-ld,4,10,5,100,1.0,0.5\n", "f.csv:2: expected 8 fields"},
      {header + "famc-ld,4,10,5,100,1.0,0.5,0.1\nfamc-ld,5,10,5,100,one,0.5,0.1\n", "f.csv:3: 'one' in column bpvf"},
      {header + "famc-ld,4,10,5,100,1.0,0.5,0.1\nfamc-dct,5,11,5,100,1.0,0.5,0.1\n", "f.csv:3: the frame and vertex"},
      {header, "f.csv:1: no points"},
  };
  for (const Case& c : cases) {
    std::istringstream in(c.text);
    try {
      read_famc_csv(in, "f.csv");
      ADD_FAILURE() << "no error for " << c.text;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(c.expected, 0), 0u) << "expected: " << c.expected << "\n     got: " << e.what();
    }
  }
}

TEST(FamcEnvelope, TakesTheLeastRateOfTheTransformsAndAddsTheirCrossing) {
  const FamcEnvelope envelope(two_transforms());
  EXPECT_EQ(envelope.codecs(), (std::vector<std::string>{"famc-ld", "famc-dct"}));
  EXPECT_EQ(envelope.frames(), 10u);
  // Below the crossing LD is cheaper, above it DCT; outside a transform's KG range only the other counts.
  EXPECT_EQ(envelope.at(0.03).codec, "famc-ld");
  EXPECT_NEAR(envelope.at(0.03).bpvf, ld_rate(0.03), 1e-9);
  EXPECT_EQ(envelope.at(0.4).codec, "famc-dct");
  EXPECT_NEAR(envelope.at(0.4).bpvf, dct_rate(0.4), 1e-9);
  EXPECT_EQ(envelope.at(0.012).codec, "famc-ld");  // below DCT's smallest KG
  EXPECT_EQ(envelope.at(0.8).codec, "famc-dct");   // above LD's largest
  EXPECT_FALSE(std::isfinite(envelope.at(0.005).bpvf));
  EXPECT_FALSE(std::isfinite(envelope.at(2.0).bpvf));

  // The curve: the ten KGs of both transforms and the crossing, each at the least rate.
  const std::vector<RdPoint>& curve = envelope.curve();
  ASSERT_EQ(curve.size(), 11u);
  ASSERT_EQ(envelope.curve_codecs().size(), curve.size());
  int crossings = 0;
  for (size_t i = 0; i < curve.size(); ++i) {
    const double kg = curve[i].distortion;
    if (i > 0) {
      EXPECT_GT(kg, curve[i - 1].distortion);
    }
    const double least = std::min(kg <= 0.5 ? ld_rate(kg) : INFINITY, kg >= 0.02 ? dct_rate(kg) : INFINITY);
    EXPECT_NEAR(curve[i].rate, least, 1e-9 * least) << "KG " << kg;
    EXPECT_EQ(envelope.curve_codecs()[i], kg < kCrossing ? "famc-ld" : "famc-dct") << "KG " << kg;
    if (std::abs(kg / kCrossing - 1) < 1e-9) ++crossings;
  }
  EXPECT_EQ(crossings, 1);
}

TEST(FamcEnvelope, KgAxisBdRateOfFourFifthsOfTheEnvelopeIsMinusTwentyPercent) {
  const FamcEnvelope envelope(two_transforms());
  // A curve at 0.8 times the least FAMC rate, at the envelope's KGs worked out by hand: both
  // transforms' KGs and the crossing.
  std::vector<RdPoint> test;
  for (double kg : {0.01, 0.02, 0.03, 0.05, 0.07, kCrossing, 0.15, 0.2, 0.4, 0.5, 1.0})
    test.push_back({0.8 * std::min(kg <= 0.5 ? ld_rate(kg) : INFINITY, kg >= 0.02 ? dct_rate(kg) : INFINITY), kg});
  const BdResult r = bd_rate(envelope.curve(), test);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_NEAR(r.percent, -20.0, 1e-9);
  EXPECT_NEAR(r.overlap_lo, std::log10(0.01), 1e-12);
  EXPECT_NEAR(r.overlap_hi, std::log10(1.0), 1e-12);

  // Where one transform is the cheapest everywhere, the envelope is that transform: a power law
  // at other KGs gives the exact answer over the overlap only.
  std::vector<FamcPoint> dominated = famc_points("famc-ld", ld_rate, {0.01, 0.03, 0.1, 0.3, 1.0});
  for (const FamcPoint& p : famc_points("famc-lifting", [](double kg) { return 1.5 * ld_rate(kg); }, {0.02, 0.2, 0.9}))
    dominated.push_back(p);
  const FamcEnvelope ld(dominated);
  EXPECT_EQ(ld.curve().size(), 8u);
  for (const std::string& codec : ld.curve_codecs()) EXPECT_EQ(codec, "famc-ld");
  std::vector<RdPoint> half;
  for (double kg : {0.05, 0.08, 0.25, 0.6}) half.push_back({0.5 * ld_rate(kg), kg});
  const BdResult h = bd_rate(ld.curve(), half);
  ASSERT_TRUE(h.valid) << h.reason;
  EXPECT_NEAR(h.percent, -50.0, 1e-9);
  EXPECT_NEAR(std::pow(10.0, h.overlap_lo), 0.05, 1e-12);
  EXPECT_NEAR(std::pow(10.0, h.overlap_hi), 0.6, 1e-12);
  EXPECT_NEAR(rate_at_distortion(half, 0.1), 0.5 * ld_rate(0.1), 1e-9);
  EXPECT_TRUE(std::isnan(rate_at_distortion(half, 0.01)));  // outside the curve
}

// ---------------------------------------------------------------------------------------------
// The proposal's configurations and tables

TEST(Proposal, OneConfigurationPerToolSetOfTheToolTable) {
  const Ctc proposal = proposal_ctc(parse_ctc(kConditions, "p.ctc", ""));
  EXPECT_EQ(proposal.anchor, "all");
  EXPECT_EQ(proposal.famc_root, "anchors");
  ASSERT_GE(proposal.configs.size(), 2u);
  EXPECT_EQ(proposal.configs[0].name, "all");
  EXPECT_EQ(proposal.configs[1].name, "paper");
  for (const CtcConfig& c : proposal.configs) {
    EXPECT_EQ(c.mode, "rdo");
    EXPECT_EQ(c.point_text, (std::vector<std::string>{"1e-5", "1e-4"}));
  }
  // Every tool's two tests have their configurations, each tool set once.
  std::set<std::string> sets;
  for (const CtcConfig& c : proposal.configs) {
    std::string key;
    for (const enc::ToolInfo& t : enc::coding_tool_table()) key += tool_on(c, t) ? '1' : '0';
    EXPECT_TRUE(sets.insert(key).second) << c.name << " repeats a tool set";
  }
  // A tool not in all (residual prediction) is tested added to all instead.
  int not_in_all = 0;
  for (const enc::ToolInfo& t : enc::coding_tool_table()) {
    const std::string name = t.name;
    not_in_all += !t.in_all;
    for (const std::string& tools : {(t.in_all ? "all,-" : "all,") + name, "paper," + name}) {
      const CtcConfig* c = proposal.find_config(proposal_config_for(proposal, tools));
      ASSERT_NE(c, nullptr) << tools;
      for (const enc::ToolInfo& other : enc::coding_tool_table()) {
        const bool expected = tools[0] == 'a' ? (other.name == name ? !t.in_all : other.in_all) : other.name == name;
        EXPECT_EQ(tool_on(*c, other), expected) << tools << ": " << other.name;
      }
    }
  }
  EXPECT_GE(not_in_all, 1);
  EXPECT_EQ(proposal_config_for(proposal, "paper"), "paper");

  // The conditions hold one d3dmc configuration, which sets no tools.
  auto error = [](const std::string& text) {
    try {
      proposal_ctc(parse_ctc(text, "p.ctc", ""));
    } catch (const CtcError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(kConditions + "[config z]\ncodec = zlib\nknob = qbits\npoints = 8\n").find("exactly one d3dmc"),
            std::string::npos);
  std::string with_tools = kConditions;
  with_tools.replace(with_tools.find("mode = rdo"), 10, "mode = rdo\ntools = all");
  EXPECT_EQ(error(with_tools).rfind("p.ctc:11: [config rdo] sets 'tools'", 0), 0u) << error(with_tools);
}

TEST(Proposal, TablesOfSyntheticResultsHaveTheKnownAnswers) {
  const Ctc proposal = proposal_ctc(parse_ctc(kConditions, "p.ctc", ""));
  const std::vector<enc::ToolInfo>& table = enc::coding_tool_table();
  // Every configuration on every sequence: rate = 8 KG^-0.5 times the factors of its tools on,
  // D_A = KG / 1000, times = the time factors of its tools on. Sequence b has FAMC's frame count
  // wrong, sequence c no anchors.
  const std::vector<double> kgs = {0.02, 0.05, 0.1, 0.2, 0.5, 1.0};
  std::vector<PointResult> rows;
  for (const std::string sequence : {"a", "b", "c"})
    for (const CtcConfig& c : proposal.configs) {
      double rate = 1, time = 1;
      for (size_t t = 0; t < table.size(); ++t)
        if (tool_on(c, table[t])) {
          rate *= rate_factor(t);
          time *= time_factor(t);
        }
      for (size_t p = 0; p < kgs.size(); ++p) {
        PointResult r;
        r.sequence = sequence;
        r.config = c.name;
        r.tools = c.tools;
        r.point = "lambda=" + std::to_string(p);
        r.frames = sequence == std::string("b") ? 9 : 10;
        r.vertices = 100;
        r.kg = kgs[p];
        r.d_a = kgs[p] / 1000;
        r.bpvf = rate * 8 * std::pow(kgs[p], -0.5);
        r.encode_s = 2 * time;
        r.decode_s = 0.1 * time;
        rows.push_back(r);
      }
    }
  // FAMC: LD at twice all tools' rate, lifting at three times: all tools are at half of FAMC's best.
  double all_rate = 1;
  for (size_t t = 0; t < table.size(); ++t)
    if (table[t].in_all) all_rate *= rate_factor(t);
  FamcAnchors famc;
  for (const std::string sequence : {"a", "b"})
    for (const auto& [codec, factor] : std::vector<std::pair<std::string, double>>{{"famc-ld", 2.0}, {"famc-lifting", 3.0}})
      for (double kg : {0.01, 0.04, 0.1, 0.3, 0.6, 2.0}) {
        FamcPoint p;
        p.codec = codec;
        p.frames = 10;
        p.vertices = 100;
        p.kg = kg;
        p.bpvf = factor * all_rate * 8 * std::pow(kg, -0.5);
        famc[sequence].push_back(p);
      }

  const ProposalReport report = compute_proposal(proposal, rows, famc);
  EXPECT_EQ(report.sequences, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(report.metrics, (std::vector<std::string>{"kg", "D_A"}));
  ASSERT_EQ(report.tests.size(), 2 * table.size());
  for (size_t t = 0; t < table.size(); ++t)
    for (const bool on : {false, true}) {
      const ToolTest& test = report.tests[2 * t + (on ? 1 : 0)];
      SCOPED_TRACE(test.tool + (on ? " on" : " off"));
      EXPECT_EQ(test.tool, table[t].name);
      EXPECT_EQ(test.switched_on, on);
      // Off: all without the tool against all with it, whether or not all has it.
      EXPECT_EQ(test.reference, on ? "paper" : table[t].in_all ? "all" : "all-plus-" + std::string(table[t].name));
      EXPECT_EQ(test.test, on ? "paper-plus-" + std::string(table[t].name)
                              : table[t].in_all ? "all-minus-" + std::string(table[t].name) : "all");
      const double rate = on ? rate_factor(t) : 1 / rate_factor(t);
      const double time = on ? time_factor(t) : 1 / time_factor(t);
      ASSERT_EQ(test.sequences.size(), 3u);
      for (const ToolTestSequence& s : test.sequences) {
        ASSERT_EQ(s.bd_rate.size(), 2u);
        for (const BdResult& bd : s.bd_rate) {
          ASSERT_TRUE(bd.valid) << bd.reason;
          EXPECT_NEAR(bd.percent, (rate - 1) * 100, 1e-9);
        }
        EXPECT_NEAR(s.encode_ratio, time, 1e-12);
        EXPECT_NEAR(s.decode_ratio, time, 1e-12);
      }
    }

  ASSERT_EQ(report.famc.size(), 3u);
  const FamcComparison& a = report.famc[0];
  EXPECT_EQ(a.note, "");
  ASSERT_TRUE(a.bd_rate.valid) << a.bd_rate.reason;
  EXPECT_NEAR(a.bd_rate.percent, -50.0, 1e-9);
  for (size_t k = 0; k < famc_comparison_kgs().size(); ++k) {
    EXPECT_NEAR(a.d3dmc_bpvf[k] / a.famc_bpvf[k], 0.5, 1e-9);
    EXPECT_EQ(a.famc_codec[k], "famc-ld");
  }
  EXPECT_EQ(report.famc[1].note, "d3dmc coded 9 frames, FAMC 10: not comparable");
  EXPECT_FALSE(report.famc[1].bd_rate.valid);
  EXPECT_EQ(report.famc[2].note, "no FAMC anchors for this sequence");

  // The text and the page show the same figures.
  const std::string text = format_proposal_text(report);
  PageInfo info;
  info.command = "scripts/proposal.sh";
  info.ctc_path = "eval/ctc/tools.ctc";
  const std::string page = render_proposal_page(proposal, rows, report, info);
  char expected[64];
  std::snprintf(expected, sizeof expected, "%+.1f %%", (1 / rate_factor(0) - 1) * 100);
  for (const std::string& out : {text, page}) {
    EXPECT_NE(out.find(expected), std::string::npos) << out;
    EXPECT_NE(out.find(ratio_text(time_factor(0))), std::string::npos) << out;
    EXPECT_NE(out.find("-50.0 %"), std::string::npos) << out;
    EXPECT_NE(out.find("0.50 ("), std::string::npos) << out;
    EXPECT_NE(out.find(" LD)"), std::string::npos) << out;
    EXPECT_NE(out.find("not comparable"), std::string::npos) << out;
    for (const enc::ToolInfo& t : table) EXPECT_NE(out.find(t.name), std::string::npos) << out;
  }
  EXPECT_NE(page.find("| sequence | KG 0.05 | KG 0.1 | KG 0.2 | KG 0.5 |"), std::string::npos) << page;
  EXPECT_NE(page.find("<!-- Generated by scripts/proposal.sh from eval/ctc/tools.ctc"), std::string::npos);
}

TEST(Proposal, TheBundledConditionsParse) {
  const Ctc ctc = read_ctc(std::string(D3DMC_SOURCE_DIR) + "/eval/ctc/tools.ctc");
  const Ctc proposal = proposal_ctc(ctc);
  EXPECT_EQ(proposal.bd_metrics, (std::vector<std::string>{"kg", "D_A"}));
  ASSERT_EQ(proposal.sequences.size(), 3u);
  for (const CtcSequence& s : proposal.sequences) EXPECT_GT(s.max_frames, 0u) << s.name;
  EXPECT_NE(proposal.famc_root.find("anchors"), std::string::npos);
}
