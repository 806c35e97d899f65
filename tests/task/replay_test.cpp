// `cybercue replay` end to end against the independent reference run.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "common/cli.h"
#include "cybercue/io/run_csv.h"

namespace cybercue {
namespace {

using testing::RunCybercue;
using testing::TempDir;

const std::string kRef = std::string(CYBERCUE_VECTORS_DIR) + "/replay-k1-w0.5.csv";

TEST(Replay, ReproducesReferenceRun) {
  TempDir dir;
  const auto r = RunCybercue("replay --condition k1-w0.5 --stick " + kRef + " --out " + dir / "run.csv");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto run = io::ReadCsv(dir / "run.csv");
  const auto ref = io::ReadCsv(kRef);
  ASSERT_EQ(run.rows(), 9000u);
  const std::vector<std::string> first7{"t", "ft", "fd", "phi", "e", "phi_w", "u"};
  for (size_t i = 0; i < first7.size(); ++i) EXPECT_EQ(run.header[i], first7[i]);
  // Then the platform columns.
  const std::vector<std::string> platform{"x",  "y",  "z",  "roll", "pitch", "yaw",    "l1",
                                          "l2", "l3", "l4", "l5",   "l6",    "limited"};
  ASSERT_GE(run.header.size(), 20u);
  for (size_t i = 0; i < platform.size(); ++i) EXPECT_EQ(run.header[7 + i], platform[i]);
  // Tolerances from the vectors' README: phi and e to ~1e-6 deg; phi_w to the
  // washout discretisation (first-order hold on phi samples).
  constexpr double kPhiTolDeg = 1e-6;
  constexpr double kPhiWTolDeg = 5e-5;
  constexpr double kForcingTolDeg = 1e-9;  // reference rounded to 12 digits
  auto max_err = [&](const std::string& c) {
    double e = 0;
    for (size_t k = 0; k < ref.rows(); ++k) e = std::max(e, std::abs(run.Column(c)[k] - ref.Column(c)[k]));
    return e;
  };
  EXPECT_LT(max_err("ft"), kForcingTolDeg);
  EXPECT_LT(max_err("fd"), kForcingTolDeg);
  EXPECT_LT(max_err("phi"), kPhiTolDeg);
  EXPECT_LT(max_err("e"), kPhiTolDeg);
  EXPECT_LT(max_err("phi_w"), kPhiWTolDeg);
  constexpr double kRoundTripTol = 1e-14;  // deg -> rad -> deg of the stick
  EXPECT_LT(max_err("u"), kRoundTripTol);
  EXPECT_EQ(max_err("t"), 0.0);
}

TEST(Replay, OutputIsByteIdenticalAcrossRuns) {
  TempDir dir;
  for (const char* out : {"a.csv", "b.csv"})
    ASSERT_EQ(RunCybercue("replay --condition k0.5-w0.5 --stick " + kRef + " --out " + dir / out).exit_code, 0);
  EXPECT_EQ(testing::ReadFile(dir / "a.csv"), testing::ReadFile(dir / "b.csv"));
}

class ConditionTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ConditionTest, SpecialConditionsAreExact) {
  TempDir dir;
  ASSERT_EQ(
      RunCybercue(std::string("replay --condition ") + GetParam() + " --stick " + kRef + " --out " + dir / "run.csv")
          .exit_code,
      0);
  const auto run = io::ReadCsv(dir / "run.csv");
  for (size_t k = 0; k < run.rows(); ++k) {
    const double phi = run.Column("phi")[k], phi_w = run.Column("phi_w")[k];
    if (std::string(GetParam()) == "no-motion")
      ASSERT_EQ(phi_w, 0.0);
    else
      ASSERT_EQ(phi_w, phi);  // one-to-one and k1-w0: phi_w = phi exactly
  }
}

INSTANTIATE_TEST_SUITE_P(Names, ConditionTest, ::testing::Values("no-motion", "one-to-one", "k1-w0"));

}  // namespace
}  // namespace cybercue
