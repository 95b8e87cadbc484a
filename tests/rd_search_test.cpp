// The encoder's shortcuts give what the long way gives, to the bit: the RD search that stops a
// cell's distortion sum once that cell cannot win against the search that sums every vertex
// (which the lambda grid needs), the inline rounding of the quantizer against std::llround, the
// open-loop residuals of every affine ridge at once against those of each ridge alone, and the
// affine fits' geometry set up once and shared (by the temporal candidates' estimates and by the
// predicted vertices' candidate codings) against each fit set up on its own, and the trilinear
// cells' errors four at a time in doubles against trilinear_motion's integers, and the trilinear
// fit's sums four at a time against the sums one element at a time.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "contexts.h"
#include "neighbourhood.h"
#include "octree_plan.h"
#include "rate_model.h"
#include "rd_planner.h"
#include "rd_search_parts.h"
#include "spatial_prediction.h"

using namespace d3dmc;

namespace {

// A mesh-like cloud: points in a box of the lattice, each moved by a smooth field plus noise, a
// few by far more (as a limb moves), and triangles between neighbours in index order.
struct Cloud {
  std::vector<LatticePoint> reference;
  std::vector<enc::Motion> motion;
  std::vector<Triangle> faces;
};

Cloud cloud(uint32_t count, uint64_t seed) {
  std::mt19937_64 random(seed);
  Cloud out;
  for (uint32_t v = 0; v < count; ++v) {
    LatticePoint p;
    for (int c = 0; c < 3; ++c) p[size_t(c)] = int32_t(random() % 4096);
    out.reference.push_back(p);
    enc::Motion m;
    for (int c = 0; c < 3; ++c) {
      const double smooth = 40 * std::sin(0.002 * p[size_t((c + 1) % 3)]) + 15 * std::cos(0.003 * p[size_t(c)]);
      m[size_t(c)] = int64_t(std::lround(smooth)) + int64_t(random() % 7) - 3;
      if (random() % 50 == 0) m[size_t(c)] += int64_t(random() % 400) - 200;
    }
    out.motion.push_back(m);
    if (v >= 2) out.faces.push_back({v - 2, v - 1, v});
  }
  return out;
}

void expect_same_plan(const enc::CellPlan& a, const enc::CellPlan& b, const std::string& where) {
  ASSERT_EQ(a.vertices, b.vertices) << where;
  ASSERT_EQ(a.nonzero, b.nonzero) << where;
  ASSERT_EQ(a.split, b.split) << where;
  ASSERT_EQ(a.mode, b.mode) << where;
  ASSERT_EQ(a.values, b.values) << where;
  ASSERT_EQ(a.children.size(), b.children.size()) << where;
  for (size_t k = 0; k < a.children.size(); ++k) expect_same_plan(a.children[k], b.children[k], where + "/" + std::to_string(k));
}

TEST(RdSearch, StoppingHopelessSumsChangesNoDecision) {
  const Cloud c = cloud(3000, 7);
  const enc::OctreeGeometry geometry(c.reference);
  const ContextTable contexts = initial_contexts();
  const enc::Neighbourhood neighbourhood = enc::build_neighbourhood(uint32_t(c.reference.size()), c.faces);
  const std::vector<enc::Motion> residuals = enc::open_loop_residuals(neighbourhood, c.motion);
  int splits = 0, leaves = 0;
  for (enc::RdModes modes : {enc::RdModes::all, enc::RdModes::trilinear_direct, enc::RdModes::trilinear_only})
    for (bool squared : {false, true})
      for (bool spatial : {false, true})
        for (double lambda : {0.05, 1.0, 20.0}) {
          enc::RdParams params;
          params.modes = modes;
          params.squared_error = squared;
          params.lambda = squared ? 9.5 * lambda * lambda : lambda;
          params.max_quant_bits = 11;
          if (spatial) {
            params.predicted_residuals = &residuals;
            params.residual_classes = &neighbourhood;
          }
          const enc::RdPlan pruned = enc::rd_plan(c.reference, c.motion, geometry, contexts, params);
          // With a lambda grid every option's distortion is summed over all its vertices.
          const std::vector<double> grid = {params.lambda};
          params.lambda_grid = &grid;
          const enc::RdPlan whole = enc::rd_plan(c.reference, c.motion, geometry, contexts, params);
          const std::string where = "modes " + std::to_string(int(modes)) + (squared ? " squared" : " euclidean") +
                                    (spatial ? " spatial" : "") + " lambda " + std::to_string(lambda);
          EXPECT_EQ(pruned.cost, whole.cost) << where;
          EXPECT_EQ(pruned.distortion, whole.distortion) << where;
          EXPECT_EQ(pruned.mv_quant_bits, whole.mv_quant_bits) << where;
          expect_same_plan(pruned.plan, whole.plan, where);
          (pruned.plan.split ? splits : leaves)++;
        }
  EXPECT_GT(splits, 0) << "the cases reach split cells";
}

TEST(RdSearch, TheSearchDoesNotDependOnTheThreadCount) {
  const Cloud c = cloud(2000, 11);
  const enc::OctreeGeometry geometry(c.reference);
  const ContextTable contexts = initial_contexts();
  enc::RdParams params;
  params.lambda = 0.5;
  params.max_quant_bits = 15;  // the search over every other quantization, then its neighbours
  const enc::RdPlan one = enc::rd_plan(c.reference, c.motion, geometry, contexts, params);
  params.threads = 2;
  const enc::RdPlan two = enc::rd_plan(c.reference, c.motion, geometry, contexts, params);
  EXPECT_EQ(one.cost, two.cost);
  EXPECT_EQ(one.mv_quant_bits, two.mv_quant_bits);
  expect_same_plan(one.plan, two.plan, "two threads");
}

TEST(RdSearch, TheQuantizerRoundsAsLlround) {
  const double halves[] = {0.5, 1.5, 2.5, -0.5, -1.5, -2.5, 0.49999999999999994, -0.49999999999999994,
                           std::nextafter(0.5, 1.0), std::nextafter(-0.5, -1.0), 4503599627370495.5,
                           4503599627370497.0, 9007199254740993.0, -9007199254740993.0, 0.0, -0.0,
                           1e-300, -1e-300, 0x1p62, -0x1p62, std::nextafter(0x1p62, 0.0)};
  for (const double x : halves) EXPECT_EQ(enc::Quantizer::round_half_away(x), std::llround(x)) << x;
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> spread(-1e6, 1e6);
  for (int i = 0; i < 100000; ++i) {
    const double x = spread(random) / double(1 + random() % 1000);
    ASSERT_EQ(enc::Quantizer::round_half_away(x), std::llround(x)) << x;
  }
}

TEST(RdSearch, EveryRidgeAtOnceGivesEachRidgesResiduals) {
  const Cloud c = cloud(4000, 3);
  const enc::Neighbourhood neighbourhood = enc::build_neighbourhood(uint32_t(c.reference.size()), c.faces);
  const std::vector<std::vector<enc::Motion>> by_ridge =
      enc::open_loop_residuals_by_ridge(neighbourhood, c.reference, c.motion, 4);
  ASSERT_EQ(by_ridge.size(), 4u);
  for (int ridge = 0; ridge < 4; ++ridge)
    EXPECT_EQ(by_ridge[size_t(ridge)], enc::open_loop_residuals(neighbourhood, c.reference, c.motion, ridge)) << ridge;
  EXPECT_NE(by_ridge[1], by_ridge[0]) << "the fit corrects the mean";
  const std::vector<std::vector<enc::Motion>> mean_only = enc::open_loop_residuals_by_ridge(neighbourhood, c.reference, c.motion, 1);
  ASSERT_EQ(mean_only.size(), 1u);
  EXPECT_EQ(mean_only[0], by_ridge[0]);
}

// The fits' geometry taken from positions other than the reference's (the key geometry), and
// shared by two motion fields (as by the references of two temporal weights).
TEST(RdSearch, SharedOpenLoopFitsGiveEachFitsResiduals) {
  const Cloud c = cloud(4000, 5), other = cloud(4000, 6);
  const enc::Neighbourhood neighbourhood = enc::build_neighbourhood(uint32_t(c.reference.size()), c.faces);
  const std::vector<LatticePoint>& geometry = other.reference;
  const enc::AffineFits fits = enc::open_loop_fits(neighbourhood, geometry, 0xe);
  for (const std::vector<enc::Motion>* motion : {&c.motion, &other.motion}) {
    const std::vector<std::vector<enc::Motion>> by_ridge = enc::open_loop_residuals_by_ridge(neighbourhood, fits, *motion, 4);
    ASSERT_EQ(by_ridge, enc::open_loop_residuals_by_ridge(neighbourhood, geometry, *motion, 4));
    for (int ridge = 0; ridge < 4; ++ridge)
      EXPECT_EQ(enc::open_loop_residuals(neighbourhood, fits, *motion, ridge),
                enc::open_loop_residuals(neighbourhood, geometry, *motion, ridge))
          << ridge;
  }
  EXPECT_NE(enc::open_loop_residuals(neighbourhood, fits, c.motion, 2), enc::open_loop_residuals(neighbourhood, c.motion))
      << "the fit corrects the mean";
}

// The predicted vertices coded with the fits' geometry set up once for their marks, at every
// ridge, against the coding that sets up each vertex's fit itself: the same residuals, the same
// reconstruction, the same J.
TEST(RdSearch, SharedPredictedFitsCodeAsEachFitAlone) {
  const Cloud c = cloud(3000, 7), key = cloud(3000, 8);
  const enc::Neighbourhood neighbourhood = enc::build_neighbourhood(uint32_t(c.reference.size()), c.faces);
  std::mt19937_64 random(9);
  std::vector<uint8_t> marks(c.reference.size());
  for (uint8_t& m : marks) m = random() % 3 != 0;
  const enc::Quantizer quantizer(c.motion, 8);
  const bool coded[3] = {true, true, true};
  const ContextTable contexts = initial_contexts();
  const enc::ValueRates rates(contexts, enc::Binarization{}, quantizer.max_coded, coded, kCtxResidualPrefix);
  std::vector<LatticePoint> octree(c.reference.size());
  for (size_t v = 0; v < octree.size(); ++v)
    for (int k = 0; k < 3; ++k) octree[v][size_t(k)] = int32_t(c.reference[v][size_t(k)] + c.motion[v][size_t(k)] / 2);
  for (const std::vector<LatticePoint>* key_positions : {static_cast<const std::vector<LatticePoint>*>(nullptr), &key.reference}) {
    const enc::AffineFits fits =
        enc::predicted_fits(neighbourhood, marks, key_positions ? *key_positions : c.reference, 0xe);
    for (int ridge = 1; ridge < 4; ++ridge) {
      std::vector<LatticePoint> alone = octree, shared = octree;
      const enc::PredictedVertices a = enc::code_predicted_vertices(neighbourhood, marks, c.reference, c.motion, quantizer, rates,
                                                                    0.5, false, 14, &alone, nullptr, nullptr, 0, ridge, key_positions);
      const enc::PredictedVertices b = enc::code_predicted_vertices(neighbourhood, marks, c.reference, c.motion, quantizer, rates,
                                                                    0.5, false, 14, &shared, nullptr, nullptr, 0, ridge, key_positions, &fits);
      EXPECT_EQ(a.vertices, b.vertices) << ridge;
      EXPECT_EQ(a.residuals, b.residuals) << ridge;
      EXPECT_EQ(alone, shared) << ridge;
      EXPECT_EQ(a.cost, b.cost) << ridge;
    }
  }
}

// The cache gives the fits of the neighbourhood and geometry asked for, whatever it held before.
TEST(RdSearch, TheOpenLoopFitCacheFollowsItsInputs) {
  const Cloud c = cloud(2000, 12), other = cloud(2000, 13);
  const enc::Neighbourhood first = enc::build_neighbourhood(uint32_t(c.reference.size()), c.faces);
  std::vector<Triangle> faces;
  for (uint32_t v = 3; v < c.reference.size(); ++v) faces.push_back({v - 3, v - 1, v});
  const enc::Neighbourhood second = enc::build_neighbourhood(uint32_t(c.reference.size()), faces);
  ASSERT_NE(first.neighbours, second.neighbours);
  enc::OpenLoopFitCache cache;
  const std::pair<const enc::Neighbourhood*, const std::vector<LatticePoint>*> inputs[] = {
      {&first, &c.reference}, {&first, &c.reference}, {&first, &other.reference}, {&second, &other.reference},
      {&first, &c.reference}};
  for (const auto& [neighbourhood, geometry] : inputs) {
    const enc::AffineFits& fits = cache.fits(*neighbourhood, *geometry, 0xe);
    for (int ridge = 1; ridge < 4; ++ridge) {
      ASSERT_EQ(enc::open_loop_residuals(*neighbourhood, fits, c.motion, ridge),
                enc::open_loop_residuals(*neighbourhood, *geometry, c.motion, ridge))
          << ridge;
    }
  }
}

// Random cells of every size, corners of either sign and vertices anywhere in them: the errors in
// doubles are those of trilinear_motion's integers, squared or not, to the bit.
TEST(RdSearch, TrilinearErrorsFourAtATimeAreTrilinearMotionsErrors) {
  std::mt19937_64 random(21);
  uint32_t computed = 0;
  for (int s : {0, 1, 2, 5, 9, 14})
    for (int64_t spread : {int64_t{40}, int64_t{5000}, int64_t{1} << 24})
      for (bool squared : {false, true})
        for (int trial = 0; trial < 8; ++trial) {
          enc::Motion corner[8];
          for (enc::Motion& m : corner)
            for (int64_t& x : m) x = int64_t(random() % uint64_t(2 * spread + 1)) - spread;
          ASSERT_TRUE(enc::rd::trilinear_exact_in_doubles(corner, s));
          enc::rd::TrilinearCell cell;
          for (int k = 0; k < 8; ++k)
            for (int c = 0; c < 3; ++c) cell.corner[k][c] = double(corner[k][size_t(c)]);
          const LatticePoint origin{int32_t(random() % 4096), int32_t(random() % 4096), int32_t(random() % 4096)};
          for (int c = 0; c < 3; ++c) cell.origin[c] = double(origin[size_t(c)]);
          cell.s = s;
          cell.squared = squared;
          constexpr uint32_t kCount = 19;
          double p[3][kCount], m[3][kCount], fast[kCount];
          int64_t u[kCount][3], motion[kCount][3];
          for (uint32_t k = 0; k < kCount; ++k)
            for (int c = 0; c < 3; ++c) {
              u[k][c] = int64_t(random() % (uint64_t{1} << s));
              motion[k][c] = int64_t(random() % uint64_t(2 * spread + 1)) - spread;
              p[c][k] = double(origin[size_t(c)] + u[k][c]);
              m[c][k] = double(motion[k][c]);
            }
          const uint32_t done = enc::rd::trilinear_errors(cell, p[0], p[1], p[2], m[0], m[1], m[2], kCount, fast);
          ASSERT_LE(done, kCount);
          computed += done;
          for (uint32_t k = 0; k < done; ++k) {
            const enc::Motion r = enc::trilinear_motion(corner, u[k], s);
            const double x = double(r[0] - motion[k][0]), y = double(r[1] - motion[k][1]), z = double(r[2] - motion[k][2]);
            const double expected = squared ? x * x + y * y + z * z : std::sqrt(x * x + y * y + z * z);
            ASSERT_EQ(fast[k], expected) << "s " << s << " spread " << spread << " vertex " << k;
          }
        }
#if defined(__x86_64__) && defined(__GNUC__)
  if (__builtin_cpu_supports("avx2")) {
    EXPECT_GT(computed, 0u) << "the four-wide path was taken";
  }
#endif
  enc::Motion wide[8] = {};
  wide[3][1] = int64_t{1} << 45;
  EXPECT_FALSE(enc::rd::trilinear_exact_in_doubles(wide, 3)) << "beyond doubles' exact integers";
}

// The Exp-Golomb code lengths from the highest one, against the count of halvings.
TEST(RdSearch, ExpGolombLengthsAsCounted) {
  auto counted = [](uint64_t value, int k) {
    const uint64_t x = (value >> k) + 1;
    int length = 0;
    while ((x >> length) > 1) ++length;
    return 2 * length + 1 + k;
  };
  std::mt19937_64 random(31);
  for (int k = 0; k < 8; ++k) {
    for (uint64_t value = 0; value < 5000; ++value) ASSERT_EQ(enc::ValueRates::exp_golomb_bits(value, k), counted(value, k));
    for (int trial = 0; trial < 1000; ++trial) {
      const uint64_t value = random() >> (random() % 64);
      ASSERT_EQ(enc::ValueRates::exp_golomb_bits(value, k), counted(value, k)) << value;
    }
    ASSERT_EQ(enc::ValueRates::exp_golomb_bits(~uint64_t{0}, k), counted(~uint64_t{0}, k));
  }
}

// The trilinear fit with its sums four at a time (where the processor allows) against one at a time.
TEST(RdSearch, TheTrilinearFitSumsAsOneElementAtATime) {
  const Cloud c = cloud(3000, 11);
  std::vector<uint32_t> vertices(c.reference.size());
  for (uint32_t v = 0; v < vertices.size(); ++v) vertices[v] = v;
  for (size_t count : {size_t(9), size_t(100), size_t(3000)}) {
    double fast[8][3], slow[8][3];
    enc::fit_trilinear(c.reference, c.motion, vertices.data(), count, LatticePoint{0, 0, 0}, 12, fast);
    enc::fit_trilinear(c.reference, c.motion, vertices.data(), count, LatticePoint{0, 0, 0}, 12, slow, false);
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 3; ++j) ASSERT_EQ(fast[k][j], slow[k][j]) << count << " " << k << " " << j;
  }
}

}  // namespace

