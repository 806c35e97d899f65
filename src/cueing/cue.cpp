#include "cybercue/cueing/cue.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "cybercue/cueing/euler.h"
#include "cybercue/cueing/simulator_cue.h"
#include "cybercue/error.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/json.h"
#include "cybercue/io/number.h"
#include "cybercue/platform/motion_system.h"
#include "cybercue/platform/stewart.h"
#include "cybercue/signal/difference.h"
#include "cybercue/units.h"

namespace cybercue::cueing {
namespace {

namespace fs = std::filesystem;
using Vec = std::vector<double>;

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// "<source>:<line>: " or "<source>: ".
std::string Where(const MotionSeries& m, size_t row) {
  if (row < m.line_of_row.size()) return m.source + ":" + std::to_string(m.line_of_row[row]) + ": ";
  return m.source + ": row " + std::to_string(row) + ": ";
}

// Samples of x (on t0 + j dt_in) at t0 + k dt_out under the hold.
Vec Resample(const Vec& x, double dt_in, double dt_out, size_t n_out, washout::Hold hold) {
  Vec y(n_out);
  const size_t n = x.size();
  for (size_t k = 0; k < n_out; ++k) {
    const double s = static_cast<double>(k) * dt_out / dt_in;
    auto j = static_cast<size_t>(std::floor(s + 1e-9));
    if (j >= n - 1) {
      y[k] = x[n - 1];
      continue;
    }
    const double frac = std::max(0.0, s - static_cast<double>(j));
    y[k] = hold == washout::Hold::kZoh || frac < 1e-9 ? x[j] : x[j] + frac * (x[j + 1] - x[j]);
  }
  return y;
}

Vec Unwrap(Vec x) {
  for (size_t k = 1; k < x.size(); ++k) {
    const double d = x[k] - x[k - 1];
    x[k] -= 2.0 * kPi * std::round(d / (2.0 * kPi));
  }
  return x;
}

double Mean(const Vec& x) {
  double s = 0.0;
  for (double v : x) s += v;
  return x.empty() ? 0.0 : s / static_cast<double>(x.size());
}

void Compare(const Vec& a, const Vec& b, double* rms, double* corr) {
  const double ma = Mean(a), mb = Mean(b);
  double sd = 0.0, saa = 0.0, sbb = 0.0, sab = 0.0;
  for (size_t k = 0; k < a.size(); ++k) {
    const double d = b[k] - a[k];
    sd += d * d;
    saa += (a[k] - ma) * (a[k] - ma);
    sbb += (b[k] - mb) * (b[k] - mb);
    sab += (a[k] - ma) * (b[k] - mb);
  }
  *rms = std::sqrt(sd / static_cast<double>(a.size()));
  *corr = saa > 0.0 && sbb > 0.0 ? sab / std::sqrt(saa * sbb) : std::nan("");
}

}  // namespace

const char* SpecificForceName(SpecificForce s) {
  switch (s) {
    case SpecificForce::kTotal:
      return "total";
    case SpecificForce::kIncremental:
      return "incremental";
    default:
      return "undeclared";
  }
}

bool ParseSpecificForce(const std::string& s, SpecificForce* out) {
  if (s == "total")
    *out = SpecificForce::kTotal;
  else if (s == "incremental")
    *out = SpecificForce::kIncremental;
  else
    return false;
  return true;
}

const std::vector<std::string>& CueColumnNames() {
  static const std::vector<std::string> names = {"t",
                                                 "fx",
                                                 "fy",
                                                 "fz",
                                                 "p",
                                                 "q",
                                                 "r",
                                                 "x",
                                                 "y",
                                                 "z",
                                                 "roll",
                                                 "pitch",
                                                 "yaw",
                                                 "l1",
                                                 "l2",
                                                 "l3",
                                                 "l4",
                                                 "l5",
                                                 "l6",
                                                 "limited",
                                                 "f_x_sim",
                                                 "f_y_sim",
                                                 "f_z_sim",
                                                 "p_sim",
                                                 "q_sim",
                                                 "r_sim",
                                                 "fx_perc",
                                                 "fy_perc",
                                                 "fz_perc",
                                                 "p_perc",
                                                 "q_perc",
                                                 "r_perc",
                                                 "f_x_sim_perc",
                                                 "f_y_sim_perc",
                                                 "f_z_sim_perc",
                                                 "p_sim_perc",
                                                 "q_sim_perc",
                                                 "r_sim_perc"};
  return names;
}

const std::vector<double>& CueTable::Column(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return columns[i];
  throw InputError("cue: no column '" + name + "'");
}

MotionSeries ReadMotionCsv(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open file");
  MotionSeries m;
  m.source = file;
  std::vector<std::string> header;
  int header_line = 0;
  std::vector<Vec> cols;
  std::string line;
  int lineno = 0;
  std::vector<std::string> cells;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string s = Trim(line);
    if (s.empty()) continue;
    if (s[0] == '#') {
      const std::string body = Trim(s.substr(1));
      const auto colon = body.find(':');
      if (colon != std::string::npos && Trim(body.substr(0, colon)) == "specific_force") {
        const std::string v = Trim(body.substr(colon + 1));
        SpecificForce sf;
        if (!ParseSpecificForce(v, &sf))
          throw InputError(file + ":" + std::to_string(lineno) + ": specific_force: '" + v +
                           "' is not a convention (total, incremental)");
        if (m.declared != SpecificForce::kUndeclared && m.declared != sf)
          throw InputError(file + ":" + std::to_string(lineno) + ": specific_force declared twice, differently");
        m.declared = sf;
        m.declared_line = lineno;
      }
      continue;
    }
    cells.clear();
    size_t b = 0;
    while (true) {
      const auto e = s.find(',', b);
      cells.push_back(Trim(s.substr(b, e == std::string::npos ? std::string::npos : e - b)));
      if (e == std::string::npos) break;
      b = e + 1;
    }
    if (header.empty()) {
      for (const auto& c : cells) {
        if (c.empty()) throw InputError(file + ":" + std::to_string(lineno) + ": empty column name");
        double v;
        const auto r = std::from_chars(c.data(), c.data() + c.size(), v);
        if (r.ec == std::errc() && r.ptr == c.data() + c.size())
          throw InputError(file + ":" + std::to_string(lineno) +
                           ": expected a header line of column names, got numbers");
      }
      header = cells;
      header_line = lineno;
      cols.assign(header.size(), {});
      continue;
    }
    if (cells.size() != header.size())
      throw InputError(file + ":" + std::to_string(lineno) + ": expected " + std::to_string(header.size()) +
                       " values, got " + std::to_string(cells.size()));
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::string& cell = cells[c];
      const char* p = cell.data();
      const char* e = p + cell.size();
      if (p != e && *p == '+') ++p;
      double v = 0.0;
      const auto r = std::from_chars(p, e, v);
      if (cell.empty() || r.ec != std::errc() || r.ptr != e)
        throw InputError(file + ":" + std::to_string(lineno) + ": column '" + header[c] + "': not a number: '" + cell +
                         "'");
      if (!std::isfinite(v))
        throw InputError(file + ":" + std::to_string(lineno) + ": column '" + header[c] + "': value is " +
                         (std::isnan(v) ? "NaN" : "infinite"));
      cols[c].push_back(v);
    }
    m.line_of_row.push_back(lineno);
  }
  if (header.empty()) throw InputError(file + ": file is empty (no header line)");
  auto find = [&](const char* name) -> int {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  };
  auto take = [&](const char* name, Vec* out) {
    const int i = find(name);
    if (i < 0) throw InputError(file + ":" + std::to_string(header_line) + ": missing column '" + name + "'");
    *out = std::move(cols[static_cast<size_t>(i)]);
  };
  take("t", &m.t);
  take("fx", &m.fx);
  take("fy", &m.fy);
  take("fz", &m.fz);
  take("p", &m.p);
  take("q", &m.q);
  take("r", &m.r);
  if (find("phi") >= 0 || find("theta") >= 0 || find("psi") >= 0) {
    take("phi", &m.phi);
    take("theta", &m.theta);
    take("psi", &m.psi);
  }
  return m;
}

CueTable CueTableOf(const std::vector<double>& t, const std::array<std::vector<double>, 6>& u, double g_off,
                    const std::vector<washout::Pose>& poses, const std::vector<washout::Pose>& cue_poses,
                    const std::array<std::vector<double>, 6>& legs_in, const std::vector<double>& limited_in,
                    const Eigen::Vector3d& aircraft_point, const Eigen::Vector3d& cabin_point, double dt,
                    const PerceptionModel& perc, washout::Hold hold, CueSides* sides) {
  const size_t m = t.size();
  Vec fz_inc(m);
  for (size_t k = 0; k < m; ++k) fz_inc[k] = u[2][k] + g_off;
  const Vec &p = u[3], &q = u[4], &r = u[5];
  const Vec pd = signal::CentralDifference(p, dt), qd = signal::CentralDifference(q, dt),
            rd = signal::CentralDifference(r, dt);
  const auto sim = CueTrajectory(cue_poses, cabin_point, dt);

  // ---- aircraft at the pilot reference point, and perception -------------
  const Eigen::Vector3d ra = aircraft_point;
  std::array<Vec, 6> ac, sm;  // SI, minus level 1 g
  for (auto& v : ac) v.resize(m);
  for (auto& v : sm) v.resize(m);
  for (size_t k = 0; k < m; ++k) {
    const Eigen::Vector3d w(p[k], q[k], r[k]), wd(pd[k], qd[k], rd[k]);
    const Eigen::Vector3d f = Eigen::Vector3d(u[0][k], u[1][k], fz_inc[k]) + wd.cross(ra) + w.cross(w.cross(ra));
    for (int i = 0; i < 3; ++i) ac[static_cast<size_t>(i)][k] = f[i];
    ac[3][k] = p[k], ac[4][k] = q[k], ac[5][k] = r[k];
    for (int i = 0; i < 6; ++i) sm[static_cast<size_t>(i)][k] = sim[k][i];
  }
  auto ac_p = Perceive(perc, {&ac[0], &ac[1], &ac[2], &ac[3], &ac[4], &ac[5]}, dt, hold);
  auto sm_p = Perceive(perc, {&sm[0], &sm[1], &sm[2], &sm[3], &sm[4], &sm[5]}, dt, hold);

  // ---- the table ------------------------------------------------------------
  CueTable tab;
  tab.names = CueColumnNames();
  tab.columns.reserve(tab.names.size());
  tab.columns.push_back(t);
  for (int c = 0; c < 6; ++c) tab.columns.push_back(u[static_cast<size_t>(c)]);
  for (int i = 0; i < 6; ++i) {
    Vec v(m);
    for (size_t k = 0; k < m; ++k) v[k] = i < 3 ? poses[k][i] : poses[k][i] * kRadToDeg;
    tab.columns.push_back(std::move(v));
  }
  for (const auto& v : legs_in) tab.columns.push_back(v);
  tab.columns.push_back(limited_in);
  auto push_side = [&](const std::array<Vec, 6>& s, double rate_scale) {
    for (size_t i = 0; i < 6; ++i) {
      Vec v = s[i];
      if (i >= 3 && rate_scale != 1.0)
        for (auto& x : v) x *= rate_scale;
      tab.columns.push_back(std::move(v));
    }
  };
  push_side(sm, kRadToDeg);
  push_side(ac_p, 1.0);
  push_side(sm_p, kRadToDeg);
  if (sides) {
    sides->aircraft = std::move(ac);
    sides->simulator = std::move(sm);
    sides->aircraft_perceived = std::move(ac_p);
    sides->simulator_perceived = std::move(sm_p);
  }
  return tab;
}

namespace {

// The motion's checks, everything before any work: column lengths (phi,
// theta, psi together), at least 3 samples, finite values, t increasing and
// uniform within 1 % of its mean step. Returns that step, s.
double CheckMotion(const MotionSeries& mo, bool att) {
  const size_t n = mo.t.size();
  const Vec* cols[] = {&mo.fx, &mo.fy, &mo.fz, &mo.p, &mo.q, &mo.r};
  const char* names[] = {"fx", "fy", "fz", "p", "q", "r", "phi", "theta", "psi"};
  for (int c = 0; c < 6; ++c)
    if (cols[c]->size() != n)
      throw InputError(mo.source + ": column '" + names[c] + "' has " + std::to_string(cols[c]->size()) +
                       " values, t has " + std::to_string(n));
  const Vec* acols[] = {&mo.phi, &mo.theta, &mo.psi};
  if (att)
    for (int c = 0; c < 3; ++c)
      if (acols[c]->size() != n)
        throw InputError(mo.source + ": column '" + names[6 + c] + "' has " + std::to_string(acols[c]->size()) +
                         " values, t has " + std::to_string(n) + " (phi, theta, psi come together)");
  if (n < 3) throw InputError(mo.source + ": need at least 3 samples, got " + std::to_string(n));
  for (size_t k = 0; k < n; ++k) {
    if (!std::isfinite(mo.t[k])) throw InputError(Where(mo, k) + "column 't': value is not finite");
    for (int c = 0; c < 9; ++c) {
      const Vec* v = c < 6 ? cols[c] : att ? acols[c - 6] : nullptr;
      if (v && !std::isfinite((*v)[k]))
        throw InputError(Where(mo, k) + "column '" + names[c] + "': value is " +
                         (std::isnan((*v)[k]) ? "NaN" : "infinite"));
    }
  }
  for (size_t k = 1; k < n; ++k)
    if (!(mo.t[k] > mo.t[k - 1]))
      throw InputError(Where(mo, k) + "t is not increasing (t = " + io::FormatNumber(mo.t[k], io::General(9)) +
                       " s after " + io::FormatNumber(mo.t[k - 1], io::General(9)) + " s)");
  const double t0 = mo.t[0];
  const double dt_in = (mo.t[n - 1] - t0) / static_cast<double>(n - 1);
  for (size_t k = 1; k < n; ++k) {
    const double grid = t0 + static_cast<double>(k) * dt_in;
    if (std::abs(mo.t[k] - grid) > 0.01 * dt_in)
      throw InputError(Where(mo, k) + "t is not uniform (t = " + io::FormatNumber(mo.t[k], io::General(9)) +
                       " s, the uniform grid of dt = " + io::FormatNumber(dt_in, io::General(9)) + " s has " +
                       io::FormatNumber(grid, io::General(9)) + " s here)");
  }
  return dt_in;
}

}  // namespace

void CheckIncrementalFz(const MotionSeries& mo, const std::string& remedy) {
  if (mo.t.empty() || mo.fz.empty()) return;
  const double t0 = mo.t[0];
  double s = 0.0;
  size_t cnt = 0;
  for (size_t k = 0; k < mo.t.size() && (cnt == 0 || mo.t[k] - t0 < 1.0); ++k, ++cnt) s += mo.fz[k];
  const double mean = s / static_cast<double>(cnt);
  if (std::abs(std::abs(mean) - kGravity) < 0.3 * kGravity)
    throw InputError(mo.source + ": fz looks like it includes gravity (mean " + io::FormatNumber(mean, io::Fixed(2)) +
                     " m/s^2 over the first 1 s): " + remedy);
}

namespace {

// The specific-force convention: the option's or the file's (they must
// agree when both are given; one of them must be). An incremental fz whose
// first second averages near +-1 g is refused: it includes gravity.
SpecificForce ResolveSpecificForce(const MotionSeries& mo, SpecificForce sf) {
  if (sf != SpecificForce::kUndeclared && mo.declared != SpecificForce::kUndeclared && sf != mo.declared)
    throw InputError(mo.source + ":" + std::to_string(mo.declared_line) + ": the file declares specific_force: " +
                     SpecificForceName(mo.declared) + ", the option says " + SpecificForceName(sf));
  if (sf == SpecificForce::kUndeclared) sf = mo.declared;
  if (sf == SpecificForce::kUndeclared)
    throw InputError(mo.source +
                     ": the specific-force convention is undeclared: pass --specific-force total|incremental "
                     "or add the header comment '# specific_force: total|incremental'");
  if (sf == SpecificForce::kIncremental) CheckIncrementalFz(mo, "pass --specific-force total");
  return sf;
}

// The chain's time grid: the file's own (rate 0 or equal), or rate_hz
// (resampled over the file's span).
struct CueGrid {
  double file_rate = 0.0, rate = 0.0;  // Hz
  double dt_in = 0.0, dt = 0.0;        // s, the file's and the chain's step
  size_t m = 0;                        // ticks at the chain's rate
  bool resample = false;
};

CueGrid GridOf(const MotionSeries& mo, double dt_in, double rate_hz) {
  const size_t n = mo.t.size();
  CueGrid g;
  g.dt_in = dt_in;
  g.file_rate = 1.0 / dt_in;
  double rate = rate_hz;
  if (!(std::isfinite(rate) && rate >= 0.0)) throw InputError("--rate: must be a finite rate > 0 (Hz)");
  g.resample = rate > 0.0 && std::abs(rate - g.file_rate) > 1e-9 * g.file_rate;
  if (rate == 0.0 || !g.resample) rate = g.file_rate;
  g.rate = rate;
  g.dt = g.resample ? 1.0 / rate : dt_in;
  const double span = mo.t[n - 1] - mo.t[0];
  g.m = g.resample ? static_cast<size_t>(std::floor(span / g.dt + 1e-9)) + 1 : n;
  if (g.m < 3)
    throw InputError(mo.source + ": fewer than 3 ticks at " + io::FormatNumber(rate, io::General(9)) + " Hz");
  return g;
}

// The chain's inputs on its grid: the motion as used (the file's convention),
// fz minus level 1 g, the attitude (the file's, or integrated from the
// rates) and the angular accelerations (rad/s^2, differences).
struct CueInputs {
  Vec t;
  std::array<Vec, 6> u;
  double g_off = 0.0;  // m/s^2 added to fz: total -> minus level 1 g
  Vec fz_inc, phi, th, psi, pd, qd, rd;
};

CueInputs InputsOf(const MotionSeries& mo, const CueGrid& g, SpecificForce sf, washout::Hold hold, bool att) {
  const bool resample = g.resample;
  const size_t m = g.m;
  const double dt = g.dt, dt_in = g.dt_in, t0 = mo.t[0];
  const Vec* cols[] = {&mo.fx, &mo.fy, &mo.fz, &mo.p, &mo.q, &mo.r};
  auto at_rate = [&](const Vec& x) { return resample ? Resample(x, dt_in, dt, m, hold) : x; };
  CueInputs in;
  Vec& t = in.t;
  t.resize(m);
  if (resample)
    for (size_t k = 0; k < m; ++k) t[k] = t0 + static_cast<double>(k) * dt;
  else
    t = mo.t;
  std::array<Vec, 6>& u = in.u;  // as used, the file's convention
  for (int c = 0; c < 6; ++c) u[static_cast<size_t>(c)] = at_rate(*cols[c]);
  in.g_off = sf == SpecificForce::kTotal ? kGravity : 0.0;  // total -> minus level 1 g
  in.fz_inc.resize(m);
  for (size_t k = 0; k < m; ++k) in.fz_inc[k] = u[2][k] + in.g_off;
  in.phi.assign(m, 0.0);
  in.th.assign(m, 0.0);
  in.psi.assign(m, 0.0);
  const Vec &p = u[3], &q = u[4], &r = u[5];
  if (att) {
    in.phi = at_rate(mo.phi);
    in.th = at_rate(mo.theta);
    in.psi = resample ? at_rate(Unwrap(mo.psi)) : mo.psi;
  } else {
    auto e = IntegrateEulerAngles(p, q, r, dt);  // rates only: attitude from the Euler kinematics
    in.phi = std::move(e.phi);
    in.th = std::move(e.theta);
    in.psi = std::move(e.psi);
  }
  in.pd = signal::CentralDifference(p, dt);
  in.qd = signal::CentralDifference(q, dt);
  in.rd = signal::CentralDifference(r, dt);
  return in;
}

// The chain stepped over the inputs: per tick the setpoint pose, the pose
// the cue is computed from (the actuator model's with `actuator`), the legs
// and the limiter flag; the counts, the stroke used and the peak leg speeds
// into res.
struct ChainRun {
  std::vector<washout::Pose> poses, cue_poses;
  std::array<Vec, 6> legs;
  Vec limited;
};

ChainRun StepChain(platform::MotionSystem& ms, const CueInputs& in, double dt, bool actuator, CueResult& res) {
  const size_t m = in.t.size();
  const auto& sp = ms.platform();
  const auto& geo = sp.geometry();
  const platform::Legs l0 = sp.neutral_legs();
  const auto& u = in.u;
  const Vec &p = u[3], &q = u[4], &r = u[5];
  ChainRun run;
  run.poses.resize(m);
  run.cue_poses.resize(m);
  for (auto& v : run.legs) v.resize(m);
  run.limited.resize(m);
  auto& legs = run.legs;
  for (size_t k = 0; k < m; ++k) {
    washout::AircraftMotion a;
    a.fx = u[0][k];
    a.fy = u[1][k];
    a.fz = in.fz_inc[k];
    a.p = p[k], a.q = q[k], a.r = r[k];
    a.p_dot = in.pd[k], a.q_dot = in.qd[k], a.r_dot = in.rd[k];
    a.phi = in.phi[k], a.theta = in.th[k], a.psi = in.psi[k];
    const auto& out = ms.Step(a);
    run.poses[k] = out.pose;
    run.cue_poses[k] = actuator ? out.model_pose : out.pose;
    run.limited[k] = out.limited ? 1.0 : 0.0;
    if (out.limited) ++res.limited_ticks;
    if (ms.washout_nonlinear_active()) ++res.washout_limited_ticks;
    if (out.model_fault) ++res.fk_faults;
    for (int i = 0; i < 6; ++i) {
      const auto ui = static_cast<size_t>(i);
      const double l = out.legs[i];
      legs[ui][k] = l;
      const double used = l >= l0[i] ? (l - l0[i]) / (geo.leg_max - l0[i]) : (l0[i] - l) / (l0[i] - geo.leg_min);
      res.stroke_used[ui] = std::max(res.stroke_used[ui], used);
      if (k > 0) res.peak_leg_speed[ui] = std::max(res.peak_leg_speed[ui], std::abs(l - legs[ui][k - 1]) / dt);
    }
  }
  return run;
}

// Per axis: aircraft against simulator, raw and perceived (RMS difference,
// correlation), and the fraction of ticks whose perceived difference exceeds
// the axis's threshold.
void CompareAxes(const CueSides& sides, const PerceptionModel& perc, size_t m, CueResult& res) {
  const auto& ac = sides.aircraft;
  const auto& sm = sides.simulator;
  const auto& ac_p = sides.aircraft_perceived;
  const auto& sm_p = sides.simulator_perceived;
  for (size_t i = 0; i < 6; ++i) {
    auto& a = res.axes[i];
    Compare(ac[i], sm[i], &a.rms_difference, &a.correlation);
    Compare(ac_p[i], sm_p[i], &a.perceived_rms_difference, &a.perceived_correlation);
    a.threshold = i < 3 ? perc.translation_threshold[i] : perc.rotation_threshold[i - 3];
    size_t above = 0;
    for (size_t k = 0; k < m; ++k) above += std::abs(sm_p[i][k] - ac_p[i][k]) > a.threshold;
    a.perceived_above_threshold = static_cast<double>(above) / static_cast<double>(m);
  }
}

}  // namespace

CueResult Cue(const MotionSeries& mo, const washout::ChainSpec& chain_in, const platform::PlatformConfig& platform_in,
              const CueOptions& o) {
  // ---- checks: everything before any work --------------------------------
  const bool att = !mo.phi.empty() || !mo.theta.empty() || !mo.psi.empty();
  const double dt_in = CheckMotion(mo, att);
  const SpecificForce sf = ResolveSpecificForce(mo, o.specific_force);
  const CueGrid g = GridOf(mo, dt_in, o.rate_hz);
  const size_t m = g.m;
  const double dt = g.dt;
  const PerceptionModel perc = o.perception ? *o.perception : LoadPerceptionFile(DefaultPerceptionFile());

  // ---- inputs at the chain's rate, through the chain ---------------------
  const washout::Hold hold = o.hold;
  const CueInputs in = InputsOf(mo, g, sf, hold, att);
  washout::ChainSpec chain = chain_in;
  chain.hold = hold;
  platform::PlatformConfig pcfg = platform_in;
  pcfg.motion_model.enabled = o.actuator;
  platform::MotionSystem ms(chain, pcfg, dt);
  ms.Reset();
  const auto& geo = ms.platform().geometry();
  const platform::Legs l0 = ms.platform().neutral_legs();

  CueResult res;
  res.ticks = static_cast<int64_t>(m);
  const ChainRun run = StepChain(ms, in, dt, o.actuator, res);
  CueSides sides;
  res.table = CueTableOf(in.t, in.u, in.g_off, run.poses, run.cue_poses, run.legs, run.limited, chain.aircraft_point,
                         chain.cabin_point, dt, perc, hold, &sides);
  CompareAxes(sides, perc, m, res);

  res.motion_source = mo.source;
  res.washout_label = o.washout_label.empty() ? chain_in.source : o.washout_label;
  res.platform_label = o.platform_label.empty() ? geo.source : o.platform_label;
  res.perception_file = perc.file;
  res.perception_name = perc.name;
  res.specific_force = sf;
  res.hold = hold;
  res.file_rate_hz = g.file_rate;
  res.rate_hz = g.rate;
  res.dt = dt;
  res.actuator = o.actuator;
  res.actuator_model = pcfg.motion_model;
  res.attitude_from_file = att;
  for (int i = 0; i < 3; ++i) {
    res.aircraft_point[static_cast<size_t>(i)] = chain.aircraft_point[i];
    res.cabin_point[static_cast<size_t>(i)] = chain.cabin_point[i];
  }
  res.leg_speed_max = geo.leg_speed_max;
  res.leg_min = geo.leg_min;
  res.leg_max = geo.leg_max;
  for (int i = 0; i < 6; ++i) res.neutral_legs[static_cast<size_t>(i)] = l0[i];
  return res;
}

std::string CueCsvText(const CueResult& r) {
  const auto& tab = r.table;
  const size_t rows = tab.rows(), cols = tab.names.size();
  std::string s;
  s.reserve(rows * cols * 14 + 512);
  for (size_t c = 0; c < cols; ++c) {
    if (c) s += ',';
    s += tab.names[c];
  }
  s += '\n';
  char buf[32];
  const size_t limited_col = 19;
  for (size_t k = 0; k < rows; ++k) {
    for (size_t c = 0; c < cols; ++c) {
      if (c) s += ',';
      if (c == limited_col) {
        s += tab.columns[c][k] != 0.0 ? '1' : '0';
        continue;
      }
      s.append(buf, static_cast<size_t>(io::FormatDouble(buf, sizeof buf, tab.columns[c][k])));
    }
    s += '\n';
  }
  return s;
}

std::string CueJsonText(const CueResult& r) {
  using io::JsonNumber;
  using io::JsonString;
  static const char* axes[] = {"fx", "fy", "fz", "p", "q", "r"};
  std::ostringstream js;
  auto arr = [&](const auto& a) {
    std::string s = "[";
    for (size_t i = 0; i < a.size(); ++i) s += (i ? ", " : "") + JsonNumber(a[i]);
    return s + "]";
  };
  js << "{\n  \"settings\": {\n"
     << "    \"motion\": " << JsonString(r.motion_source) << ",\n"
     << "    \"washout\": " << JsonString(r.washout_label) << ",\n"
     << "    \"platform\": " << JsonString(r.platform_label) << ",\n"
     << "    \"perception\": " << JsonString(r.perception_file) << ",\n"
     << "    \"perception_name\": " << JsonString(r.perception_name) << ",\n"
     << "    \"specific_force\": \"" << SpecificForceName(r.specific_force) << "\",\n"
     << "    \"hold\": \"" << washout::HoldName(r.hold) << "\",\n"
     << "    \"file_rate_hz\": " << JsonNumber(r.file_rate_hz) << ",\n"
     << "    \"rate_hz\": " << JsonNumber(r.rate_hz) << ",\n"
     << "    \"dt_s\": " << JsonNumber(r.dt) << ",\n"
     << "    \"actuator\": " << (r.actuator ? "true" : "false") << ",\n";
  if (r.actuator)
    js << "    \"actuator_model\": {\"bandwidth_hz\": " << JsonNumber(r.actuator_model.bandwidth_hz)
       << ", \"damping\": " << JsonNumber(r.actuator_model.damping)
       << ", \"delay_s\": " << JsonNumber(r.actuator_model.delay_s) << "},\n";
  js << "    \"attitude\": \"" << (r.attitude_from_file ? "file" : "integrated") << "\",\n"
     << "    \"aircraft_point_m\": " << arr(r.aircraft_point) << ",\n"
     << "    \"cabin_point_m\": " << arr(r.cabin_point) << "\n  },\n"
     << "  \"ticks\": " << r.ticks << ",\n"
     << "  \"limited_ticks\": " << r.limited_ticks << ",\n"
     << "  \"washout_limited_ticks\": " << r.washout_limited_ticks << ",\n"
     << "  \"fk_faults\": " << r.fk_faults << ",\n"
     << "  \"axes\": {";
  for (size_t i = 0; i < 6; ++i) {
    const auto& a = r.axes[i];
    js << (i ? ",\n" : "\n") << "    \"" << axes[i] << "\": {\"rms_difference\": " << JsonNumber(a.rms_difference)
       << ", \"correlation\": " << JsonNumber(a.correlation)
       << ", \"perceived_rms_difference\": " << JsonNumber(a.perceived_rms_difference)
       << ", \"perceived_correlation\": " << JsonNumber(a.perceived_correlation)
       << ", \"threshold\": " << JsonNumber(a.threshold)
       << ", \"perceived_above_threshold\": " << JsonNumber(a.perceived_above_threshold) << "}";
  }
  js << "\n  },\n  \"units\": {\"fx\": \"m/s^2\", \"fy\": \"m/s^2\", \"fz\": \"m/s^2\", \"p\": \"rad/s\", \"q\": "
        "\"rad/s\", \"r\": \"rad/s\", \"peak_leg_speed\": \"m/s\", \"stroke_used\": \"fraction of the stroke from "
        "neutral to the end approached\"},\n"
     << "  \"legs\": {\"stroke_used\": " << arr(r.stroke_used) << ", \"peak_leg_speed\": " << arr(r.peak_leg_speed)
     << ", \"leg_speed_max\": " << JsonNumber(r.leg_speed_max) << ", \"leg_min\": " << JsonNumber(r.leg_min)
     << ", \"leg_max\": " << JsonNumber(r.leg_max) << ", \"neutral\": " << arr(r.neutral_legs) << "}\n}\n";
  return js.str();
}

void WriteCueFiles(const CueResult& r, const std::string& dir) {
  const std::string csv = CueCsvText(r), json = CueJsonText(r);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create directory: " + ec.message());
  io::WriteTextFile((fs::path(dir) / "cue.csv").string(), csv);
  io::WriteTextFile((fs::path(dir) / "cue.json").string(), json);
}

}  // namespace cybercue::cueing
