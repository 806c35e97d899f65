// Pilot-model structures in the identifier (ident/structure.h): the shipped
// fig4.yaml is the default bit for bit; the general evaluator agrees with
// the seed's on the seed's structure (a second method); a lag-lead pilot
// on a gain element, recorded mid-flight and cut to the window, is
// recovered within its standard errors; a lead-only model on the same data
// loses VAF; a motion channel is dropped with a note when phi_w = 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cybercue/ident/result_io.h"
#include "cybercue/ident/structure.h"
#include "structure_test_support.h"

namespace cybercue::ident {
namespace {

constexpr double kSeTol = 3.0;             // estimates within 3 standard errors of the truth
constexpr double kSecondMethodTol = 2e-3;  // general vs seed evaluator, relative (optimiser tolerances)
constexpr double kLagLeadVafGain = 2.0;    // VAF points the lag-lead model gains over lead-only, at least

// The lag-lead pilot of the gain-element tests: a lag T_I = 2.5 s (the
// pilot integrates around crossover, ~2 rad/s with K_c = 1).
std::vector<double> LagLeadTruth(const pilot::ModelStructure& m) {
  std::vector<double> v = m.Starts();
  auto set = [&](const char* n, double x) { v[static_cast<size_t>(m.Find(n))] = x; };
  set("K_v", 4.0);
  set("T_L", 0.3);
  set("T_I", 2.5);
  set("tau_v", 0.25);
  set("omega_nm", 10.0);
  set("zeta_nm", 0.3);
  return v;
}
constexpr double kLagLeadRemnant = 0.006;  // rad s^0.5: ~80 % VAF on this loop

pilot::ModelStructure LagLeadVisual() { return test::ShippedModel("lead-lag.yaml").WithoutMotion(); }

void ExpectRecovered(const Result& r, const std::vector<double>& truth, const std::string& what) {
  ASSERT_TRUE(r.structure.has_value()) << what;
  const auto& s = *r.structure;
  for (size_t i = 0; i < truth.size(); ++i) {
    const std::string& n = s.model.params[i].name;
    ASSERT_TRUE(std::isfinite(s.std_errors[i])) << what << " " << n;
    EXPECT_LE(std::abs(s.values[i] - truth[i]), kSeTol * s.std_errors[i])
        << what << " " << n << " " << s.values[i] << " vs " << truth[i] << " +- " << s.std_errors[i];
  }
  EXPECT_FALSE(r.quality.flagged()) << what << ": " << r.quality.Reasons().front();
}

// A lead pilot on a double integrator (H_c = 1/s^2): K_v 1.5, T_L 1.2 s
// (crossover ~2 rad/s), cut mid-flight, fitted with the built-in visual
// model.
pilot::PilotParams LeadOnDoubleIntegrator() {
  pilot::PilotParams p;
  p.K_v = 1.5;
  p.T_L = 1.2;
  p.tau_v = 0.25;
  p.K_m = 0.0;
  p.omega_nm = 11.0;
  p.zeta_nm = 0.3;
  return p;
}
constexpr double kDoubleIntegratorRemnant = 0.016;  // rad s^0.5: ~80 % VAF

TEST(Structure, LeadOnDoubleIntegratorRecoveredMidFlight) {
  const pilot::ModelStructure m = BuiltInStructure("visual");
  const pilot::PilotParams truth = LeadOnDoubleIntegrator();
  const RunSignals run = test::FlyElement(m, ValuesFromSeed(m, truth), kDoubleIntegratorRemnant,
                                          test::Element::kDoubleIntegrator, 1.0, 44);
  const Result r = Identify({run}, test::WholeRecord(m));
  EXPECT_FALSE(r.record_start.at_rest);
  EXPECT_GT(r.vaf_unclipped.total, 60.0);
  const auto t = ToArray(truth);
  for (const ParamRow& row : ParamRows(r)) {
    const double want =
        t[static_cast<size_t>(std::find(kParamNames.begin(), kParamNames.end(), row.name) - kParamNames.begin())];
    ASSERT_TRUE(std::isfinite(row.std_error)) << row.name;
    EXPECT_LE(std::abs(row.value - want), kSeTol * row.std_error) << row.name << " " << row.value << " vs " << want;
  }
  EXPECT_FALSE(r.quality.flagged()) << r.quality.Reasons().front();
}

// A lead pilot with a motion channel on the roll rate (config/models/
// rate-motion.yaml: K_m s Hsc e^(-tau_m s) Hnm on phi_w) on a double
// integrator with one-to-one motion, cut mid-flight: every parameter, the
// motion channel's too, comes back within its standard errors, with the
// simulated remnant's colour (T_n 0.2 s) and a human's (T_n 2 s, whose AR(1)
// pole 0.995 is past the unit-root threshold).
// rad s^0.5. At 0.016 (the lead test's, ~80 % VAF) the rate channel is not
// identified on this loop: tau_m runs to its bound and K_m is 3.7 SE low
// (its s phi_w is nearly collinear with the visual lead's -T_L s phi);
// docs/identification.md says so.
constexpr double kRateMotionRemnant = 0.005;
class MotionOnRate : public ::testing::TestWithParam<double> {};

TEST_P(MotionOnRate, RecoveredMidFlight) {
  const pilot::ModelStructure m = test::ShippedModel("rate-motion.yaml");
  std::vector<double> truth = m.Starts();
  auto set = [&](const char* n, double x) { truth[static_cast<size_t>(m.Find(n))] = x; };
  set("K_v", 1.5);
  set("T_L", 0.6);
  set("tau_v", 0.28);
  set("K_m", 2.0);
  set("tau_m", 0.15);
  set("omega_nm", 11.0);
  set("zeta_nm", 0.3);
  const RunSignals run = test::FlyElement(m, truth, kRateMotionRemnant, test::Element::kDoubleIntegrator, 1.0, 45, 90.0,
                                          8192, /*motion=*/true, GetParam());
  const Result r = Identify({run}, test::WholeRecord(m));
  EXPECT_FALSE(r.record_start.at_rest);
  EXPECT_TRUE(r.notes.empty());  // the motion channel is kept: phi_w is not 0
  EXPECT_GT(r.vaf_unclipped.total, 60.0);
  ExpectRecovered(r, truth, "rate-motion, T_n " + std::to_string(GetParam()));
  std::printf("rate-motion, T_n %.1f s: VAF %.1f %%, K_m %.3f +- %.3f, tau_m %.3f +- %.3f\n", GetParam(),
              r.vaf_unclipped.total, r.structure->values[static_cast<size_t>(m.Find("K_m"))],
              r.structure->std_errors[static_cast<size_t>(m.Find("K_m"))],
              r.structure->values[static_cast<size_t>(m.Find("tau_m"))],
              r.structure->std_errors[static_cast<size_t>(m.Find("tau_m"))]);
}
INSTANTIATE_TEST_SUITE_P(RemnantColour, MotionOnRate, ::testing::Values(0.2, 2.0));

TEST(Structure, Fig4FileIsTheBuiltInMultimodal) {
  const pilot::ModelStructure f = test::ShippedModel("fig4.yaml");
  const pilot::ModelStructure b = BuiltInStructure("multimodal");
  EXPECT_TRUE(IsSeedStructure(f));
  ASSERT_EQ(f.params.size(), b.params.size());
  for (const auto& p : b.params) {
    const int i = f.Find(p.name);
    ASSERT_GE(i, 0) << p.name;
    EXPECT_EQ(f.params[static_cast<size_t>(i)].lo, p.lo) << p.name;
    EXPECT_EQ(f.params[static_cast<size_t>(i)].hi, p.hi) << p.name;
    EXPECT_EQ(f.params[static_cast<size_t>(i)].start, p.start) << p.name;
  }
  // The default bounds are the identifier's (param_layout.h).
  const Bounds d;
  for (int i = 0; i < kNumParams; ++i) {
    const auto& p = f.params[static_cast<size_t>(f.Find(kParamNames[static_cast<size_t>(i)]))];
    EXPECT_EQ(p.lo, d.lo[static_cast<size_t>(i)]);
    EXPECT_EQ(p.hi, d.hi[static_cast<size_t>(i)]);
  }
  EXPECT_FALSE(IsSeedStructure(test::ShippedModel("lead-lag.yaml")));
}

// fig4.yaml gives the default's estimates bit for bit, and its JSON differs
// from the default's only by the model_file line (and the wall time).
TEST(Structure, Fig4FileFitsAsTheDefault) {
  auto p = test::TruePilot("k1-w0.5");
  p.remnant.K_n = test::kRemnantGain80;
  const Data d = PrepareData({test::SimulateRun(test::Config(), "k1-w0.5", p, 0.01, 1, 5, true)}, {});
  Options o;
  ApplyTaskForcing(&o, test::Config().task);
  Result a = Identify(d, o);
  o.structure = test::ShippedModel("fig4.yaml");
  Result b = Identify(d, o);
  EXPECT_EQ(ToArray(a.params), ToArray(b.params));
  EXPECT_EQ(a.std_errors, b.std_errors);
  EXPECT_EQ(a.vaf_unclipped.total, b.vaf_unclipped.total);
  EXPECT_FALSE(b.structure.has_value());
  a.seconds = b.seconds = 0.0;
  std::string ja = ToJson(a), jb = ToJson(b);
  const std::string line = " \"model_file\": \"" + test::ShippedModel("fig4.yaml").source + "\",\n";
  const size_t at = jb.find(line);
  ASSERT_NE(at, std::string::npos) << jb.substr(0, 200);
  jb.erase(at, line.size());
  EXPECT_EQ(ja, jb);
}

// The general evaluator on the seed's structure (a second implementation:
// companion-form filters, numeric Jacobian) lands on the seed evaluator's
// optimum.
TEST(Structure, GeneralEvaluatorAgreesWithTheSeeds) {
  auto p = test::TruePilot("k1-w0.5");
  p.remnant.K_n = test::kRemnantGain80;
  const Data d = PrepareData({test::SimulateRun(test::Config(), "k1-w0.5", p, 0.01, 1, 6, true)}, {});
  Options o;
  ApplyTaskForcing(&o, test::Config().task);
  const Result a = Identify(d, o);
  o.structure = test::ShippedModel("fig4.yaml");
  o.general_evaluator = true;
  const Result b = Identify(d, o);
  ASSERT_TRUE(b.structure.has_value());
  const auto& s = *b.structure;
  const auto va = ToArray(a.params);
  for (int i = 0; i < kNumParams; ++i) {
    const size_t j = static_cast<size_t>(s.model.Find(kParamNames[static_cast<size_t>(i)]));
    EXPECT_NEAR(s.values[j], va[static_cast<size_t>(i)],
                kSecondMethodTol * std::max(1.0, std::abs(va[static_cast<size_t>(i)])))
        << kParamNames[static_cast<size_t>(i)];
    EXPECT_NEAR(s.std_errors[j], a.std_errors[static_cast<size_t>(i)], 0.05 * a.std_errors[static_cast<size_t>(i)])
        << kParamNames[static_cast<size_t>(i)];
  }
  EXPECT_NEAR(b.vaf_unclipped.total, a.vaf_unclipped.total, 1e-3);
}

class LagLeadOnGain : public ::testing::TestWithParam<uint64_t> {};

// A lag-lead pilot on a gain element, the last 81.92 s of a 90 s run
// restarted at t = 0 (not at rest): the transient is discarded, the lag's
// initial state estimated, and every parameter comes back within its
// standard errors; the shipped lead-lag.yaml's motion channel is dropped
// with a note (phi_w = 0).
TEST_P(LagLeadOnGain, RecoveredMidFlight) {
  const pilot::ModelStructure truth_model = LagLeadVisual();
  const std::vector<double> truth = LagLeadTruth(truth_model);
  const RunSignals run = test::FlyElement(truth_model, truth, kLagLeadRemnant, test::Element::kGain, 1.0, GetParam());
  const Result r = Identify({run}, test::WholeRecord(test::ShippedModel("lead-lag.yaml")));
  EXPECT_FALSE(r.record_start.at_rest);
  EXPECT_EQ(r.record_start.handling, "transient_discarded");
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("motion channel 'motion' (K_m, tau_m) dropped"), std::string::npos) << r.notes[0];
  EXPECT_GT(r.vaf_unclipped.total, 60.0);
  ExpectRecovered(r, truth, "seed " + std::to_string(GetParam()));
  const std::string j = ToJson(r);
  EXPECT_NE(j.find("\"T_I\": "), std::string::npos);
  EXPECT_NE(j.find("\"notes\": [\"motion channel"), std::string::npos);
}
INSTANTIATE_TEST_SUITE_P(Seeds, LagLeadOnGain, ::testing::Values(41u, 42u));

// The same with a human's remnant colour (T_n 2 s: the AR(1) noise model near
// a unit root).
TEST(Structure, LagLeadOnGainWithHumanRemnantColour) {
  const pilot::ModelStructure truth_model = LagLeadVisual();
  const std::vector<double> truth = LagLeadTruth(truth_model);
  const RunSignals run =
      test::FlyElement(truth_model, truth, kLagLeadRemnant, test::Element::kGain, 1.0, 46, 90.0, 8192, false, 2.0);
  const Result r = Identify({run}, test::WholeRecord(truth_model));
  EXPECT_TRUE(r.noise_model.unit_root) << r.noise_model.largest_root;
  ExpectRecovered(r, truth, "lag-lead, T_n 2 s");
}

// On lag-lead data the lead-only model fits worse: the lag-lead model
// explains kLagLeadVafGain VAF points more (a property of nested models:
// lead-only is lag-lead with T_I -> 0, so it can never do better, and with a
// real lag it must do worse).
TEST(Structure, LeadOnlyLosesVafOnLagLeadData) {
  const pilot::ModelStructure m = LagLeadVisual();
  const RunSignals run = test::FlyElement(m, LagLeadTruth(m), kLagLeadRemnant, test::Element::kGain, 1.0, 43);
  const Result lag = Identify({run}, test::WholeRecord(m));
  const Result lead = Identify({run}, test::WholeRecord(BuiltInStructure("visual")));
  EXPECT_GT(lag.vaf_unclipped.total, lead.vaf_unclipped.total + kLagLeadVafGain)
      << lag.vaf_unclipped.total << " vs " << lead.vaf_unclipped.total;
}

}  // namespace
}  // namespace cybercue::ident
