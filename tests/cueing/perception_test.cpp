// The perception models (cueing/perception.h) and their shipped files:
// each model's simulated frequency response (a sine through the discretised
// filter, fitted after the transient) against its transfer function written
// out here from the file's numbers with std::complex, not from the
// polynomials the code builds.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <tuple>
#include <vector>

#include "common/cli.h"
#include "cybercue/cueing/omct.h"
#include "cybercue/cueing/perception.h"
#include "cybercue/error.h"
#include "cybercue/units.h"

namespace cybercue::cueing {
namespace {

using C = std::complex<double>;
constexpr double kDt = 0.001;
// A sine through a first-order-hold filter: the gain error of the samples'
// linear interpolant, about (w dt)^2/12, is below 1e-5 up to 10 rad/s at
// dt = 1 ms; the fit is exact for whole cycles.
constexpr double kGainTol = 2e-4;  // relative
constexpr double kPhaseTolDeg = 0.05;

std::string Config(const std::string& rel) { return std::string(CYBERCUE_CONFIG_DIR) + "/" + rel; }

// The transfer functions of the papers, from the file's numbers.
C Closed(const PerceptionModel& m, bool canal, double w) {
  const C s(0.0, w);
  if (!canal) {
    const auto& o = m.otoliths;
    return o.k * (o.tau_a * s + 1.0) / ((o.tau_l * s + 1.0) * (o.tau_s * s + 1.0));
  }
  const auto& c = m.canals;
  if (c.model == "hosman")  // Hsc on angular acceleration s w, times the normalisation gain
    return c.gain * s * (c.tau_n * s + 1.0) / ((c.tau_1 * s + 1.0) * (c.tau_2 * s + 1.0));
  return c.tau_l * c.tau_a * s * s / ((c.tau_l * s + 1.0) * (c.tau_a * s + 1.0) * (c.tau_s * s + 1.0));
}

using Param = std::tuple<std::string, bool, double>;  // file, canal?, omega
class PerceptionResponseTest : public ::testing::TestWithParam<Param> {};

TEST_P(PerceptionResponseTest, SimulatedResponseIsTheTransferFunction) {
  const auto [file, canal, w] = GetParam();
  const auto m = LoadPerceptionFile(Config("perception/" + file));
  // Long enough for the slowest pole (tau_a = 80 s) to die out: 8 tau.
  const double slow = canal ? std::max({m.canals.tau_a, m.canals.tau_1, m.canals.tau_l}) : m.otoliths.tau_l;
  const double period = 2 * kPi / w;
  const double settle = std::ceil(8 * slow / period) * period;
  const double window = std::ceil(std::max(5.0, 2 * period) / period) * period;
  const auto n = static_cast<size_t>(std::llround((settle + window) / kDt));
  std::vector<double> u(n);
  for (size_t k = 0; k < n; ++k) u[k] = std::sin(w * static_cast<double>(k) * kDt);
  const std::vector<double> zero(n, 0.0);
  std::array<const std::vector<double>*, 6> in{&zero, &zero, &zero, &zero, &zero, &zero};
  in[canal ? 3 : 0] = &u;
  const auto out = Perceive(m, in, kDt, washout::Hold::kLinear);
  const auto first = static_cast<size_t>(std::llround(settle / kDt));
  std::vector<double> t, y, x;
  for (size_t k = first; k < n; ++k) {
    t.push_back(static_cast<double>(k) * kDt);
    y.push_back(out[canal ? 3 : 0][k]);
    x.push_back(u[k]);
  }
  const C got = SineFit(t, y, w) / SineFit(t, x, w);
  const C want = Closed(m, canal, w);
  EXPECT_NEAR(std::abs(got) / std::abs(want), 1.0, kGainTol) << file << " w " << w;
  EXPECT_NEAR(std::arg(got / want) * kRadToDeg, 0.0, kPhaseTolDeg) << file << " w " << w;
}

INSTANTIATE_TEST_SUITE_P(Shipped, PerceptionResponseTest,
                         ::testing::Combine(::testing::Values("telban-cardullo-2005.yaml", "hosman-1996.yaml"),
                                            ::testing::Bool(), ::testing::Values(0.05, 0.3, 1.0, 3.0, 10.0)),
                         [](const auto& info) {
                           std::string f = std::get<0>(info.param);
                           f = f.substr(0, f.find('-'));
                           char w[32];
                           std::snprintf(w, sizeof w, "%g", std::get<2>(info.param));
                           std::string ws = w;
                           for (auto& ch : ws)
                             if (ch == '.') ch = 'p';
                           return f + (std::get<1>(info.param) ? "_canal_w" : "_otolith_w") + ws;
                         });

// The numbers of the shipped files, as their sources (and the seed) give them.
TEST(PerceptionFileTest, ShippedValues) {
  const auto tc = LoadPerceptionFile(Config("perception/telban-cardullo-2005.yaml"));
  EXPECT_EQ(tc.canals.model, "telban_cardullo");
  EXPECT_EQ(tc.canals.tau_l, 5.73);
  EXPECT_EQ(tc.canals.tau_a, 80.0);
  EXPECT_EQ(tc.canals.tau_s, 0.005);
  EXPECT_EQ(tc.otoliths.k, 0.4);
  EXPECT_EQ(tc.otoliths.tau_a, 10.0);
  EXPECT_EQ(tc.otoliths.tau_l, 5.0);
  EXPECT_EQ(tc.otoliths.tau_s, 0.016);
  EXPECT_NEAR(tc.rotation_threshold[0], 2.0 * kDegToRad, 1e-15);
  EXPECT_EQ(tc.translation_threshold[2], 0.15);
  const auto h = LoadPerceptionFile(Config("perception/hosman-1996.yaml"));
  EXPECT_EQ(h.canals.model, "hosman");
  EXPECT_EQ(h.canals.tau_n, 0.11);
  EXPECT_EQ(h.canals.tau_1, 5.9);
  EXPECT_EQ(h.canals.tau_2, 0.005);
  // Mid-band (1/tau_1 << w << 1/tau_n) the normalised Hosman canal passes the rate.
  EXPECT_NEAR(std::abs(Closed(h, true, 1.5)), 1.0, 0.05);
  EXPECT_NEAR(std::abs(Closed(tc, true, 3.0)), 1.0, 0.02);
  EXPECT_EQ(DefaultPerceptionFile(), Config("perception/telban-cardullo-2005.yaml"));
}

struct BadFile {
  const char* name;
  std::string text;
  std::string expect;
};
void PrintTo(const BadFile& c, std::ostream* os) { *os << c.name; }
class PerceptionBadFileTest : public ::testing::TestWithParam<BadFile> {};

const std::string kThr = "thresholds: {rotation_deg_s: [2, 2, 1.6], translation_m_s2: [0.06, 0.06, 0.15]}\n";
const std::string kOto = "otoliths: {model: telban_cardullo, k: 0.4, tau_a: 10, tau_l: 5, tau_s: 0.016}\n";

TEST_P(PerceptionBadFileTest, OneLineNamingFileAndKey) {
  testing::TempDir d;
  testing::WriteFile(d / "p.yaml", GetParam().text);
  try {
    LoadPerceptionFile(d / "p.yaml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("p.yaml:"), std::string::npos) << msg;
    EXPECT_NE(msg.find(GetParam().expect), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PerceptionBadFileTest,
    ::testing::Values(
        BadFile{"UnknownModel", "name: x\ncanals: {model: steinhausen, tau_l: 1}\n" + kOto + kThr, "steinhausen"},
        BadFile{"NegativeTau",
                "name: x\ncanals: {model: telban_cardullo, tau_l: -5.73, tau_a: 80, tau_s: 0.005}\n" + kOto + kThr,
                "tau_l"},
        BadFile{"UnknownKey",
                "name: x\ncanals: {model: telban_cardullo, tau_l: 5.73, tau_a: 80, tau_s: 0.005, k: 2}\n" + kOto + kThr,
                "k"},
        BadFile{"MissingKey", "name: x\ncanals: {model: telban_cardullo, tau_l: 5.73, tau_a: 80}\n" + kOto + kThr,
                "tau_s"},
        BadFile{"HosmanOtolith",
                "name: x\ncanals: {model: telban_cardullo, tau_l: 5.73, tau_a: 80, tau_s: 0.005}\n"
                "otoliths: {model: hosman, tau_n: 1, tau_1: 2, tau_2: 3}\n" +
                    kThr,
                "otolith model"},
        BadFile{"ThresholdCount",
                "name: x\ncanals: {model: telban_cardullo, tau_l: 5.73, tau_a: 80, tau_s: 0.005}\n" + kOto +
                    "thresholds: {rotation_deg_s: [2, 2], translation_m_s2: [0.06, 0.06, 0.15]}\n",
                "rotation_deg_s"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace cybercue::cueing
