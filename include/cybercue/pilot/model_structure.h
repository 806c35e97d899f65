#pragma once
// A pilot-model structure: the channels of a pilot model, their blocks and
// their named parameters, as a model file declares them (config/model_file.h)
// or a built-in gives them (ident::BuiltInStructure). The seed's Fig. 4 model
// (pilot_model.h) is one such structure.
//
//   u = sum over error channels   H_c(s) e^(-tau_c s) e
//     - sum over motion channels  H_c(s) e^(-tau_c s) phi_w          (+ remnant)
//   H_c = K_c Eq_c(s) D_c(s) V_c(s) Hnm(s)
//   Eq_c: gain 1 | lead (1 + T_L s) | lag-lead (1 + T_L s)/(1 + T_I s)
//         | double lead (1 + T_L s)(1 + T_L2 s)
//   D_c:  1 (error, attitude) | s (rate) | s^2 (acceleration) of phi_w
//   V_c:  1 (none) | Hsc = (1 + 0.11 s)/((1 + 5.9 s)(1 + 0.005 s)) (canals)
//         | Hoto = (1 + 13.2 s)/((1 + 5.33 s)(1 + 0.66 s)) (otoliths,
//           Telban & Cardullo 2005, specific force to afferent firing)
//   Hnm = omega_nm^2 / (s^2 + 2 zeta_nm omega_nm s + omega_nm^2) (shared)
// Every H_c must be proper. Parameter names are the file's (e.g. `T_I`);
// values are in the order of `params`. Units: s, rad/s; gains as the
// channel's input and u make them (rad/rad for the seed's roll task).
// Offline code (allocates); the simulated pilot builds its filters from it
// before a run.
#include <complex>
#include <string>
#include <vector>

#include "cybercue/signal/lti.h"

namespace cybercue::pilot {

enum class ChannelInput { kError, kAttitude, kRate, kAcceleration };
enum class Equalisation { kGain, kLead, kLagLead, kDoubleLead };
enum class Vestibular { kNone, kCanals, kOtoliths };
std::string ToString(ChannelInput v);  // "error" | "attitude" | "rate" | "acceleration"
std::string ToString(Equalisation v);  // "gain" | "lead" | "lag-lead" | "double-lead"
std::string ToString(Vestibular v);    // "none" | "canals" | "otoliths"

// What a parameter is in its block (its role); the name is the file's.
enum class ParamRole { kGain, kLead, kLead2, kLag, kDelay, kOmegaNm, kZetaNm };
const char* RoleUnit(ParamRole r);  // "-", "s" or "rad/s"

struct ModelParam {
  std::string name;  // as in the model file, e.g. "T_I"
  ParamRole role = ParamRole::kGain;
  int channel = -1;                  // owning channel, -1 for the shared neuromuscular block
  double lo = 0, hi = 0, start = 0;  // bounds of the identifier, start of its local search
};

struct ChannelSpec {
  std::string name;  // e.g. "visual", "motion"
  ChannelInput input = ChannelInput::kError;
  Equalisation equalisation = Equalisation::kLead;
  Vestibular vestibular = Vestibular::kNone;
  // Indices into ModelStructure::params (-1: the block has none).
  int gain = -1, lead = -1, lead2 = -1, lag = -1, delay = -1;
  bool motion() const { return input != ChannelInput::kError; }
  int derivative() const;  // order of D_c: 0, 1 or 2
};

struct ModelStructure {
  std::string name;    // "multimodal", "visual" or the file's `name`
  std::string source;  // the model file, "built-in" for a built-in
  std::vector<ModelParam> params;
  std::vector<ChannelSpec> channels;
  int omega_nm = -1, zeta_nm = -1;  // indices into params

  int Find(const std::string& param_name) const;  // -1 when absent
  bool has_motion() const;
  std::vector<std::string> Names() const;
  std::vector<double> Starts() const;
  // The channel of each kind (-1 when absent): at most one of each.
  int visual_channel() const;
  int motion_channel() const;
  // The same structure without its motion channel and that channel's
  // parameters (for records without motion).
  ModelStructure WithoutMotion() const;
  // Throws std::invalid_argument on an inconsistent structure (duplicate
  // names, indices out of range, bounds not containing starts, an improper
  // channel, no error channel, more than one channel per kind).
  void Validate() const;
};

// Every field of m in one line (for hashes and messages), numbers at
// round-trip precision.
std::string Describe(const ModelStructure& m);

// Rational part of channel c at parameter values v (no delay, no sign):
// K Eq(s) D(s) V(s) Hnm(s).
signal::TransferFunction ChannelTf(const ModelStructure& m, int c, const std::vector<double>& v);
double ChannelDelay(const ModelStructure& m, int c, const std::vector<double>& v);  // s
// H_c(j omega) e^(-j omega tau_c) (no sign: motion channels enter u negated).
std::complex<double> ChannelResponse(const ModelStructure& m, int c, const std::vector<double>& v, double omega);
// The vestibular blocks (fixed).
signal::TransferFunction VestibularTf(Vestibular v);
// The slow vestibular time constant, s (0 for none): the mode whose initial
// state an identification of a record that does not start at rest estimates.
double VestibularSlowTimeConstant(Vestibular v);

}  // namespace cybercue::pilot
