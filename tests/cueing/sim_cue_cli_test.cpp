// `simulate --sim-cue` and `replay --sim-cue`: the run file keeps every
// standard column byte for byte and appends f_x_sim..r_sim. Checked against
// closed forms: with the Eq. (1) chain the platform only rolls, about its
// origin, and at that point (the Eq. (1) chains' reference point) the
// specific force is gravity alone, f = R^T(-g e_z) + g e_z =
// (0, -g sin phi, g (1 - cos phi)).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.h"
#include "cybercue/io/csv.h"
#include "cybercue/units.h"

namespace cybercue {
namespace {

using testing::ReadFile;
using testing::RunCybercue;

constexpr double kTol = 1e-9;  // m/s^2 and deg/s: round-trip decimals, one formula

std::string Tmp(const std::string& name) { return "/tmp/cybercue_simcue_" + std::to_string(::getpid()) + "_" + name; }

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// The cued file is the plain one plus six columns, and those columns are the
// closed form of a platform rolling about its origin.
void CheckCued(const std::string& plain, const std::string& cued) {
  const auto a = Lines(ReadFile(plain)), b = Lines(ReadFile(cued));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 9000u);
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(b[i].compare(0, a[i].size(), a[i]), 0) << "line " << i + 1;
    ASSERT_EQ(b[i][a[i].size()], ',') << "line " << i + 1;
  }
  EXPECT_EQ(b[0].substr(a[0].size()), ",f_x_sim,f_y_sim,f_z_sim,p_sim,q_sim,r_sim");

  const io::CsvTable t = io::ReadCsv(cued);
  const auto& roll = t.Column("roll");
  const auto& fx = t.Column("f_x_sim");
  const auto& fy = t.Column("f_y_sim");
  const auto& fz = t.Column("f_z_sim");
  const auto& p = t.Column("p_sim");
  const auto& q = t.Column("q_sim");
  double max_fy = 0.0;
  for (size_t k = 1; k + 1 < t.rows(); ++k) {
    const double phi = roll[k] * kDegToRad;
    ASSERT_NEAR(fx[k], 0.0, kTol) << k;
    ASSERT_NEAR(fy[k], -kGravity * std::sin(phi), kTol) << k;
    ASSERT_NEAR(fz[k], kGravity * (1.0 - std::cos(phi)), kTol) << k;
    ASSERT_NEAR(p[k], (roll[k + 1] - roll[k - 1]) / 0.02, 1e-6) << k;  // deg/s, pure roll
    ASSERT_NEAR(q[k], 0.0, kTol) << k;
    max_fy = std::max(max_fy, std::abs(fy[k]));
  }
  EXPECT_GT(max_fy, 0.01);  // the platform did roll: the check was not vacuous
}

TEST(SimCueCli, SimulateAndReplayAppendTheCueAndKeepTheStandardColumns) {
  const std::string plain = Tmp("plain.csv"), cued = Tmp("cued.csv");
  auto r = RunCybercue("simulate --condition k1-w0.5 --seed 3 --out " + plain);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  r = RunCybercue("simulate --condition k1-w0.5 --seed 3 --sim-cue --out " + cued);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  CheckCued(plain, cued);

  // The stick of that run, replayed with and without --sim-cue.
  const io::CsvTable t = io::ReadCsv(plain);
  const auto& tt = t.Column("t");
  const auto& u = t.Column("u");
  std::string s = "t,u\n";
  char buf[64];
  for (size_t k = 0; k < t.rows(); ++k) {
    s.append(buf, static_cast<size_t>(io::FormatDouble(buf, sizeof buf, tt[k])));
    s += ',';
    s.append(buf, static_cast<size_t>(io::FormatDouble(buf, sizeof buf, u[k])));
    s += '\n';
  }
  const std::string stick = Tmp("stick.csv"), rplain = Tmp("rplain.csv"), rcued = Tmp("rcued.csv");
  testing::WriteFile(stick, s);
  r = RunCybercue("replay --condition k1-w0.5 --stick " + stick + " --out " + rplain);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  r = RunCybercue("replay --condition k1-w0.5 --stick " + stick + " --sim-cue --out " + rcued);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  CheckCued(rplain, rcued);
  for (const auto& f : {plain, cued, stick, rplain, rcued}) std::remove(f.c_str());
}

}  // namespace
}  // namespace cybercue
