#pragma once
// Nonparametric describing-function estimates of Hpv and Hpm at the forcing
// frequencies (van Paassen & Mulder 1998): with the target ft and the
// disturbance fd at interleaved frequencies, at each target frequency
//   U = Hpv E - Hpm PHI                       (Fourier coefficients there)
// holds once; a second equation comes from the disturbance-excited response,
// whose closed-loop ratios E/Fd, PHI/Fd, U/Fd are interpolated (linearly in
// frequency, real and imaginary parts) from the neighbouring disturbance
// frequencies, and vice versa at the disturbance frequencies. The 2 x 2
// system gives Hpv and Hpm. Without motion (phi_w = 0) Hpv = U/E and Hpm is
// not defined (NaN).
//
// The frequencies are always the task's forcing table (TaskParams' target
// and disturbance omega, rad/s), never guessed from the data: a window that
// is not a whole number of the forcing's periods puts the DFT bins beside
// the forcing lines, and peaks found there are wrong frequencies. Fourier
// coefficients are taken over the measurement window [window_begin, end),
// which must hold a whole number of periods of every forcing sine (81.92 s
// for the seed's Table 1); any other window is refused.
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "cybercue/ident/identifier.h"
#include "cybercue/task/roll_tracking_task.h"

namespace cybercue::ident {

struct FrfPoint {
  double omega = 0;               // rad/s
  bool target = true;             // a target (else disturbance) frequency
  std::complex<double> hpv, hpm;  // NaN where not estimable
};

// Estimates at the forcing frequencies target_omega, disturbance_omega
// (rad/s, the task's forcing table; both non-empty) over data's window.
// window_key names where the window start came from (a flag with its value,
// e.g. "--window-start 3", or a config key); a refusal of the window names
// it. Throws InputError (one line: the first file, window_key, the window
// and the forcing's common period) when the table is empty, the window has
// fewer than kFrfMinSamples samples or not whole periods of every forcing
// sine (to kFrfPeriodTol periods), or target and disturbance share a
// frequency, or the runs' ft (fd) has less than kFrfForcingShare of its
// window variance at the target (disturbance) frequencies (flown with
// another forcing table).
inline constexpr size_t kFrfMinSamples = 1024;
inline constexpr double kFrfPeriodTol = 1e-3;     // periods
inline constexpr double kFrfForcingShare = 0.99;  // of var(ft), var(fd) over the window
std::vector<FrfPoint> EstimateFrf(const Data& data, const std::vector<double>& target_omega,
                                  const std::vector<double>& disturbance_omega,
                                  const std::string& window_key = "window start");

// `cybercue frf`'s window rule for runs of one condition flown with `task`:
// the window starts at window_start (s, the runs' clock) if given, else it is
// the last task.window seconds of the run (t of sample n - window_ticks: 8.08 s
// for a 90 s run, the first sample for a run that holds only the window).
// Returns the identifier's options for PrepareData (64 window samples at
// least; the run-length rule of `identify` does not apply) and sets
// *window_key for EstimateFrf. Throws InputError when a run without
// window_start is shorter than the window (naming measurement_window_s).
Options FrfOptions(const std::vector<RunSignals>& runs, const task::TaskParams& task,
                   std::optional<double> window_start, std::string* window_key);

// The whole of `cybercue frf` on runs: FrfOptions, PrepareData, EstimateFrf
// at task's forcing table.
std::vector<FrfPoint> TaskFrf(const std::vector<RunSignals>& runs, const task::TaskParams& task,
                              std::optional<double> window_start);

// "--window-start 3": the flag and its value (shortest round-trip form).
std::string WindowStartFlag(double window_start);

// Forcing frequencies present in x over the window: local DFT peaks above
// 1e-3 of the largest, at the window's bins 2 pi b / T. A diagnostic only
// (e.g. to compare a run with a forcing table): it finds the forcing lines
// only when the window holds whole periods, so EstimateFrf never uses it.
std::vector<double> DetectForcingFrequencies(const Data& data, const std::vector<double>& x);

// CSV text: omega,target,hpv_re,hpv_im,hpv_mag,hpv_phase_deg,hpm_re,hpm_im,
// hpm_mag,hpm_phase_deg, plus the same model_* columns when `model` is given.
std::string FrfCsv(const std::vector<FrfPoint>& points, const pilot::PilotParams* model = nullptr,
                   bool model_has_motion = true);
// The same with the model_* columns of a pilot-model structure at values v
// (hpv: its error channel, hpm: its motion channel, NaN without one).
std::string FrfCsv(const std::vector<FrfPoint>& points, const pilot::ModelStructure& model,
                   const std::vector<double>& values);

}  // namespace cybercue::ident
