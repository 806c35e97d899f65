#pragma once
// The identifier's parameters and their order, in one place: the names, the
// physical bounds, which parameters each model has free, and the mapping
// between pilot::PilotParams and the optimisers' vectors.
//
// Canonical order (every array indexed by ParamIndex):
//   K_v, T_L, tau_v, K_m, tau_m, omega_nm, zeta_nm   (units -, s, s, -, s, rad/s, -)
// A model's free parameters, in that order, make the "full" vector of the
// polish stage:
//   multimodal: K_v, T_L, tau_v, K_m, tau_m, omega_nm, zeta_nm   (7)
//   visual:     K_v, T_L, tau_v, omega_nm, zeta_nm               (5; K_m = tau_m = 0)
// The "nonlinear" vector of the variable-projection search holds the free
// parameters the model output is nonlinear in (the gains K_v, K_v T_L, K_m
// are solved by least squares inside it):
//   multimodal: tau_v, tau_m, omega_nm, zeta_nm   (4)
//   visual:     tau_v, omega_nm, zeta_nm          (3)
// Offline only (allocates).
#include <array>
#include <string>
#include <vector>

#include "cybercue/pilot/pilot_model.h"

namespace cybercue::ident {

inline constexpr int kNumParams = 7;
inline constexpr std::array<const char*, kNumParams> kParamNames = {"K_v",   "T_L",      "tau_v",  "K_m",
                                                                    "tau_m", "omega_nm", "zeta_nm"};
inline constexpr std::array<const char*, kNumParams> kParamUnits = {"-", "s", "s", "-", "s", "rad/s", "-"};
enum ParamIndex { kKv = 0, kTL, kTauV, kKm, kTauM, kOmegaNm, kZetaNm };

struct Bounds {
  // Physical ranges (units: -, s, s, -, s, rad/s, -); see docs/identification.md.
  std::array<double, kNumParams> lo = {0.001, 0.0, 0.05, 0.0, 0.02, 4.0, 0.02};
  std::array<double, kNumParams> hi = {20.0, 5.0, 0.60, 20.0, 0.60, 30.0, 1.5};
};

// PilotParams <-> canonical array (the remnant is not a model parameter:
// FromArray leaves it at its default).
std::array<double, kNumParams> ToArray(const pilot::PilotParams& p);
pilot::PilotParams FromArray(const std::array<double, kNumParams>& a);

class ParamLayout {
 public:
  explicit ParamLayout(bool motion);
  static ParamLayout Multimodal() { return ParamLayout(true); }
  static ParamLayout Visual() { return ParamLayout(false); }

  bool motion() const { return motion_; }
  // Free parameters (ParamIndex values) in full-vector order, and the
  // nonlinear ones in search order.
  const std::vector<int>& free() const { return free_; }
  const std::vector<int>& nonlinear() const { return nonlinear_; }
  int size() const { return static_cast<int>(free_.size()); }
  int nonlinear_size() const { return static_cast<int>(nonlinear_.size()); }
  // Position of a parameter in the full vector, -1 when the model fixes it.
  int Position(int param) const { return position_[static_cast<size_t>(param)]; }
  bool IsFree(int param) const { return Position(param) >= 0; }
  // Position of a parameter in the nonlinear vector, -1 when not in it.
  int NonlinearPosition(int param) const { return nonlinear_position_[static_cast<size_t>(param)]; }
  // Names of the full vector's entries.
  std::vector<std::string> Names() const;

  // Full vector <-> parameters. Unpack sets the fixed parameters to 0
  // (K_m = tau_m = 0 in the visual model); the remnant stays at its default.
  std::vector<double> Pack(const pilot::PilotParams& p) const;
  pilot::PilotParams Unpack(const std::vector<double>& x) const;
  std::vector<double> PackNonlinear(const pilot::PilotParams& p) const;

  // The bounds of the full and the nonlinear vector.
  std::vector<double> Lower(const Bounds& b) const { return Select(b.lo, free_); }
  std::vector<double> Upper(const Bounds& b) const { return Select(b.hi, free_); }
  std::vector<double> NonlinearLower(const Bounds& b) const { return Select(b.lo, nonlinear_); }
  std::vector<double> NonlinearUpper(const Bounds& b) const { return Select(b.hi, nonlinear_); }

  // One entry of the full vector x: x[Position(param)], or 0 when fixed.
  double Get(const std::vector<double>& x, int param) const {
    const int i = Position(param);
    return i < 0 ? 0.0 : x[static_cast<size_t>(i)];
  }
  // The same for the nonlinear vector.
  double GetNonlinear(const std::vector<double>& x, int param) const {
    const int i = NonlinearPosition(param);
    return i < 0 ? 0.0 : x[static_cast<size_t>(i)];
  }

 private:
  static std::vector<double> Select(const std::array<double, kNumParams>& a, const std::vector<int>& idx);

  bool motion_;
  std::vector<int> free_, nonlinear_;
  std::array<int, kNumParams> position_{}, nonlinear_position_{};
};

}  // namespace cybercue::ident
