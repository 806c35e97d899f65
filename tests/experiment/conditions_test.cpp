// Conditions beyond washouts: the shipped controlled-elements plan (three
// controlled elements x {no motion, (1, 0.5)}, two simulated subjects) run
// with `cybercue experiment`, checked against what does not come from the
// experiment's code:
//   - the element each condition flew, from its run files: z = phi - fd
//     (fd is the roll-equivalent disturbance, the steady-state response to the
//     pre-shaped one) obeys the plan's Hc exactly discretised for the stick's
//     zero-order hold, sample by sample over the window: 1/(tau s + 1):
//     z[k+1] = a z[k] + (1 - a) u[k], a = e^(-T/tau); K/s: z[k+1] - z[k] =
//     K T u[k]; K/s^2: z[k+1] - 2 z[k] + z[k-1] = K T^2 (u[k] + u[k-1])/2
//     (the integrators' free responses, constant and linear, drop out of the
//     differences; the lag's has decayed);
//   - McRuer's crossover model: on the integrators the open loop
//     Hc (Hpv + Hpm Hw) of the identified pilots (ident.json) crosses 0 dB
//     where the plan's pilots put it (analytic), and the crossover frequencies
//     of the two integrators are alike although their gains differ (2/s vs
//     4/s^2): the pilots' gain and lead compensate the element; on the gain
//     element the Fig. 4 structure, which has no lag, stays below 0 dB.
// And a display gain: the same pilot flying a display that shows 2 e
// is identified (on the recorded e) with twice its K_v; and a condition's own
// forcing table (Table 1 with target and disturbance swapped) is the one flown
// and analysed.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/cli.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/pilot/pilot_model.h"

namespace cybercue::experiment {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunCybercue;
using testing::TempDir;
using testing::WriteFile;
using C = std::complex<double>;

constexpr double kDt = 0.01;                 // s, the shipped config's sample period
constexpr size_t kWindow = 8192;             // samples of the measurement window
constexpr double kElementTolRel = 1e-4;      // RMS residual of the element's difference equation, relative
constexpr double kCrossoverTolRel = 0.15;    // identified crossover vs the analytic one (two runs per unit)
constexpr double kCrossoverAlikeRel = 0.35;  // single vs double integrator crossover
constexpr double kDisplayTolRel = 0.05;      // identified K_v ratio vs the display gain

std::string PlanFile() { return std::string(CYBERCUE_CONFIG_DIR) + "/experiments/controlled-elements.yaml"; }

C Poly(const std::vector<double>& c, C s) {
  C v = 0;
  for (double x : c) v = v * s + x;
  return v;
}

// The frequency at which |L| crosses 1 downwards, interpolated in log-log
// between the two forcing frequencies around it; NaN if it never does.
double Crossover(const std::vector<double>& w, const std::vector<C>& L) {
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const double a = std::log(std::abs(L[i])), b = std::log(std::abs(L[i + 1]));
    if (a >= 0 && b < 0) return std::exp(std::log(w[i]) + (std::log(w[i + 1]) - std::log(w[i])) * a / (a - b));
  }
  return std::nan("");
}

pilot::PilotParams PilotOf(const YAML::Node& n) {
  pilot::PilotParams p;
  p.K_v = n["K_v"].as<double>();
  p.T_L = n["T_L"].as<double>();
  p.tau_v = n["tau_v"].as<double>();
  p.K_m = n["K_m"].as<double>();
  p.tau_m = n["tau_m"].as<double>();
  p.omega_nm = n["omega_nm"].as<double>();
  p.zeta_nm = n["zeta_nm"].as<double>();
  return p;
}

TEST(PlanConditions, ControlledElementsByMotion) {
  TempDir t;
  const auto e =
      RunCybercue("experiment --plan " + PlanFile() + " --out " + (t / "out") + " --no-figures --progress 0");
  ASSERT_EQ(e.exit_code, 0) << e.out;
  const YAML::Node plan = YAML::LoadFile(PlanFile());
  const YAML::Node crit = YAML::LoadFile(t / "out/criterion.json");
  ASSERT_EQ(crit["conditions"].size(), 6u);
  std::map<std::string, double> crossover;  // condition -> mean measured crossover, rad/s
  for (const auto& c : plan["conditions"]) {
    const std::string name = c["name"].as<std::string>();
    const auto num = c["controlled_element"]["num"].as<std::vector<double>>();
    const auto den = c["controlled_element"]["den"].as<std::vector<double>>();
    const bool motion = c["washout"].as<std::string>() != "no-motion";
    auto Hc = [&](double w) { return Poly(num, C(0, w)) / Poly(den, C(0, w)); };
    auto Hw = [&](double w) { return motion ? C(0, w) / (C(0, w) + 0.5) : C(0); };  // (1, 0.5): s/(s + 0.5)
    for (const auto& s : plan["subjects"]) {
      const std::string subject = s.first.as<std::string>();
      const std::string dir = t / ("out/units/" + subject + "/" + name);
      const pilot::PilotParams truth = PilotOf(s.second[name]);
      const YAML::Node id = YAML::LoadFile(dir + "/ident.json");
      pilot::PilotParams fit = PilotOf(id["parameters"]);
      std::vector<double> w_all;
      std::vector<C> L_meas, L_true;
      for (int i = 0; i <= 400; ++i) {  // 0.3 .. 30 rad/s, log spaced
        const double w = 0.3 * std::pow(100.0, i / 400.0);
        w_all.push_back(w);
        auto loop = [&](const pilot::PilotParams& p) {
          return Hc(w) * (pilot::Hpv(p, w) + (motion ? pilot::Hpm(p, w) : C(0)) * Hw(w));
        };
        L_meas.push_back(loop(fit));
        L_true.push_back(loop(truth));
      }
      {
        const io::RunData run = io::ReadRunCsv(dir + "/rep1.csv");
        const size_t b = run.size() - kWindow;
        auto z = [&](size_t k) { return run.phi[k] - run.fd[k]; };
        const double K = num[0];
        double rss = 0, rhs2 = 0;
        for (size_t k = b + 1; k + 1 < run.size(); ++k) {
          double lhs, rhs;
          if (den.size() == 2 && den[1] != 0) {  // K/(tau s + 1)
            const double a = std::exp(-kDt / den[0]);
            lhs = z(k + 1) - a * z(k);
            rhs = (1 - a) * K * run.u[k];
          } else if (den.size() == 2) {  // K/s
            lhs = z(k + 1) - z(k);
            rhs = K * kDt * run.u[k];
          } else {  // K/s^2
            lhs = z(k + 1) - 2 * z(k) + z(k - 1);
            rhs = K * kDt * kDt * (run.u[k] + run.u[k - 1]) / 2;
          }
          rss += (lhs - rhs) * (lhs - rhs);
          rhs2 += rhs * rhs;
        }
        EXPECT_LT(std::sqrt(rss / rhs2), kElementTolRel) << subject << "/" << name << ": the runs do not obey Hc";
      }
      const double wc_true = Crossover(w_all, L_true), wc_meas = Crossover(w_all, L_meas);
      if (name.rfind("gain", 0) == 0) {
        // No crossover: a low-gain pilot without lag on a gain element.
        EXPECT_TRUE(std::isnan(wc_true)) << name;
        continue;
      }
      ASSERT_FALSE(std::isnan(wc_true)) << name;
      EXPECT_NEAR(wc_meas / wc_true, 1.0, kCrossoverTolRel)
          << subject << "/" << name << ": measured " << wc_meas << " rad/s, analytic " << wc_true;
      crossover[name] += wc_meas / static_cast<double>(plan["subjects"].size());
    }
    // criterion.json carries the element for the figures.
    bool listed = false;
    for (const auto& cc : crit["conditions"])
      listed |= cc["name"].as<std::string>() == name && cc["controlled_element"].IsDefined();
    EXPECT_TRUE(listed) << name;
  }
  // Crossover model: the integrators' crossovers are alike.
  for (const char* m : {"", "-motion"})
    EXPECT_NEAR(crossover[std::string("double") + m] / crossover[std::string("single") + m], 1.0, kCrossoverAlikeRel);
  // The report lists the conditions with their elements.
  const std::string report = ReadFile(t / "out/report.md");
  EXPECT_NE(report.find("| double-motion | 1 | 0.5 | 4 / s^2 |"), std::string::npos) << report;
}

TEST(PlanConditions, DisplayGainAndForcing) {
  TempDir t;
  const std::string pilot =
      "{K_v: 0.6, T_L: 0.2, tau_v: 0.25, K_m: 0, tau_m: 0.18, omega_nm: 10, zeta_nm: 0.5, "
      "remnant: {K_n: 0.002, T_n: 0.2}}";
  WriteFile(t / "plan.yaml",
            "repetitions: 1\nconditions:\n"
            "  - {name: d1, washout: no-motion, controlled_element: {num: [1], den: [1, 0]}}\n"
            "  - {name: d2, washout: no-motion, controlled_element: {num: [1], den: [1, 0]}, display: {gain: 2}}\n"
            // Table 1 with target and disturbance swapped.
            "  - name: d3\n    washout: no-motion\n    controlled_element: {num: [1], den: [1, 0]}\n"
            "    forcing:\n"
            "      target: {n: [5, 11, 23, 37, 51, 71, 101, 137, 171, 226], amplitude_deg: [0.672, 0.508, 0.253, "
            "0.129, 0.078, 0.048, 0.030, 0.022, 0.018, 0.015], phase_rad: [-0.269, 4.016, -0.806, 4.938, 5.442, "
            "2.274, 1.636, 2.973, 3.429, 3.486]}\n"
            "      disturbance: {n: [6, 13, 27, 41, 53, 73, 103, 139, 194, 229], amplitude_deg: [0.698, 0.489, "
            "0.220, 0.119, 0.080, 0.049, 0.031, 0.023, 0.018, 0.016], phase_rad: [1.288, 6.089, 5.507, 1.734, "
            "2.019, 0.441, 5.175, 3.415, 1.066, 3.479]}\n"
            "subjects:\n  S1:\n    d1: " +
                pilot + "\n    d2: " + pilot + "\n    d3: " + pilot + "\n");
  const auto e =
      RunCybercue("experiment --plan " + (t / "plan.yaml") + " --out " + (t / "out") + " --no-figures --progress 0");
  ASSERT_EQ(e.exit_code, 0) << e.out;
  const YAML::Node a = YAML::LoadFile(t / "out/units/S1/d1/ident.json");
  const YAML::Node b = YAML::LoadFile(t / "out/units/S1/d2/ident.json");
  EXPECT_NEAR(b["parameters"]["K_v"].as<double>() / a["parameters"]["K_v"].as<double>(), 2.0, 2.0 * kDisplayTolRel);
  // The condition's forcing was flown (the describing functions refuse runs
  // flown with another table) and analysed: frf.csv's target rows are at its
  // target lines, n = 5, 11, ... of 2 pi/81.92 s.
  {
    std::istringstream in(ReadFile(t / "out/units/S1/d3/frf.csv"));
    std::string line;
    std::getline(in, line);
    std::vector<double> target;
    while (std::getline(in, line))
      if (line.find(",1,") != std::string::npos) target.push_back(std::stod(line.substr(0, line.find(','))));
    ASSERT_EQ(target.size(), 10u);
    EXPECT_NEAR(target[0], 5 * 2 * std::numbers::pi / 81.92, 1e-7);  // frf.csv: 10 digits
    EXPECT_NEAR(target[9], 226 * 2 * std::numbers::pi / 81.92, 1e-7);
    const YAML::Node c = YAML::LoadFile(t / "out/units/S1/d3/ident.json");
    EXPECT_FALSE(c["quality"]["flagged"].as<bool>());
  }
  // The lead and delays are the pilot's, whatever the display's gain.
  EXPECT_NEAR(b["parameters"]["T_L"].as<double>(), a["parameters"]["T_L"].as<double>(),
              3 * b["std_errors"]["T_L"].as<double>());
}

}  // namespace
}  // namespace cybercue::experiment
