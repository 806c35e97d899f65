// The perceived-motion objective of `cybercue tune` (cueing/tune.h, type
// perceived): its cost against the organs' transfer functions written out
// here with complex numbers from the files' values (canals
// tau_l tau_a s^2 / ((tau_l s + 1)(tau_a s + 1)(tau_s s + 1)), otoliths
// k (tau_a s + 1) / ((tau_l s + 1)(tau_s s + 1))); with a perception model
// that is the identity over the band it equals the raw error
// sum_o |G_co - delta_co|^2 / threshold_o^2; and tuned with the canal model,
// the yaw high-pass break frequency comes out higher than tuned on the raw
// error: the canals do not feel slow rotation, so washing it out costs less.
#include <cmath>
#include <complex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/cli.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/cueing/tune.h"

namespace cybercue::cueing {
namespace {

using C = std::complex<double>;
constexpr double kCostTol = 1e-12;     // relative: the same sum, written out here
constexpr double kIdentityTol = 1e-4;  // relative: the near-identity model vs H = 1 (its 1e6 s time constants)

std::string Cfg(const std::string& rel) { return std::string(CYBERCUE_CONFIG_DIR) + "/" + rel; }

// H = 1 to within 1e-5 at 0.1 rad/s and above (canal 1 - 1/(j w 1e6), lags 1e-7 s).
const char* kNearIdentity =
    "name: near-identity\n"
    "canals: {model: telban_cardullo, tau_l: 1.0e6, tau_a: 1.0e7, tau_s: 1.0e-7}\n"
    "otoliths: {model: telban_cardullo, k: 1.0, tau_a: 1.0, tau_l: 1.0, tau_s: 1.0e-7}\n"
    "thresholds: {rotation_deg_s: [2.0, 2.0, 1.6], translation_m_s2: [0.06, 0.06, 0.15]}\n";

TuneObjective Perceived(const std::string& perception_file, std::vector<Channel> channels) {
  TuneObjective o;
  o.type = ObjectiveType::kPerceived;
  o.channels = std::move(channels);
  o.frequencies = {0.1, 0.5, 2.0};
  o.perception_file = perception_file;
  o.perception = LoadPerceptionFile(perception_file);
  return o;
}

// The organs of a telban_cardullo file at j w, written out.
C Organ(const PerceptionModel& m, int axis, double w) {
  const C s(0.0, w);
  if (axis >= 3) {
    const auto& c = m.canals;
    return c.tau_l * c.tau_a * s * s / ((c.tau_l * s + 1.0) * (c.tau_a * s + 1.0) * (c.tau_s * s + 1.0));
  }
  const auto& o = m.otoliths;
  return o.k * (o.tau_a * s + 1.0) / ((o.tau_l * s + 1.0) * (o.tau_s * s + 1.0));
}
double Threshold(const PerceptionModel& m, int axis) {
  return axis < 3 ? m.translation_threshold[static_cast<size_t>(axis)]
                  : m.rotation_threshold[static_cast<size_t>(axis - 3)];
}

// F written out: mean over (c, w) of sum_o |H_o G_co - H_c delta_co|^2 / thr_o^2,
// with H = 1 when `raw`.
double CostHere(const TuneObjective& o, const washout::ChainSpec& chain, bool raw) {
  double f = 0.0;
  for (const Channel c : o.channels)
    for (const double w : o.frequencies) {
      const auto g = LinearCueResponse(chain, nullptr, c, w);
      const int i = static_cast<int>(c);
      for (int out = 0; out < 6; ++out) {
        const C ho = raw ? C(1.0) : Organ(o.perception, out, w), hi = raw ? C(1.0) : Organ(o.perception, i, w);
        const double e =
            std::abs(ho * g[static_cast<size_t>(out)] - (out == i ? hi : C(0.0))) / Threshold(o.perception, out);
        f += e * e;
      }
    }
  return f / static_cast<double>(o.channels.size() * o.frequencies.size());
}

TEST(TunePerceivedCost, EqualsTheTransferFunctionsWrittenOut) {
  const auto chain = config::LoadChainSpec(Cfg("washout/classical.yaml"));
  const auto platform = config::LoadPlatformConfig(Cfg("platform/simona.yaml"));
  const auto o = Perceived(Cfg("perception/telban-cardullo-2005.yaml"),
                           {Channel::kFx, Channel::kFy, Channel::kFz, Channel::kP, Channel::kQ, Channel::kR});
  std::vector<ChannelPoint> pts;
  const double f = FidelityCost(o, chain, platform, &pts);
  const double here = CostHere(o, chain, false);
  EXPECT_NEAR(f / here, 1.0, kCostTol) << f << " vs " << here;
  ASSERT_EQ(pts.size(), 18u);
  EXPECT_EQ(pts[0].label, "fx@0.1");
  EXPECT_EQ(pts[17].label, "r@2");
  // The perceived error differs from the raw one (the model is not the identity).
  EXPECT_GT(std::abs(f / CostHere(o, chain, true) - 1.0), 0.1);
}

TEST(TunePerceivedCost, IdentityModelGivesTheRawError) {
  testing::TempDir t;
  testing::WriteFile(t / "near-identity.yaml", kNearIdentity);
  const auto chain = config::LoadChainSpec(Cfg("washout/classical.yaml"));
  const auto platform = config::LoadPlatformConfig(Cfg("platform/simona.yaml"));
  const auto o = Perceived(t / "near-identity.yaml",
                           {Channel::kFx, Channel::kFy, Channel::kFz, Channel::kP, Channel::kQ, Channel::kR});
  const double f = FidelityCost(o, chain, platform);
  const double raw = CostHere(o, chain, true);
  EXPECT_NEAR(f / raw, 1.0, kIdentityTol) << f << " vs raw " << raw;
}

// A yaw manoeuvre that needs the whole yaw stroke: two 0.4 rad/s sin^2
// pulses of opposite sign. Tuning scale.r and the yaw high-pass break
// frequency trades cue size against washout under the stroke limit. On the
// raw error every slow error counts in full, so the optimum washes out as
// little as it can; the canals (tau_l 5.73 s) attenuate below about
// 0.2 rad/s, so the perceived optimum washes out faster and keeps more
// scale. Measured: raw 0.046 rad/s (scale 0.44), perceived 0.23 rad/s (0.64).
TEST(TunePerceived, CanalsRaiseTheTunedYawBreakFrequency) {
  testing::TempDir t;
  testing::WriteFile(t / "near-identity.yaml", kNearIdentity);
  std::string csv = "t,fx,fy,fz,p,q,r\n";
  auto pulse = [](double x, double a, double b) {
    return x < a || x > b ? 0.0 : std::pow(std::sin(M_PI * (x - a) / (b - a)), 2);
  };
  for (int k = 0; k <= 1600; ++k) {
    const double x = 0.01 * k;
    char line[96];
    std::snprintf(line, sizeof line, "%.2f,0,0,0,0,0,%.17g\n", x, 0.4 * pulse(x, 0.5, 7.5) - 0.4 * pulse(x, 8.5, 15.5));
    csv += line;
  }
  testing::WriteFile(t / "yaw.csv", csv);
  double omega[2], scale[2];
  const std::string files[2] = {t / "near-identity.yaml", Cfg("perception/telban-cardullo-2005.yaml")};
  for (int m = 0; m < 2; ++m) {
    testing::WriteFile(t / "spec.yaml",
                       "platform: " + Cfg("platform/simona.yaml") + "\nchain: " + Cfg("washout/classical.yaml") +
                           "\nparameters:\n  - {path: scale.r, min: 0.1, max: 1.0}\n"
                           "  - {path: 'yaw.blocks[0].omega', min: 0.02, max: 4.0, log: true}\n"
                           "motion: {aircraft: [" +
                           (t / "yaw.csv") +
                           "]}\n"
                           "objective: {type: perceived, channels: [r], frequencies_rad_s: [0.1, 0.3, 1, 3], "
                           "perception: " +
                           files[m] +
                           "}\n"
                           "search: {global_evals: 40, local_evals: 20, pareto_points: 1}\n");
    const auto spec = LoadTuneSpec(t / "spec.yaml");
    const auto res = RunTune(spec, BuildMotionSet(spec), 1);
    ASSERT_TRUE(res.best.feasible) << files[m];
    EXPECT_GT(res.best.stroke, 0.9 * res.stroke_limit) << files[m] << ": the stroke limit must bind";
    scale[m] = res.best.x[0];
    omega[m] = res.best.x[1];
  }
  std::printf(
      "yaw high-pass tuned on the raw error %.4g rad/s (scale.r %.4g), on the perceived error %.4g rad/s "
      "(scale.r %.4g)\n",
      omega[0], scale[0], omega[1], scale[1]);
  EXPECT_GT(omega[1], 2.0 * omega[0]) << "raw " << omega[0] << " rad/s, perceived " << omega[1] << " rad/s";
  EXPECT_GT(scale[1], scale[0]);
}

// The CLI reports it: tune.json names the objective and the perception file,
// report.md prints the perceived points, and pareto.csv's per-point
// perceived error d_cw (in thresholds) squared and averaged is the row's
// fidelity F, as the objective defines it.
TEST(TunePerceivedCli, ReportsThePerceivedErrorPerPoint) {
  constexpr double kMeanTol = 1e-12;  // relative: shortest round-trip decimals
  testing::TempDir t;
  std::string csv = "t,fx,fy,fz,p,q,r\n";
  for (int k = 0; k <= 400; ++k)
    csv += std::to_string(0.01 * k) + ",0,0,0,0,0," + std::to_string(0.1 * std::sin(0.01 * k)) + "\n";
  testing::WriteFile(t / "yaw.csv", csv);
  const std::string perception = Cfg("perception/telban-cardullo-2005.yaml");
  testing::WriteFile(t / "spec.yaml", "chain: " + Cfg("washout/classical.yaml") +
                                          "\nparameters:\n  - {path: scale.r, min: 0.1, max: 1.0}\n"
                                          "motion: {aircraft: [yaw.csv]}\n"
                                          "objective: {type: perceived, channels: [r, q], frequencies_rad_s: [0.3, 1], "
                                          "perception: " +
                                          perception +
                                          "}\n"
                                          "search: {global_evals: 10, local_evals: 5, pareto_points: 1}\n");
  const auto r =
      testing::RunCybercue("tune --spec " + (t / "spec.yaml") + " --out " + (t / "out") + " --jobs 1 --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string json = testing::ReadFile(t / "out/tune.json");
  EXPECT_NE(json.find("\"objective\": \"perceived\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"perception\": \"" + perception + "\""), std::string::npos) << json;
  EXPECT_NE(testing::ReadFile(t / "out/report.md").find("Perceived points: r@0.3 "), std::string::npos);
  std::istringstream pareto(testing::ReadFile(t / "out/pareto.csv"));
  std::string header, row;
  ASSERT_TRUE(std::getline(pareto, header));
  ASSERT_TRUE(std::getline(pareto, row));
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream ss(l);
    std::string x;
    while (std::getline(ss, x, ',')) v.push_back(x);
    if (!l.empty() && l.back() == ',') v.emplace_back();
    return v;
  };
  const auto names = split(header), values = split(row);
  ASSERT_EQ(names.size(), values.size()) << header << "\n" << row;
  double fidelity = -1.0, sum = 0.0;
  int points = 0;
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "fidelity") fidelity = std::stod(values[i]);
    const std::string suffix = "_perceived_thresholds";
    if (names[i].size() > suffix.size() &&
        names[i].compare(names[i].size() - suffix.size(), suffix.size(), suffix) == 0) {
      const double d = std::stod(values[i]);
      sum += d * d;
      ++points;
    }
  }
  ASSERT_EQ(points, 4);  // r and q at 0.3 and 1 rad/s
  EXPECT_NEAR(sum / points / fidelity, 1.0, kMeanTol) << row;
}

}  // namespace
}  // namespace cybercue::cueing
