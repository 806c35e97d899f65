#include "cybercue/pilot/simulated_pilot.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace cybercue::pilot {
namespace {

void CheckParams(const PilotParams& p, double dt) {
  auto bad = [](const char* what) { throw std::invalid_argument(std::string("pilot: ") + what); };
  if (!(dt > 0.0) || !std::isfinite(dt)) bad("dt must be > 0");
  const double v[] = {p.K_v, p.T_L, p.tau_v, p.K_m, p.tau_m, p.omega_nm, p.zeta_nm, p.remnant.K_n, p.remnant.T_n};
  for (double x : v)
    if (!std::isfinite(x)) bad("parameters must be finite");
  if (p.tau_v < 0.0 || p.tau_m < 0.0) bad("delays must be >= 0");
  if (!(p.omega_nm > 0.0) || !(p.zeta_nm > 0.0)) bad("omega_nm and zeta_nm must be > 0");
  if (p.remnant.K_n < 0.0) bad("K_n must be >= 0");
  if (p.remnant.K_n > 0.0 && !(p.remnant.T_n > 0.0)) bad("T_n must be > 0");
}

// K_m = 0 gives an all-zero numerator; use an exact zero gain instead of a
// fourth-order filter that outputs zeros.
signal::TransferFunction MotionChannelTf(const PilotParams& p) {
  if (p.K_m == 0.0) return {{0.0}, {1.0}};
  return MotionTf(p);
}

uint64_t SplitMix64(uint64_t* x) noexcept {
  uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

inline uint64_t Rotl(uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }

}  // namespace

// ---------------------------------------------------------------- noise

void GaussianNoise::Seed(uint64_t seed) noexcept {
  uint64_t x = seed;
  for (uint64_t& s : s_) s = SplitMix64(&x);
  has_spare_ = false;
  spare_ = 0.0;
}

uint64_t GaussianNoise::NextU64() noexcept {
  // xoshiro256** 1.0 (Blackman & Vigna).
  const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}

double GaussianNoise::Uniform() noexcept {
  // 53 random bits -> {1, ..., 2^53} * 2^-53, in (0, 1]: log() never sees 0.
  return static_cast<double>((NextU64() >> 11) + 1) * 0x1.0p-53;
}

double GaussianNoise::Next() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = Uniform();
  const double u2 = Uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double th = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(th);
  has_spare_ = true;
  return r * std::cos(th);
}

Remnant::Remnant(const RemnantParams& p, double dt, uint64_t seed) : rng_(seed), seed_(seed) {
  if (!(dt > 0.0)) throw std::invalid_argument("remnant: dt must be > 0");
  if (!(p.K_n >= 0.0) || !std::isfinite(p.K_n)) throw std::invalid_argument("remnant: K_n must be >= 0");
  if (p.K_n > 0.0 && !(p.T_n > 0.0 && std::isfinite(p.T_n))) throw std::invalid_argument("remnant: T_n must be > 0");
  if (p.K_n > 0.0) {
    a_ = std::exp(-dt / p.T_n);
    sigma_ = p.K_n / std::sqrt(2.0 * p.T_n);
    // -expm1(-2dt/T) = 1 - a^2 without cancellation for small dt/T.
    drive_ = sigma_ * std::sqrt(-std::expm1(-2.0 * dt / p.T_n));
  }
  Reset();
}

void Remnant::Reset() noexcept {
  rng_.Seed(seed_);
  n_ = 0.0;
  started_ = false;
}

double Remnant::Step() noexcept {
  if (sigma_ == 0.0) return 0.0;
  if (!started_) {
    n_ = sigma_ * rng_.Next();  // stationary start
    started_ = true;
  } else {
    n_ = a_ * n_ + drive_ * rng_.Next();
  }
  return n_;
}

// ---------------------------------------------------------------- pilot

SimulatedPilot::SimulatedPilot(const PilotParams& params, double dt, uint64_t seed, bool remnant_on)
    : params_((CheckParams(params, dt), params)),
      remnant_on_(remnant_on && params.remnant.K_n > 0.0),
      visual_(VisualTf(params), params.tau_v, dt),
      motion_(MotionChannelTf(params), params.tau_m, dt),
      remnant_(remnant_on_ ? params.remnant : RemnantParams{0.0, 1.0}, dt, seed) {
  Reset();
}

void SimulatedPilot::Reset() {
  visual_.Reset();
  motion_.Reset();
  remnant_.Reset();
  visual_out_ = motion_out_ = remnant_out_ = 0.0;
}

double SimulatedPilot::Next(const task::Observation& obs) noexcept {
  visual_out_ = visual_.Step(obs.e);
  motion_out_ = motion_.Step(obs.phi_w);
  remnant_out_ = remnant_on_ ? remnant_.Step() : 0.0;
  return visual_out_ - motion_out_ + remnant_out_;
}

// ---------------------------------------------------------------- structure

namespace {
const ModelStructure& CheckStructure(const ModelStructure& m, const std::vector<double>& v, double dt) {
  m.Validate();
  if (v.size() != m.params.size()) throw std::invalid_argument("pilot: expected one value per model parameter");
  for (double x : v)
    if (!std::isfinite(x)) throw std::invalid_argument("pilot: parameters must be finite");
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("pilot: dt must be > 0");
  for (const auto& c : m.channels)
    if (v[static_cast<size_t>(c.delay)] < 0.0) throw std::invalid_argument("pilot: delays must be >= 0");
  if (!(v[static_cast<size_t>(m.omega_nm)] > 0.0) || !(v[static_cast<size_t>(m.zeta_nm)] > 0.0))
    throw std::invalid_argument("pilot: omega_nm and zeta_nm must be > 0");
  return m;
}
signal::DelayedLti ChannelFilter(const ModelStructure& m, int c, const std::vector<double>& v, double dt) {
  if (c < 0) return signal::DelayedLti({{0.0}, {1.0}}, 0.0, dt);
  return signal::DelayedLti(ChannelTf(m, c, v), ChannelDelay(m, c, v), dt);
}
}  // namespace

StructuredPilot::StructuredPilot(const ModelStructure& model, const std::vector<double>& values,
                                 const RemnantParams& remnant, double dt, uint64_t seed, bool remnant_on)
    : remnant_on_((CheckStructure(model, values, dt), remnant_on && remnant.K_n > 0.0)),
      has_motion_(model.has_motion()),
      visual_(ChannelFilter(model, model.visual_channel(), values, dt)),
      motion_(ChannelFilter(model, model.motion_channel(), values, dt)),
      remnant_(remnant_on_ ? remnant : RemnantParams{0.0, 1.0}, dt, seed) {
  Reset();
}

void StructuredPilot::Reset() {
  visual_.Reset();
  motion_.Reset();
  remnant_.Reset();
  visual_out_ = motion_out_ = remnant_out_ = 0.0;
}

double StructuredPilot::Next(const task::Observation& obs) noexcept {
  visual_out_ = visual_.Step(obs.e);
  motion_out_ = has_motion_ ? motion_.Step(obs.phi_w) : 0.0;
  remnant_out_ = remnant_on_ ? remnant_.Step() : 0.0;
  return visual_out_ - motion_out_ + remnant_out_;
}

}  // namespace cybercue::pilot
