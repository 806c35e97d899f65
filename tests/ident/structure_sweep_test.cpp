// The pilot-model structure checks over many seeds (label slow): a lag-lead
// pilot on a gain element and a lead pilot on a double integrator, each
// recorded mid-flight and cut to the 81.92 s window, identified with
// lead-lag.yaml and the built-in visual model. Every estimate is within
// kSeFar standard errors of the truth, and at least kWithin2Se of them within
// 2 (a normal estimator: 95 %); the lead-only model loses VAF on every
// lag-lead record.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cybercue/ident/structure.h"
#include "structure_test_support.h"

namespace cybercue::ident {
namespace {

constexpr int kSeeds = 10;
constexpr double kSeFar = 4.0;
constexpr double kWithin2Se = 0.85;
constexpr double kLagLeadVafGain = 2.0;  // VAF points, at least, on every record

struct Tally {
  int total = 0, within2 = 0;
  void Add(double est, double truth, double se, const std::string& what) {
    ASSERT_TRUE(std::isfinite(se)) << what;
    EXPECT_LE(std::abs(est - truth), kSeFar * se) << what << " " << est << " vs " << truth << " +- " << se;
    ++total;
    if (std::abs(est - truth) <= 2.0 * se) ++within2;
  }
};

TEST(StructureSweep, LagLeadOnGainOverSeeds) {
  const pilot::ModelStructure m = test::ShippedModel("lead-lag.yaml").WithoutMotion();
  std::vector<double> v = m.Starts();
  auto set = [&](const char* n, double x) { v[static_cast<size_t>(m.Find(n))] = x; };
  set("K_v", 4.0);
  set("T_L", 0.3);
  set("T_I", 2.5);
  set("tau_v", 0.25);
  set("omega_nm", 10.0);
  set("zeta_nm", 0.3);
  Tally t;
  for (int s = 0; s < kSeeds; ++s) {
    const uint64_t seed = 100 + static_cast<uint64_t>(s);
    const RunSignals run = test::FlyElement(m, v, 0.006, test::Element::kGain, 1.0, seed);
    const Result r = Identify({run}, test::WholeRecord(test::ShippedModel("lead-lag.yaml")));
    ASSERT_TRUE(r.structure.has_value());
    for (size_t i = 0; i < v.size(); ++i)
      t.Add(r.structure->values[i], v[i], r.structure->std_errors[i],
            "seed " + std::to_string(seed) + " " + m.params[i].name);
    EXPECT_FALSE(r.quality.flagged()) << seed << ": " << r.quality.Reasons().front();
    const Result lead = Identify({run}, test::WholeRecord(BuiltInStructure("visual")));
    EXPECT_GT(r.vaf_unclipped.total, lead.vaf_unclipped.total + kLagLeadVafGain) << seed;
  }
  EXPECT_GE(t.within2, kWithin2Se * t.total) << t.within2 << " of " << t.total;
  std::printf("within 2 standard errors: %d of %d estimates\n", t.within2, t.total);
}

TEST(StructureSweep, LeadOnDoubleIntegratorOverSeeds) {
  const pilot::ModelStructure m = BuiltInStructure("visual");
  pilot::PilotParams p;
  p.K_v = 1.5;
  p.T_L = 1.2;
  p.tau_v = 0.25;
  p.K_m = 0.0;
  p.omega_nm = 11.0;
  p.zeta_nm = 0.3;
  const auto truth = ToArray(p);
  Tally t;
  for (int s = 0; s < kSeeds; ++s) {
    const uint64_t seed = 200 + static_cast<uint64_t>(s);
    const RunSignals run =
        test::FlyElement(m, ValuesFromSeed(m, p), 0.016, test::Element::kDoubleIntegrator, 1.0, seed);
    const Result r = Identify({run}, test::WholeRecord(m));
    for (const ParamRow& row : ParamRows(r)) {
      const auto i =
          static_cast<size_t>(std::find(kParamNames.begin(), kParamNames.end(), row.name) - kParamNames.begin());
      t.Add(row.value, truth[i], row.std_error, "seed " + std::to_string(seed) + " " + row.name);
    }
    EXPECT_FALSE(r.quality.flagged()) << seed << ": " << r.quality.Reasons().front();
  }
  EXPECT_GE(t.within2, kWithin2Se * t.total) << t.within2 << " of " << t.total;
  std::printf("within 2 standard errors: %d of %d estimates\n", t.within2, t.total);
}

}  // namespace
}  // namespace cybercue::ident
