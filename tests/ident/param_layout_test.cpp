// ident::ParamLayout, the one place of the identifier's parameter order:
// pack/unpack round trips for both models, and every position
// checked against the parameter's name (a field-by-name table written out
// here, not derived from the layout).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "cybercue/ident/param_layout.h"

namespace cybercue::ident {
namespace {

// Distinct values, so a swapped position cannot go unnoticed.
pilot::PilotParams Distinct() {
  pilot::PilotParams p;
  p.K_v = 1.1;
  p.T_L = 0.22;
  p.tau_v = 0.33;
  p.K_m = 4.4;
  p.tau_m = 0.155;
  p.omega_nm = 6.6;
  p.zeta_nm = 0.77;
  return p;
}

// Field by name, written independently of the layout.
std::map<std::string, double> ByName(const pilot::PilotParams& p) {
  return {{"K_v", p.K_v},     {"T_L", p.T_L},           {"tau_v", p.tau_v},    {"K_m", p.K_m},
          {"tau_m", p.tau_m}, {"omega_nm", p.omega_nm}, {"zeta_nm", p.zeta_nm}};
}

struct Case {
  bool motion;
  std::vector<std::string> free, nonlinear;
};

void PrintTo(const Case& c, std::ostream* os) { *os << (c.motion ? "multimodal" : "visual"); }

class Layout : public ::testing::TestWithParam<Case> {};

TEST_P(Layout, NamesAreTheModelsFreeParametersInOrder) {
  const ParamLayout lay(GetParam().motion);
  EXPECT_EQ(lay.Names(), GetParam().free);
  EXPECT_EQ(lay.size(), static_cast<int>(GetParam().free.size()));
  std::vector<std::string> nl;
  for (int i : lay.nonlinear()) nl.emplace_back(kParamNames[static_cast<size_t>(i)]);
  EXPECT_EQ(nl, GetParam().nonlinear);
  for (int i = 0; i < kNumParams; ++i) {
    const std::string name = kParamNames[static_cast<size_t>(i)];
    const bool listed = std::find(GetParam().free.begin(), GetParam().free.end(), name) != GetParam().free.end();
    EXPECT_EQ(lay.IsFree(i), listed) << name;
  }
}

TEST_P(Layout, PackPutsEveryValueAtItsNamesPosition) {
  const ParamLayout lay(GetParam().motion);
  const auto p = Distinct();
  const auto by = ByName(p);
  const std::vector<double> x = lay.Pack(p);
  ASSERT_EQ(x.size(), GetParam().free.size());
  for (size_t i = 0; i < x.size(); ++i) EXPECT_EQ(x[i], by.at(GetParam().free[i])) << GetParam().free[i];
  const std::vector<double> xn = lay.PackNonlinear(p);
  ASSERT_EQ(xn.size(), GetParam().nonlinear.size());
  for (size_t i = 0; i < xn.size(); ++i) EXPECT_EQ(xn[i], by.at(GetParam().nonlinear[i])) << GetParam().nonlinear[i];
}

TEST_P(Layout, UnpackInvertsPackAndZeroesFixedParameters) {
  const ParamLayout lay(GetParam().motion);
  const auto p = Distinct();
  const auto q = lay.Unpack(lay.Pack(p));
  const auto bp = ByName(p), bq = ByName(q);
  for (const auto& [name, v] : bp) {
    const bool free = std::find(GetParam().free.begin(), GetParam().free.end(), name) != GetParam().free.end();
    EXPECT_EQ(bq.at(name), free ? v : 0.0) << name;  // the visual model has K_m = tau_m = 0
  }
  // And Pack(Unpack(x)) == x for any vector.
  std::vector<double> x(static_cast<size_t>(lay.size()));
  for (size_t i = 0; i < x.size(); ++i) x[i] = 0.5 + static_cast<double>(i);
  EXPECT_EQ(lay.Pack(lay.Unpack(x)), x);
}

TEST_P(Layout, BoundsFollowTheNames) {
  const ParamLayout lay(GetParam().motion);
  Bounds b;
  for (int i = 0; i < kNumParams; ++i) {
    b.lo[static_cast<size_t>(i)] = -1.0 - i;
    b.hi[static_cast<size_t>(i)] = 10.0 + i;
  }
  const auto lo = lay.Lower(b), hi = lay.Upper(b);
  for (size_t i = 0; i < GetParam().free.size(); ++i) {
    const auto it = std::find(kParamNames.begin(), kParamNames.end(), GetParam().free[i]);
    const auto idx = static_cast<size_t>(it - kParamNames.begin());
    EXPECT_EQ(lo[i], b.lo[idx]) << GetParam().free[i];
    EXPECT_EQ(hi[i], b.hi[idx]) << GetParam().free[i];
    EXPECT_EQ(lay.Position(static_cast<int>(idx)), static_cast<int>(i));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Models, Layout,
    ::testing::Values(Case{true,
                           {"K_v", "T_L", "tau_v", "K_m", "tau_m", "omega_nm", "zeta_nm"},
                           {"tau_v", "tau_m", "omega_nm", "zeta_nm"}},
                      Case{false, {"K_v", "T_L", "tau_v", "omega_nm", "zeta_nm"}, {"tau_v", "omega_nm", "zeta_nm"}}),
    [](const auto& info) { return info.param.motion ? std::string("multimodal") : std::string("visual"); });

TEST(ParamArray, ToArrayFromArrayRoundTripInTheNamesOrder) {
  const auto p = Distinct();
  const auto a = ToArray(p);
  const auto by = ByName(p);
  for (int i = 0; i < kNumParams; ++i) EXPECT_EQ(a[static_cast<size_t>(i)], by.at(kParamNames[static_cast<size_t>(i)]));
  EXPECT_EQ(ToArray(FromArray(a)), a);
}

}  // namespace
}  // namespace cybercue::ident
