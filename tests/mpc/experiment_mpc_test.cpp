// An experiment condition flown with the MPC chain: a plan's `washouts:` maps
// a condition to config/washout/mpc.yaml, a simulated subject flies it, and
// the identifier runs on it. Beside it, the same subject flies the condition's
// own one-to-one Eq. (1) as the control. Cheap: one subject, two 25 s runs
// (the rehearsal config), two identifications.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/cli.h"
#include "cybercue/experiment/runner.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/ident/washout_fit.h"
#include "cybercue/mpc/mpc.h"

namespace cybercue::mpc {
namespace {

const std::string kConfig = CYBERCUE_CONFIG_DIR;

TEST(MpcExperiment, ConditionFliesTheMpcChainAndIsIdentified) {
  constexpr double kMinWashoutDeg = 0.5;  // deg: RMS of phi - phi_w under the MPC (1.45 measured)
  constexpr double kOneToOneDeg = 1e-9;   // deg: one-to-one gives phi_w = phi
  RegisterMpcChainType();
  testing::TempDir tmp;
  // The one-to-one pilot of the seed plan's S1 (config/experiments/seed-roll.yaml)
  // in both conditions: the model assumes the MPC's motion is used as
  // one-to-one motion is.
  const std::string pilot =
      "{K_v: 1.764, T_L: 0.202, tau_v: 0.280, K_m: 2.000, tau_m: 0.180, omega_nm: 10.0, zeta_nm: 0.25,"
      " remnant: {K_n: 0.0040, T_n: 0.2}}";
  testing::WriteFile(tmp / "plan.yaml",
                     "conditions:\n"
                     "  - one-to-one\n"
                     "  - {name: mpc, washout: one-to-one}\n"
                     "repetitions: 2\n"
                     "seed: 1\n"
                     "subjects:\n"
                     "  S1:\n"
                     "    one-to-one: " +
                         pilot +
                         "\n"
                         "    mpc: " +
                         pilot +
                         "\n"
                         "washouts: {mpc: " +
                         kConfig + "/washout/mpc.yaml}\n");
  experiment::ExperimentOptions o;
  o.plan_file = tmp / "plan.yaml";
  o.out_dir = tmp / "out";
  o.config_file = kConfig + "/rehearsal-roll.yaml";
  o.jobs = 1;
  const auto r = experiment::RunExperiment(o);
  // Two repetitions are averaged: the MPC's runs differ in their Eq. (1)
  // fits (below), and the unit is still identified, the plan's chain file
  // being their one washout.
  ASSERT_EQ(r.failed, 0);
  ASSERT_EQ(r.units.size(), 2u);
  for (const auto& u : r.units) {
    SCOPED_TRACE(u.condition);
    EXPECT_EQ(u.model, "multimodal");
    EXPECT_TRUE(u.error.empty()) << u.error;
    // The identifier finds the subject's visual gain and lead (within what a
    // 20 s window of one run gives: docs/session.md "Rehearsal").
    const double K_v = u.values[0], T_L = u.values[1];
    EXPECT_NEAR(K_v, 1.764, 0.35 * 1.764) << "T_L " << T_L;
    EXPECT_NEAR(T_L, 0.202, 0.5 * 0.202);
    // Which motion was flown: phi_w against phi in the unit's run file.
    const auto run = io::ReadRunCsv(tmp / ("out/units/S1/" + u.condition + "/rep1.csv"));
    double s = 0.0;
    for (size_t k = 0; k < run.phi.size(); ++k) s += std::pow(run.phi[k] - run.phi_w[k], 2);
    const double rms_deg = std::sqrt(s / static_cast<double>(run.phi.size())) * 180.0 / M_PI;
    std::printf("%s: K_v %.3f T_L %.3f vaf_motion_partial %.1f %%; rms(phi - phi_w) %.4f deg; %.1f s\n",
                u.condition.c_str(), K_v, T_L, u.values[11], rms_deg, u.seconds);
    const auto run2 = io::ReadRunCsv(tmp / ("out/units/S1/" + u.condition + "/rep2.csv"));
    const bool same = ident::SameWashout(ident::EstimateWashout(run.phi, run.phi_w, 0.01),
                                         ident::EstimateWashout(run2.phi, run2.phi_w, 0.01));
    if (u.condition == "mpc") {
      EXPECT_GT(rms_deg, kMinWashoutDeg);
      EXPECT_FALSE(same) << "the runs' Eq. (1) fits agree: the test no longer covers the check it skips";
    } else {
      EXPECT_LT(rms_deg, kOneToOneDeg);
      EXPECT_TRUE(same);
    }
  }
}

}  // namespace
}  // namespace cybercue::mpc
