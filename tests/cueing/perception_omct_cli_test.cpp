// `cybercue omct --perception FILE`: each point's perceived error against
// its definition, recomputed here from the written gain and phase and the
// perception model's transfer functions written out with std::complex:
//   e = |H_out(jw) G e^{j phi} - H_in(jw) [output == input]|,
// noticeable when the test's amplitude times e exceeds the output axis's
// threshold; without the flag the outputs are unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.h"
#include "cybercue/cueing/omct.h"
#include "cybercue/cueing/perception.h"
#include "cybercue/io/csv.h"
#include "cybercue/units.h"

namespace cybercue::cueing {
namespace {

using C = std::complex<double>;
using testing::ReadFile;
using testing::RunCybercue;
using testing::TempDir;

std::string Config(const std::string& rel) { return std::string(CYBERCUE_CONFIG_DIR) + "/" + rel; }

C Organ(const PerceptionModel& m, int axis, double w) {
  const C s(0.0, w);
  if (axis < 3) {
    const auto& o = m.otoliths;
    return o.k * (o.tau_a * s + 1.0) / ((o.tau_l * s + 1.0) * (o.tau_s * s + 1.0));
  }
  const auto& c = m.canals;
  return c.tau_l * c.tau_a * s * s / ((c.tau_l * s + 1.0) * (c.tau_a * s + 1.0) * (c.tau_s * s + 1.0));
}

int Axis(const std::string& name) {
  static const char* n[] = {"fx",      "fy",      "fz",      "p",     "q",     "r",
                            "f_x_sim", "f_y_sim", "f_z_sim", "p_sim", "q_sim", "r_sim"};
  for (int i = 0; i < 12; ++i)
    if (name == n[i]) return i % 6;
  return -1;
}

TEST(OmctPerceptionTest, PerceivedErrorIsItsDefinition) {
  TempDir d;
  const std::string base = "omct --washout " + Config("washout/classical.yaml") + " --no-actuator --no-plots --out ";
  auto r = RunCybercue(base + d / "plain");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  r = RunCybercue(base + d / "perc --perception " + Config("perception/telban-cardullo-2005.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("points noticeable"), std::string::npos);

  // The plain columns are unchanged: each line of the plain file starts the perceived one.
  std::istringstream a(ReadFile(d / "plain/omct.csv")), b(ReadFile(d / "perc/omct.csv"));
  std::string la, lb;
  size_t lines = 0;
  while (std::getline(a, la)) {
    ASSERT_TRUE(static_cast<bool>(std::getline(b, lb)));
    ASSERT_EQ(lb.compare(0, la.size(), la), 0) << lb;
    ++lines;
  }
  ASSERT_GT(lines, 100u);

  const auto m = LoadPerceptionFile(Config("perception/telban-cardullo-2005.yaml"));
  const auto def = LoadOmctDefinition(DefaultOmctFile());
  // Read the text columns by hand (io::ReadCsv is numeric only).
  std::istringstream in(ReadFile(d / "perc/omct.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "test,input,output,omega,gain,phase_deg,limited,perceived_error,noticeable");
  int noticeable = 0, rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) c.push_back(x);
    ASSERT_EQ(c.size(), 9u);
    const int input = Axis(c[1]), output = Axis(c[2]);
    const double w = std::stod(c[3]), g = std::stod(c[4]), ph = std::stod(c[5]) * kDegToRad;
    const C ideal = input == output ? Organ(m, input, w) : 0.0;
    const double want = std::abs(Organ(m, output, w) * std::polar(g, ph) - ideal);
    // gain and phase are written with 10 digits: relative 1e-9 of the larger term
    const double scale = std::abs(Organ(m, output, w) * g) + std::abs(ideal);
    EXPECT_NEAR(std::stod(c[7]), want, 1e-8 * scale + 1e-12) << line;
    double amp = 0.0;
    for (const auto& t : def.tests)
      if (t.name == c[0]) amp = t.amplitude;
    const double thr = output < 3 ? m.translation_threshold[static_cast<size_t>(output)]
                                  : m.rotation_threshold[static_cast<size_t>(output - 3)];
    if (std::abs(amp * want - thr) > 1e-6 * thr) EXPECT_EQ(c[8] == "1", amp * want > thr) << line;
    noticeable += c[8] == "1";
    ++rows;
  }
  EXPECT_GT(noticeable, 0);     // the classical chain's low-frequency losses are noticeable...
  EXPECT_LT(noticeable, rows);  // ...and not everywhere
  EXPECT_NE(ReadFile(d / "perc/omct.json").find("\"perceived_error\""), std::string::npos);
  EXPECT_EQ(ReadFile(d / "plain/omct.json").find("perceived"), std::string::npos);
}

TEST(OmctPerceptionTest, BadPerceptionFileIsOneLine) {
  TempDir d;
  testing::WriteFile(d / "p.yaml", "name: x\n");
  const auto r = RunCybercue("omct --washout k1-w0.5 --no-plots --perception " + d / "p.yaml" + " --out " + d / "o");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("p.yaml"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(std::filesystem::exists(d / "o"));
}

}  // namespace
}  // namespace cybercue::cueing
