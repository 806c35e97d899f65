// Describing functions come from the task's forcing table over the window
// actually used (ident::TaskFrf, ident::EstimateFrf): for runs that hold only
// the measurement window (as labs record them) the estimates are at exactly
// the config's frequencies and equal an independent DFT ratio U/E computed
// here and the simulated pilot's Hpv; a window that is not whole forcing
// periods is refused with one line naming where its start came from.
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "cybercue/error.h"
#include "cybercue/ident/frf.h"
#include "ident_test_support.h"

namespace cybercue::ident {
namespace {

constexpr double kDftRel = 1e-9;    // EstimateFrf's U/E vs the direct DFT here (rounding only)
constexpr double kModelRel = 0.01;  // noise-free 1 kHz pilot vs its Hpv (as frf_test)
constexpr size_t kWindow = 8192;    // samples of the seed's 81.92 s window at 100 Hz

// The run's last kWindow samples; t shifted to start at t0.
RunSignals LastWindow(const RunSignals& r, double t0) {
  RunSignals w;
  w.name = r.name + "-window";
  const size_t b = r.size() - kWindow;
  auto cut = [&](const std::vector<double>& x) { return std::vector<double>(x.begin() + b, x.end()); };
  w.ft = cut(r.ft);
  w.fd = cut(r.fd);
  w.e = cut(r.e);
  w.phi_w = cut(r.phi_w);
  w.u = cut(r.u);
  for (size_t k = 0; k < kWindow; ++k) w.t.push_back(t0 + static_cast<double>(k) * 0.01);
  return w;
}

// X(omega) = sum_k x_k exp(-j omega k dt) over samples [b, end), each term
// from its own cos/sin (no recursion, unlike EstimateFrf's rotation).
std::complex<double> Dft(const std::vector<double>& x, size_t b, double dt, double omega) {
  std::complex<double> s = 0.0;
  for (size_t k = b; k < x.size(); ++k) s += x[k] * std::polar(1.0, -omega * static_cast<double>(k - b) * dt);
  return s;
}

std::vector<double> Sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v;
}

const RunSignals& FullNoMotionRun() {
  static const RunSignals r =
      test::SimulateRun(test::Config(), "no-motion", test::TruePilot("no-motion"), 0.001, 10, 1, false);
  return r;
}

// Window-only records whose clock starts at 0 (a lab's file) or at 8.08 s
// (cut from a 90 s run).
class FrfWindowOnly : public ::testing::TestWithParam<double> {};

TEST_P(FrfWindowOnly, RowsAtTheForcingTableEqualDftAndPilot) {
  const auto cfg = test::Config();
  const auto p = test::TruePilot("no-motion");
  const RunSignals w = LastWindow(FullNoMotionRun(), GetParam());
  const auto pts = TaskFrf({w}, cfg.task, std::nullopt);
  std::vector<double> table = cfg.task.target.omega;
  table.insert(table.end(), cfg.task.disturbance.omega.begin(), cfg.task.disturbance.omega.end());
  table = Sorted(table);
  ASSERT_EQ(pts.size(), table.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(pts[i].omega, table[i]) << i;
    const auto want = Dft(w.u, 0, 0.01, pts[i].omega) / Dft(w.e, 0, 0.01, pts[i].omega);
    EXPECT_LT(std::abs(pts[i].hpv - want) / std::abs(want), kDftRel) << "omega " << pts[i].omega;
    const auto h = pilot::Hpv(p, pts[i].omega);
    EXPECT_LT(std::abs(pts[i].hpv - h) / std::abs(h), kModelRel) << "omega " << pts[i].omega;
  }
  // An explicit start at the first sample is the same window.
  const auto again = TaskFrf({w}, cfg.task, GetParam());
  ASSERT_EQ(again.size(), pts.size());
  for (size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(again[i].hpv, pts[i].hpv);
}

INSTANTIATE_TEST_SUITE_P(Clock, FrfWindowOnly, ::testing::Values(0.0, 8.08));

TEST(FrfWindow, MultimodalWindowOnlyRunAgainstTheTruePilot) {
  const auto cfg = test::Config();
  const auto p = test::TruePilot("one-to-one");
  const RunSignals w = LastWindow(test::SimulateRun(cfg, "one-to-one", p, 0.001, 10, 1, false), 0.0);
  const auto pts = TaskFrf({w}, cfg.task, std::nullopt);
  ASSERT_EQ(pts.size(), 20u);
  int good_v = 0, good_m = 0;
  for (const auto& pt : pts) {
    const auto hv = pilot::Hpv(p, pt.omega), hm = pilot::Hpm(p, pt.omega);
    good_v += std::abs(pt.hpv - hv) / std::abs(hv) < 0.15;
    good_m += std::abs(pt.hpm - hm) / std::abs(hm) < 0.30;
  }
  // The same counts as the full run in frf_test (the window is the same data).
  EXPECT_GE(good_v, 16);
  EXPECT_GE(good_m, 14);
}

std::string RefusalOf(const std::vector<RunSignals>& runs, std::optional<double> start, const task::TaskParams& task) {
  try {
    TaskFrf(runs, task, start);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FrfWindow, WindowOfPartialPeriodsIsRefusedNamingTheFlag) {
  const auto cfg = test::Config();
  const RunSignals& full = FullNoMotionRun();
  // 3 s .. 90 s is 87 s: 1.06 periods of the 81.92 s forcing.
  const std::string m = RefusalOf({full}, 3.0, cfg.task);
  EXPECT_NE(m.find(full.name), std::string::npos) << m;
  EXPECT_NE(m.find("--window-start 3"), std::string::npos) << m;
  EXPECT_NE(m.find("81.92"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  // One second into a window-only record.
  const std::string m2 = RefusalOf({LastWindow(full, 0.0)}, 1.0, cfg.task);
  EXPECT_NE(m2.find("--window-start 1"), std::string::npos) << m2;
}

TEST(FrfWindow, ConfigWindowNotWholePeriodsIsRefusedNamingTheKey) {
  auto cfg = test::Config();
  cfg.task.window = 80.0;  // the last 80 s: not a multiple of 81.92 s
  const std::string m = RefusalOf({FullNoMotionRun()}, std::nullopt, cfg.task);
  EXPECT_NE(m.find("measurement_window_s"), std::string::npos) << m;
}

TEST(FrfWindow, RunShorterThanTheWindowIsRefused) {
  const auto cfg = test::Config();
  RunSignals w = LastWindow(FullNoMotionRun(), 0.0);
  for (auto* c : {&w.t, &w.ft, &w.fd, &w.e, &w.phi_w, &w.u}) c->resize(5000);
  const std::string m = RefusalOf({w}, std::nullopt, cfg.task);
  EXPECT_NE(m.find(w.name), std::string::npos) << m;
  EXPECT_NE(m.find("measurement_window_s"), std::string::npos) << m;
}

TEST(FrfWindow, NoForcingTableIsRefused) {
  const auto cfg = test::Config();
  const Data d = PrepareData({FullNoMotionRun()}, Options{});
  EXPECT_THROW(EstimateFrf(d, {}, cfg.task.disturbance.omega), InputError);
  EXPECT_THROW(EstimateFrf(d, cfg.task.target.omega, {}), InputError);
}

// Why the table and never the data: over a shifted window (87 s) the DFT
// peaks of ft are at the window's bins, not at the forcing frequencies.
TEST(FrfWindow, PeaksOfAShiftedWindowAreNotTheForcingFrequencies) {
  const auto cfg = test::Config();
  Options o;
  o.window_start = 3.0;
  const Data d = PrepareData({FullNoMotionRun()}, o);
  const auto peaks = DetectForcingFrequencies(d, d.ft);
  int on_table = 0;
  for (double w : peaks)
    for (double f : cfg.task.target.omega) on_table += std::abs(w - f) < 1e-6;
  EXPECT_LT(on_table, 10);
}

}  // namespace
}  // namespace cybercue::ident
