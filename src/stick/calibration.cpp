#include "cybercue/stick/calibration.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include "cybercue/error.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/stick/stick_device.h"

namespace cybercue::stick {
namespace {

struct Extremes {
  std::vector<int> lo, hi;
  std::vector<int> at_enter;  // the position read when Enter came
  void Reset(int n) {
    lo.assign(static_cast<size_t>(n), kRawMax);
    hi.assign(static_cast<size_t>(n), kRawMin);
  }
  void Add(const std::vector<int>& v) {
    for (size_t a = 0; a < v.size(); ++a) {
      lo[a] = std::min(lo[a], v[a]);
      hi[a] = std::max(hi[a], v[a]);
    }
  }
};

class Session {
 public:
  Session(SDL_Joystick* j, const CalibrationOptions& o) : j_(j), o_(o), naxes_(SDL_JoystickNumAxes(j)) {}

  int naxes() const { return naxes_; }

  // One poll of every axis, on the calling thread.
  std::vector<int> Read() {
    SDL_JoystickUpdate();
    if (!SDL_JoystickGetAttached(j_)) throw InputError("calibration: the joystick was unplugged; start again");
    std::vector<int> v(static_cast<size_t>(naxes_));
    for (int a = 0; a < naxes_; ++a) v[static_cast<size_t>(a)] = SDL_JoystickGetAxis(j_, a);
    return v;
  }

  void Prompt(std::FILE* out, const char* text) {
    std::fputs(text, out);
    std::fflush(out);
  }

  // Waits for one line on `in` while a thread tracks every axis's extremes;
  // then adds the position at Enter.
  Extremes WaitTracking(std::istream& in, const char* step) {
    Extremes ex;
    ex.Reset(naxes_);
    std::mutex mu;
    std::atomic<bool> stop{false}, unplugged{false};
    std::thread sampler([&] {
      int64_t next = rt::MonotonicNs();
      while (!stop.load()) {
        rt::RtLoop::SleepUntil(next);
        next += o_.sample_period_ns;
        SDL_JoystickUpdate();
        if (!SDL_JoystickGetAttached(j_)) {
          unplugged = true;
          continue;
        }
        std::vector<int> v(static_cast<size_t>(naxes_));
        for (int a = 0; a < naxes_; ++a) v[static_cast<size_t>(a)] = SDL_JoystickGetAxis(j_, a);
        std::lock_guard<std::mutex> lock(mu);
        ex.Add(v);
      }
    });
    std::string line;
    const bool got = static_cast<bool>(std::getline(in, line));
    stop = true;
    sampler.join();
    if (!got) throw InputError(std::string("calibration: input ended during ") + step + "; nothing written");
    if (unplugged) throw InputError("calibration: the joystick was unplugged; start again");
    ex.at_enter = Read();
    ex.Add(ex.at_enter);
    return ex;
  }

  // Averages every axis over the centre window.
  std::vector<double> Average(Extremes& spread) {
    spread.Reset(naxes_);
    std::vector<double> sum(static_cast<size_t>(naxes_), 0.0);
    int64_t n = 0;
    const int64_t end = rt::MonotonicNs() + o_.centre_window_ns;
    int64_t next = rt::MonotonicNs();
    do {
      const std::vector<int> v = Read();
      spread.Add(v);
      for (int a = 0; a < naxes_; ++a) sum[static_cast<size_t>(a)] += v[static_cast<size_t>(a)];
      ++n;
      next += o_.sample_period_ns;
      rt::RtLoop::SleepUntil(next);
    } while (rt::MonotonicNs() < end);
    for (double& s : sum) s /= static_cast<double>(n);
    return sum;
  }

 private:
  SDL_Joystick* j_;
  const CalibrationOptions& o_;
  int naxes_;
};

}  // namespace

StickProfile Calibrate(const CalibrationOptions& o, std::istream& in, std::FILE* out) {
  if (!(std::isfinite(o.gain_deg) && o.gain_deg > 0.0))
    throw InputError("calibration: gain " + std::to_string(o.gain_deg) + " deg: must be finite and > 0");
  if (!(o.deadband >= 0.0 && o.deadband < 1.0))
    throw InputError("calibration: deadband " + std::to_string(o.deadband) + ": must be in [0, 1)");
  if (!(o.sample_period_ns > 0 && o.centre_window_ns > 0 && o.min_excursion > 0))
    throw InputError("calibration: sample period, centre window and minimum excursion must be > 0");

  SdlJoystickSubsystem sdl;
  SDL_JoystickUpdate();
  const int index = FindJoystick(o.device.c_str(), IsGuid(o.device));
  if (index < 0) {
    const std::string what = o.device.empty() ? "no joystick found" : "no joystick matches '" + o.device + "'";
    throw InputError("calibration: " + what + "; " + DescribeJoysticks());
  }
  SDL_Joystick* j = SDL_JoystickOpen(index);
  if (!j) throw InputError(std::string("calibration: SDL cannot open the joystick: ") + SDL_GetError());
  struct Close {
    SDL_Joystick* j;
    ~Close() { SDL_JoystickClose(j); }
  } close{j};
  Session s(j, o);
  const std::string name = SDL_JoystickName(j) ? SDL_JoystickName(j) : "?";
  const std::string guid = GuidString(j);
  if (s.naxes() <= 0) throw InputError("calibration: '" + name + "' has no axes");
  if (o.axis >= s.naxes())
    throw InputError("calibration: axis " + std::to_string(o.axis) + ", but '" + name + "' has " +
                     std::to_string(s.naxes()) + " axes (0.." + std::to_string(s.naxes() - 1) + ")");

  std::fprintf(out, "Calibrating '%s' (GUID %s, %d axes).\n", name.c_str(), guid.c_str(), s.naxes());
  s.Prompt(out, "Step 1 of 3: hands off the stick, let it rest at its centre, then press Enter.\n");
  std::string line;
  if (!std::getline(in, line)) throw InputError("calibration: input ended during step 1 (centre); nothing written");
  Extremes rest;
  const std::vector<double> mean = s.Average(rest);

  s.Prompt(out, "Step 2 of 3: push the stick to full RIGHT roll (hold it there), then press Enter.\n");
  const Extremes right = s.WaitTracking(in, "step 2 (full right)");
  s.Prompt(out, "Step 3 of 3: push the stick to full LEFT roll (hold it there), then press Enter.\n");
  const Extremes left = s.WaitTracking(in, "step 3 (full left)");

  int axis = o.axis;
  if (axis < 0) {  // the axis that moved most over the two deflection steps
    int best = -1;
    for (int a = 0; a < s.naxes(); ++a) {
      const size_t i = static_cast<size_t>(a);
      const int span = std::max(right.hi[i], left.hi[i]) - std::min(right.lo[i], left.lo[i]);
      if (span > best) best = span, axis = a;
    }
  }
  const size_t a = static_cast<size_t>(axis);
  const int centre = static_cast<int>(std::lround(mean[a]));
  const std::string ax = "axis " + std::to_string(axis);
  if (rest.hi[a] - rest.lo[a] >= o.min_excursion)
    throw InputError("calibration: " + ax + " was not at rest in step 1 (it moved from " + std::to_string(rest.lo[a]) +
                     " to " + std::to_string(rest.hi[a]) + "); start again with hands off; nothing written");
  // The direction from where the stick is held at Enter (step 3 starts with
  // the stick still at the right-hand end, so its extremes hold both ends).
  const int r_end = right.at_enter[a];
  const int l_end = left.at_enter[a];
  const auto far_enough = [&](int end) { return std::abs(end - centre) >= o.min_excursion; };
  if (!far_enough(r_end) || !far_enough(l_end) || (r_end > centre) == (l_end > centre))
    throw InputError("calibration: " + ax + " moved only to " + std::to_string(r_end) + " (right) and " +
                     std::to_string(l_end) + " (left) from centre " + std::to_string(centre) +
                     "; each end must be at least " + std::to_string(o.min_excursion) +
                     " raw units from centre, on opposite sides; nothing written");

  StickProfile p;
  p.device = o.device.empty() ? guid : o.device;  // default: the exact device calibrated
  p.axis = axis;
  p.invert = r_end < centre;
  p.gain_deg = o.gain_deg;
  p.deadband = o.deadband;
  p.centre = centre;
  p.min = std::min(right.lo[a], left.lo[a]);
  p.max = std::max(right.hi[a], left.hi[a]);
  ValidateStickProfile(p, "calibration");
  std::fprintf(out, "Result: %s, centre %d, min %d, max %d, invert %s, gain %g deg per full deflection.\n", ax.c_str(),
               p.centre, p.min, p.max, p.invert ? "true" : "false", p.gain_deg);
  std::fflush(out);
  return p;
}

StickProfile CalibrateToFile(const CalibrationOptions& options, const std::string& out_path, std::istream& in,
                             std::FILE* out) {
  StickProfile p = Calibrate(options, in, out);
  WriteStickProfile(out_path, p);
  std::fprintf(out, "Wrote %s\n", out_path.c_str());
  std::fflush(out);
  p.file = out_path;
  return p;
}

}  // namespace cybercue::stick
