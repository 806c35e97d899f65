#include "cybercue/ident/param_layout.h"

namespace cybercue::ident {

std::array<double, kNumParams> ToArray(const pilot::PilotParams& p) {
  return {p.K_v, p.T_L, p.tau_v, p.K_m, p.tau_m, p.omega_nm, p.zeta_nm};
}

pilot::PilotParams FromArray(const std::array<double, kNumParams>& a) {
  pilot::PilotParams p;
  p.K_v = a[kKv];
  p.T_L = a[kTL];
  p.tau_v = a[kTauV];
  p.K_m = a[kKm];
  p.tau_m = a[kTauM];
  p.omega_nm = a[kOmegaNm];
  p.zeta_nm = a[kZetaNm];
  return p;
}

ParamLayout::ParamLayout(bool motion) : motion_(motion) {
  if (motion) {
    free_ = {kKv, kTL, kTauV, kKm, kTauM, kOmegaNm, kZetaNm};
    nonlinear_ = {kTauV, kTauM, kOmegaNm, kZetaNm};
  } else {
    free_ = {kKv, kTL, kTauV, kOmegaNm, kZetaNm};
    nonlinear_ = {kTauV, kOmegaNm, kZetaNm};
  }
  position_.fill(-1);
  nonlinear_position_.fill(-1);
  for (size_t i = 0; i < free_.size(); ++i) position_[static_cast<size_t>(free_[i])] = static_cast<int>(i);
  for (size_t i = 0; i < nonlinear_.size(); ++i)
    nonlinear_position_[static_cast<size_t>(nonlinear_[i])] = static_cast<int>(i);
}

std::vector<std::string> ParamLayout::Names() const {
  std::vector<std::string> n;
  for (int i : free_) n.emplace_back(kParamNames[static_cast<size_t>(i)]);
  return n;
}

std::vector<double> ParamLayout::Pack(const pilot::PilotParams& p) const { return Select(ToArray(p), free_); }

std::vector<double> ParamLayout::PackNonlinear(const pilot::PilotParams& p) const {
  return Select(ToArray(p), nonlinear_);
}

pilot::PilotParams ParamLayout::Unpack(const std::vector<double>& x) const {
  std::array<double, kNumParams> a{};
  for (size_t i = 0; i < free_.size(); ++i) a[static_cast<size_t>(free_[i])] = x[i];
  pilot::PilotParams p = FromArray(a);
  return p;
}

std::vector<double> ParamLayout::Select(const std::array<double, kNumParams>& a, const std::vector<int>& idx) {
  std::vector<double> out;
  out.reserve(idx.size());
  for (int i : idx) out.push_back(a[static_cast<size_t>(i)]);
  return out;
}

}  // namespace cybercue::ident
