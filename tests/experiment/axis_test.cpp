// Axis names come from the task: an experiment flown with a config whose
// `axis` is yaw writes a report and figures that name yaw and never the
// word roll (roll-equivalent, roll motion, ...).
// The figures' text is every matplotlib Text artist of every figure the
// plotting script saves (titles, axis labels, tick labels, legends,
// annotations), collected by a wrapper around Figure.savefig.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <regex>
#include <string>

#include "common/cli.h"

namespace cybercue::experiment {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunCybercue;
using testing::TempDir;
using testing::WriteFile;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// The shipped task file with `axis: yaw` and its relative paths made absolute.
std::string YawConfig() {
  const std::string dir = CYBERCUE_CONFIG_DIR;
  std::string c = ReadFile(dir + "/roll-tracking.yaml");
  c = std::regex_replace(c, std::regex("criterion: criteria/"), "criterion: " + dir + "/criteria/");
  c = std::regex_replace(c, std::regex("platform: platform/"), "platform: " + dir + "/platform/");
  c = std::regex_replace(c, std::regex(": pilots/"), ": " + dir + "/pilots/");
  return "axis: yaw\n" + c;
}

TEST(TaskAxis, YawReportAndFiguresNeverSayRoll) {
  TempDir t;
  WriteFile(t / "yaw.yaml", YawConfig());
  const std::string pilot =
      "{K_v: 1.8, T_L: 0.2, tau_v: 0.28, K_m: 2.0, tau_m: 0.18, omega_nm: 10, zeta_nm: 0.25, "
      "remnant: {K_n: 0.005, T_n: 0.2}}";
  WriteFile(t / "plan.yaml", "conditions: [no-motion, k1-w0.5]\nrepetitions: 1\nsubjects:\n  S1:\n    no-motion: " +
                                 pilot + "\n    k1-w0.5: " + pilot + "\n");
  // The "python" the experiment runs: the script under a savefig that dumps
  // each figure's text first.
  WriteFile(t / "dump.py",
            "import runpy, sys\nimport matplotlib\nmatplotlib.use('Agg')\nimport matplotlib.figure as F\n"
            "import matplotlib.text as T\norig = F.Figure.savefig\nout = open(sys.argv[2] + '/figure_texts.txt', 'w')\n"
            "def savefig(self, *a, **k):\n    for x in self.findobj(T.Text):\n        out.write(x.get_text() + '\\n')\n"
            "    out.flush()\n    return orig(self, *a, **k)\nF.Figure.savefig = savefig\n"
            "sys.argv = sys.argv[1:]\nrunpy.run_path(sys.argv[0], run_name='__main__')\n");
  WriteFile(t / "python", "#!/bin/sh\nexec /usr/bin/python3 " + (t / "dump.py") + " \"$@\"\n");
  fs::permissions(t / "python", fs::perms::owner_all);
  const auto e = RunCybercue("experiment --plan " + (t / "plan.yaml") + " --config " + (t / "yaw.yaml") + " --out " +
                             (t / "out") + " --progress 0 --python " + (t / "python"));
  ASSERT_EQ(e.exit_code, 0) << e.out;
  ASSERT_NE(e.out.find("figures/*.png"), std::string::npos) << "figures not drawn: " << e.out;
  const std::string report = Lower(ReadFile(t / "out/report.md"));
  const std::string figures = Lower(ReadFile(t / "out/figure_texts.txt"));
  ASSERT_GT(figures.size(), 100u) << "no figure text collected";
  // The word, not the letters ("controlled" has them).
  const std::regex roll("\\broll");
  EXPECT_FALSE(std::regex_search(report, roll)) << report;
  EXPECT_FALSE(std::regex_search(figures, roll)) << figures;
  EXPECT_NE(report.find("axis: yaw"), std::string::npos) << report;
  EXPECT_NE(figures.find("yaw"), std::string::npos) << figures;
  // The axis travels with the output folder (the figures' source).
  EXPECT_NE(ReadFile(t / "out/criterion.json").find("\"axis\": \"yaw\""), std::string::npos);
}

TEST(TaskAxis, UnknownAxisIsOneLine) {
  TempDir t;
  WriteFile(t / "bad.yaml", std::regex_replace(YawConfig(), std::regex("axis: yaw"), "axis: heave"));
  const auto r =
      RunCybercue("simulate --condition no-motion --config " + (t / "bad.yaml") + " --out " + (t / "run.csv"));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("bad.yaml:1: key 'axis': expected roll, pitch or yaw, got 'heave'"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(t / "run.csv"));
}

}  // namespace
}  // namespace cybercue::experiment
