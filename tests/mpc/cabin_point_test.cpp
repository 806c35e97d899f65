// The MPC models the specific force where the pilot sits (the chain file's
// pilot_reference_point.cabin): its own perceived simulator motion must match
// what the exact kinematics give at that point (cueing/simulator_cue.h, then
// the same perception models), and match it better than the same poses seen
// at the platform origin, where a model without the lever arm would put it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "cybercue/config/chain_file.h"
#include "cybercue/cueing/perception.h"
#include "cybercue/cueing/simulator_cue.h"
#include "cybercue/error.h"
#include "cybercue/mpc/mpc.h"
#include "cybercue/washout/chain.h"

namespace cybercue::mpc {
namespace {

constexpr double kDt = 0.01;
const std::string kConfig = CYBERCUE_CONFIG_DIR;

double Rms(const std::vector<double>& a, const std::vector<double>& b, size_t from) {
  double s = 0.0;
  for (size_t k = from; k < a.size(); ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s / static_cast<double>(a.size() - from));
}

TEST(MpcCabinPoint, ModelledPerceptionIsTheExactCueAtThePilotsPoint) {
  // The model is linearised about level and rest, and its cue of tick k is
  // the held acceleration over the tick where the exact one is a central
  // difference: a few per cent of the signal on these gentle inputs.
  constexpr double kTol = 0.10;  // RMS model error / RMS signal, fy and p
  RegisterMpcChainType();
  const washout::ChainSpec spec = config::LoadChainSpec(kConfig + "/washout/mpc.yaml");
  ASSERT_EQ(spec.cabin_point.z(), -1.0) << "the shipped chain puts the pilot 1 m above the platform origin";
  washout::WashoutChain chain(spec, kDt);
  const MpcPlanner* planner = PlannerOf(chain);
  ASSERT_NE(planner, nullptr);

  // Roll rate at 1.5 and 4 rad/s (the MPC cues both: docs/cueing-mpc.md,
  // OMCT), 12 s; coordinated (fy 0).
  const int n = 1200;
  std::vector<washout::Pose> poses;
  std::array<std::vector<double>, 6> model;
  for (int k = 0; k < n; ++k) {
    const double t = k * kDt;
    washout::AircraftMotion m;
    m.p = 0.03 * std::sin(1.5 * t) + 0.01 * std::sin(4.0 * t);
    m.phi = -0.03 / 1.5 * std::cos(1.5 * t) - 0.01 / 4.0 * std::cos(4.0 * t);
    m.p_dot = 0.045 * std::cos(1.5 * t) + 0.04 * std::cos(4.0 * t);
    poses.push_back(chain.Step(m));
    const auto y = planner->perceived_sim();
    for (int a = 0; a < 6; ++a) model[static_cast<size_t>(a)].push_back(y(a));
  }
  const auto perc = cueing::LoadPerceptionFile(kConfig + "/perception/telban-cardullo-2005.yaml");
  auto perceive_at = [&](const Eigen::Vector3d& point) {
    const auto cue = cueing::CueTrajectory(poses, point, kDt);
    std::array<std::vector<double>, 6> raw;
    for (const auto& c : cue)
      for (int a = 0; a < 6; ++a) raw[static_cast<size_t>(a)].push_back(c[a]);
    return cueing::Perceive(perc, {&raw[0], &raw[1], &raw[2], &raw[3], &raw[4], &raw[5]}, kDt, washout::Hold::kZoh);
  };
  const auto at_pilot = perceive_at(spec.cabin_point);
  const auto at_origin = perceive_at(Eigen::Vector3d::Zero());
  const size_t from = 200;  // after the start-up transient
  const std::vector<double> zero(n, 0.0);
  for (const int a : {1, 3}) {  // fy, p
    const auto& y = model[static_cast<size_t>(a)];
    const double signal = Rms(at_pilot[static_cast<size_t>(a)], zero, from);
    ASSERT_GT(signal, 1e-4) << "axis " << a << " not cued";
    const double err = Rms(y, at_pilot[static_cast<size_t>(a)], from);
    EXPECT_LT(err, kTol * signal) << "axis " << a << ": model " << err << " against signal " << signal;
    if (a == 1) {
      // The lever arm is what the origin's view lacks: the model is closer to
      // the pilot's point than to the origin by a clear margin.
      const double err_origin = Rms(y, at_origin[1], from);
      EXPECT_LT(2.0 * err, err_origin) << "pilot " << err << ", origin " << err_origin;
    }
  }
}

TEST(MpcCabinPoint, AnAircraftPointIsRefusedNamingTheKey) {
  RegisterMpcChainType();
  const std::string f = testing::TempDir() + "mpc-aircraft-point.yaml";
  {
    std::ofstream o(f);
    o << "type: mpc\nplatform: " << kConfig << "/platform/simona.yaml\nperception: " << kConfig
      << "/perception/telban-cardullo-2005.yaml\npilot_reference_point: {aircraft: [1, 0, 0], cabin: [0, 0, -1]}\n";
  }
  try {
    config::LoadChainSpec(f);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(f), std::string::npos) << m;
    EXPECT_NE(m.find("pilot_reference_point.aircraft"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace cybercue::mpc
