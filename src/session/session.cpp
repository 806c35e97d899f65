#include "cybercue/session/session.h"

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <thread>

#include "cybercue/config/pilot_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/error.h"
#include "cybercue/host/host_loop.h"
#include "cybercue/host/run_setup.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/io/text.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/session/asymptote.h"
#include "cybercue/session/latin_square.h"
#include "cybercue/session/manifest.h"
#include "cybercue/transport/lcm_bus.h"
#include "cybercue/transport/messages.h"
#include "cybercue/units.h"

namespace cybercue::session {
namespace fs = std::filesystem;
namespace ph = transport::session_phase;

namespace {

constexpr int kOperatorAbort = -1;  // HostIo.stop value of an operator abort (signals are > 0)
constexpr const char* kManifestName = "session.json";
constexpr const char* kPartSuffix = ".part";  // the host's LCM log while the run flies
// Stick publishers the session keeps track of: a bus flooded with made-up
// publisher ids must not grow its memory without bound.
constexpr size_t kMaxStickPublishers = 64;

// Written by the signal handler: the last signal, and the host's stop flag.
std::atomic<int> g_signal{0};
std::atomic<int> g_run_stop{0};

extern "C" void OnStopSignal(int sig) {
  g_signal.store(sig, std::memory_order_relaxed);
  g_run_stop.store(sig, std::memory_order_relaxed);
}

void CheckSubjectName(const std::string& s) {
  bool ok = !s.empty() && s.size() <= 64 && s[0] != '.';
  for (char c : s) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
  if (!ok)
    throw InputError("--subject '" + s +
                     "': must be a folder name of 1-64 letters, digits, '_', '-' or '.', not "
                     "starting with '.'");
}

// ---------------------------------------------------------------------------
// session_t publisher: 10 Hz and on every change, from its own thread. Every
// change is queued, so none is lost however fast phases follow each other
// (a fast-clock dry run changes phase within microseconds); with nothing
// queued the current state is repeated every 100 ms.
class Publisher {
 public:
  // Every message carries session_id and flags, the first (sent at once,
  // before the session's first state) too.
  Publisher(transport::LcmBus& bus, int64_t session_id, int32_t flags) : bus_(bus) {
    msg_.score = std::numeric_limits<double>::quiet_NaN();
    msg_.session_id = session_id;
    msg_.flags = flags;
    thread_ = std::thread([this] { Loop(); });
  }
  ~Publisher() {
    {
      std::lock_guard<std::mutex> l(m_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  template <class F>
  void Update(F&& f) {
    {
      std::lock_guard<std::mutex> l(m_);
      f(msg_);
      queue_.push_back(msg_);
    }
    cv_.notify_all();
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> l(m_);
    auto next = std::chrono::steady_clock::now();
    for (;;) {
      cv_.wait_until(l, next, [this] { return !queue_.empty() || done_; });
      std::deque<transport::SessionMsg> batch;
      batch.swap(queue_);
      const bool done = done_;
      const bool repeat = batch.empty();
      if (repeat) batch.push_back(msg_);
      l.unlock();
      for (auto& m : batch) {
        m.utime = rt::RealtimeUs();
        m.seq = seq_++;
        bus_.Publish(m);  // a lost message is repaired by the next one, 100 ms later
      }
      l.lock();
      if (done && queue_.empty()) break;
      next = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
    }
  }

  transport::LcmBus& bus_;
  std::mutex m_;
  std::condition_variable cv_;
  transport::SessionMsg msg_;
  std::deque<transport::SessionMsg> queue_;
  bool done_ = false;
  int64_t seq_ = 0;
  std::thread thread_;
};

// ---------------------------------------------------------------------------
// Operator keys, one per line, read in their own thread.
enum class Cmd { kStart, kPause, kAbort, kQuit, kEof };

class OperatorInput {
 public:
  OperatorInput(int fd, std::FILE* console) : fd_(fd), console_(console) {
    if (fd_ >= 0) thread_ = std::thread([this] { Loop(); });
  }
  ~OperatorInput() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  // While a run flies, 'a' stops the host directly (the session thread is in
  // RunHost); otherwise keys queue for the session thread.
  void SetRunning(bool r) { running_.store(r); }
  // Waits up to `ms` for a key; nullopt on timeout.
  std::optional<Cmd> Next(int ms) {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait_for(l, std::chrono::milliseconds(ms), [this] { return !q_.empty(); });
    if (q_.empty()) return std::nullopt;
    const Cmd c = q_.front();
    q_.pop_front();
    return c;
  }
  bool eof() const { return eof_.load(); }
  bool PauseAfterRun() { return pause_after_run_.exchange(false); }

 private:
  void Push(Cmd c) {
    {
      std::lock_guard<std::mutex> l(m_);
      q_.push_back(c);
    }
    cv_.notify_all();
  }
  void Line(const std::string& raw) {
    std::string s;
    for (char c : raw)
      if (!std::isspace(static_cast<unsigned char>(c))) s += static_cast<char>(std::tolower(c));
    if (running_.load()) {
      if (s == "a") {
        int expect = 0;
        g_run_stop.compare_exchange_strong(expect, kOperatorAbort);
        std::fprintf(console_, "session: abort: parking\n");
      } else if (s == "p") {
        pause_after_run_.store(true);
        std::fprintf(console_, "session: pause after this run\n");
      } else {
        std::fprintf(console_, "session: during a run: a abort, p pause after the run\n");
      }
      return;
    }
    if (s.empty())
      Push(Cmd::kStart);
    else if (s == "p")
      Push(Cmd::kPause);
    else if (s == "a")
      Push(Cmd::kAbort);
    else if (s == "q")
      Push(Cmd::kQuit);
    else
      std::fprintf(console_, "session: unknown key '%s' (Enter start, p pause, a abort, q quit)\n", s.c_str());
  }
  void Loop() {
    std::string line;
    char buf[256];
    while (!stop_.load()) {
      pollfd p{fd_, POLLIN, 0};
      const int r = ::poll(&p, 1, 100);
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) {
        if (r < 0) break;
        continue;
      }
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      for (ssize_t i = 0; i < n; ++i) {
        if (buf[i] == '\n') {
          Line(line);
          line.clear();
        } else {
          line += buf[i];
        }
      }
    }
    if (!stop_.load()) {
      eof_.store(true);
      Push(Cmd::kEof);
    }
  }

  int fd_;
  std::FILE* console_;
  std::thread thread_;
  std::atomic<bool> stop_{false}, running_{false}, eof_{false}, pause_after_run_{false};
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<Cmd> q_;
};

// ---------------------------------------------------------------------------
// Files of a run, relative to the subject folder.
struct RunPaths {
  std::string stem;  // rep3 | run3
  fs::path dir;      // condition folder or its training/
  fs::path csv, lcm, part;
  std::string rel_csv, rel_lcm, rel_part;
};

RunPaths PathsFor(const fs::path& subject_dir, const std::string& condition, const std::string& kind, int index) {
  RunPaths p;
  const bool training = kind == kTraining;
  p.stem = (training ? "run" : "rep") + std::to_string(index);
  const fs::path rel_dir = training ? fs::path(condition) / "training" : fs::path(condition);
  p.dir = subject_dir / rel_dir;
  p.rel_csv = (rel_dir / (p.stem + ".csv")).string();
  p.rel_lcm = (rel_dir / (p.stem + ".lcm")).string();
  p.rel_part = p.rel_lcm + kPartSuffix;
  p.csv = subject_dir / p.rel_csv;
  p.lcm = subject_dir / p.rel_lcm;
  p.part = subject_dir / p.rel_part;
  return p;
}

// Moves a file of an aborted run into <condition>/aborted/ under a name that
// cannot collide: <stem>-a<serial><ext>. Returns the new relative path.
std::string MoveToAborted(const fs::path& subject_dir, const std::string& rel, const std::string& condition,
                          int serial) {
  const fs::path from = subject_dir / rel;
  const fs::path adir = subject_dir / condition / "aborted";
  fs::create_directories(adir);
  std::string name = from.filename().string();
  const size_t dot = name.find('.');
  const std::string stem = dot == std::string::npos ? name : name.substr(0, dot);
  std::string ext = dot == std::string::npos ? "" : name.substr(dot);
  if (ext.size() > 5 && ext.substr(ext.size() - 5) == kPartSuffix) ext.resize(ext.size() - 5);
  fs::path to = adir / (stem + "-a" + std::to_string(serial) + ext);
  for (int k = 2; fs::exists(to); ++k)
    to = adir / (stem + "-a" + std::to_string(serial) + "-" + std::to_string(k) + ext);
  fs::rename(from, to);
  return fs::relative(to, subject_dir).string();
}

int IndexFromStem(const std::string& name) {
  size_t i = 0;
  while (i < name.size() && !std::isdigit(static_cast<unsigned char>(name[i]))) ++i;
  int v = 0;
  for (; i < name.size() && std::isdigit(static_cast<unsigned char>(name[i])); ++i) v = v * 10 + (name[i] - '0');
  return v;
}

int64_t RandomNonzero64() {
  std::random_device rd;
  for (;;) {
    const uint64_t v = (static_cast<uint64_t>(rd()) << 32) ^ static_cast<uint64_t>(rd());
    if (v != 0) return static_cast<int64_t>(v);
  }
}

std::string InputFile(const std::vector<InputHash>& v, const std::string& role) {
  for (const auto& h : v)
    if (h.role == role) return h.hash;
  return "";
}

// ---------------------------------------------------------------------------
class Session {
 public:
  explicit Session(const SessionOptions& o) : o_(o) {}
  ~Session() {
    rx_stop_.store(true);
    if (rx_.joinable()) rx_.join();
  }
  int Run();

 private:
  // What the session knows of one stick publisher: its last stick_info_t and
  // the valid samples seen while the current run flies.
  struct StickSeen {
    std::optional<transport::StickInfoMsg> info;
    int64_t run_samples = 0, run_synthetic = 0;
  };
  // The verdict on a publisher: a cockpit reading a device, or not (why).
  struct StickVerdict {
    bool device = false;
    std::string why;  // when not a device: one clause for the console
    std::optional<transport::StickInfoMsg> info;
  };
  enum class Wait { kElapsed, kCancelled, kStop };

  void Prepare();
  void Recover();
  void Save() {
    UpdateTrainingEnds();
    m_.updated_utc = UtcNow();
    WriteManifest(manifest_path_.string(), m_);
  }
  void UpdateTrainingEnds();
  void OnStick(const transport::StickMsg& m);
  void OnStickInfo(const transport::StickInfoMsg& m);
  StickVerdict Verdict(int64_t publisher_id, bool synthetic_flag) const;  // takes stick_mu_
  // Human: whether the stick now on the bus may start a run (says why not).
  bool StickAllowsStart();
  // The run's stick, from what the receiver counted while it flew.
  StickProvenance RunStick();
  void Say(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  bool HaveCompleted(const std::string& c, const std::string& kind, int index) const;
  std::vector<double> TrainingScores(const std::string& c) const;
  int NextIndex(const std::string& c, const std::string& kind) const;
  int Completed(const std::string& c, const std::string& kind) const;
  int AbortSerial() const { return static_cast<int>(m_.aborted.size()) + 1; }
  // Counts down `seconds` in `phase` (pauses freeze it). kCancelled: 'a'.
  Wait Timed(int32_t phase, double seconds, const std::string& text);
  // Human: waits for Enter. Pilot: returns at once unless paused.
  Wait WaitForStart(const std::string& text);
  Wait Paused();
  Wait HandleIdleCmd(Cmd c, bool& paused);
  int StopCode() const;
  // Flies one run; returns an exit code to end the session with, or -1 to go on.
  int FlyRun(size_t ci, const std::string& kind, int index, int runs);
  // FlyRun's stages.
  static constexpr int kFlyAgain = -2;
  RunRecord BeginRun(const std::string& cond, const std::string& kind, int index, const RunPaths& rp);
  host::HostResult FlyHost(size_t ci, const RunRecord& rec, const RunPaths& rp);
  int KeepRun(RunRecord& rec, const host::HostResult& res, const RunPaths& rp, const std::string& label);
  int AbortRun(const RunRecord& rec, const host::HostResult& res, const RunPaths& rp, const std::string& label,
               bool refused);
  bool AllDone() const;
  void Publish(int32_t phase, const std::string& text, double countdown = 0) {
    pub_->Update([&](transport::SessionMsg& m) {
      m.phase = phase;
      m.subject = o_.subject;
      m.condition = cur_condition_;
      m.kind = cur_kind_;
      m.run = cur_run_;
      m.runs = cur_runs_;
      m.countdown_s = countdown;
      m.score = last_score_;
      m.text = text;
      m.session_id = session_id_;
      // Blind: the condition's name never goes to the pilot station (the
      // texts name none; the console does).
      m.flags = p_.blind ? transport::session_flags::kBlind : 0;
      if (p_.blind) m.condition.clear();
    });
  }

  const SessionOptions& o_;
  Protocol p_;
  std::vector<host::RunSetup> setups_;  // by protocol condition index
  host::HostParams hp_;
  fs::path subject_dir_, manifest_path_;
  Manifest m_;
  std::unique_ptr<transport::LcmBus> session_bus_;
  std::unique_ptr<Publisher> pub_;
  std::unique_ptr<OperatorInput> in_;
  // Human sessions: the cockpit's stick, watched between runs (last valid
  // sample, CLOCK_MONOTONIC ns; -1 none yet) by a receiver on session_bus_.
  std::atomic<int64_t> last_stick_ns_{-1};
  std::atomic<int64_t> last_stick_publisher_{0};
  std::atomic<bool> last_stick_synthetic_{false};
  std::atomic<bool> run_watch_{false};  // count samples per publisher (a run flies)
  mutable std::mutex stick_mu_;
  std::map<int64_t, StickSeen> sticks_;  // by publisher_id, under stick_mu_
  std::set<std::string> said_;           // provenance notes already printed
  std::string protocol_stick_hash_;      // fnv1a64 of the protocol's stick_profile ("" none)
  const int64_t session_id_ = RandomNonzero64();
  std::atomic<bool> rx_stop_{false};
  std::thread rx_;
  std::set<std::string> warned_;  // host warnings already printed
  bool pilot_ = false;
  double countdown_s_ = 0, score_s_ = 0, break_s_ = 0;
  bool paused_ = false;
  std::string cur_condition_;
  int32_t cur_kind_ = transport::session_kind::kNone;
  int cur_run_ = 0, cur_runs_ = 0;
  double last_score_ = std::numeric_limits<double>::quiet_NaN();
};

void Session::Say(const char* fmt, ...) {
  std::va_list ap;
  va_start(ap, fmt);
  std::fputs("session: ", o_.console);
  std::vfprintf(o_.console, fmt, ap);
  std::fputc('\n', o_.console);
  std::fflush(o_.console);
  va_end(ap);
}

bool Session::HaveCompleted(const std::string& c, const std::string& kind, int index) const {
  for (const auto& r : m_.runs)
    if (r.condition == c && r.kind == kind && r.index == index) return true;
  return false;
}

int Session::Completed(const std::string& c, const std::string& kind) const {
  int n = 0;
  for (const auto& r : m_.runs) n += (r.condition == c && r.kind == kind);
  return n;
}

std::vector<double> Session::TrainingScores(const std::string& c) const {
  std::vector<std::pair<int, double>> v;
  for (const auto& r : m_.runs)
    if (r.condition == c && r.kind == kTraining) v.emplace_back(r.index, r.score);
  std::sort(v.begin(), v.end());
  std::vector<double> s;
  for (const auto& [i, x] : v) s.push_back(x);
  return s;
}

int Session::NextIndex(const std::string& c, const std::string& kind) const {
  int i = 1;
  while (HaveCompleted(c, kind, i)) ++i;
  return i;
}

void Session::Prepare() {
  CheckSubjectName(o_.subject);
  pilot_ = !o_.pilot.empty();
  if (o_.fast_clock && !(pilot_ && o_.no_platform))
    throw InputError(
        "--fast-clock: only with --pilot and --no-platform (tests and dry runs; never "
        "with a human or a platform)");
  if (o_.data.empty()) throw InputError("--data: empty path");
  ProtocolOptions po;
  po.pilot = pilot_;
  po.config = o_.config;
  po.platform = o_.platform;
  p_ = LoadProtocol(o_.protocol, po);
  if (pilot_) (void)config::LoadPilotFile(o_.pilot);  // fails now, naming the file, not at run 1

  for (const auto& c : p_.conditions) {
    host::RunSetup s = host::ResolveRun(p_.config, c, p_.platform);
    s.cfg.task.duration = p_.run_length_s;
    setups_.push_back(std::move(s));
  }
  hp_.run_ticks = setups_.front().cfg.task.ticks();
  hp_.platform_on = !o_.no_platform;
  hp_.fast_clock = o_.fast_clock;
  hp_.keep_rows = true;
  hp_.rt = o_.rt;
  hp_.Validate();
  countdown_s_ = o_.fast_clock ? 0.0 : p_.countdown_s;
  score_s_ = o_.fast_clock ? 0.0 : p_.score_s;
  break_s_ = o_.fast_clock ? 0.0 : p_.break_s;

  // Inputs, hashed: what defines the runs, plus the stick profile.
  const config::TaskConfig& cfg = setups_.front().cfg;
  std::vector<InputHash> inputs;
  auto add = [&](const std::string& role, const std::string& file) { inputs.push_back({role, file, HashFile(file)}); };
  add("protocol", p_.file);
  add("config", cfg.file);
  add("platform", !p_.platform.empty()         ? p_.platform
                  : !cfg.platform_file.empty() ? cfg.platform_file
                                               : config::DefaultPlatformFile());
  if (pilot_) add("pilot", o_.pilot);
  if (!p_.stick_profile.empty()) add("stick_profile", p_.stick_profile);

  subject_dir_ = fs::path(o_.data) / o_.subject;
  manifest_path_ = subject_dir_ / kManifestName;
  if (fs::exists(manifest_path_)) {
    m_ = ReadManifest(manifest_path_.string());
    const std::string mf = manifest_path_.string();
    if (m_.subject != o_.subject) throw InputError(mf + ": subject is '" + m_.subject + "', not '" + o_.subject + "'");
    if (m_.mode != (pilot_ ? "pilot" : "human"))
      throw InputError(mf + ": the session was started " +
                       (m_.mode == "pilot" ? "with --pilot (simulated pilot)" : "with a human subject") +
                       "; resume it the same way");
    // What defines the runs must not change mid-session; the stick profile
    // may (a recalibration between runs), and is re-recorded.
    for (const char* role : {"protocol", "config", "platform", "pilot"}) {
      const std::string was = InputFile(m_.inputs, role), now = InputFile(inputs, role);
      if (was != now) {
        std::string file;
        for (const auto& h : inputs)
          if (h.role == role) file = h.file;
        throw InputError(mf + ": the " + std::string(role) + (file.empty() ? "" : " file " + file) +
                         " changed since the session started (" + (was.empty() ? "none" : was) + ", now " +
                         (now.empty() ? "none" : now) + "); restore it, or start a new subject folder");
      }
    }
    std::vector<std::string> sorted_was = m_.order, sorted_now = p_.conditions;
    std::sort(sorted_was.begin(), sorted_was.end());
    std::sort(sorted_now.begin(), sorted_now.end());
    if (sorted_was != sorted_now)
      throw InputError(mf + ": order [" + io::Join(m_.order) + "] does not match the protocol's conditions");
    m_.inputs = inputs;
    m_.blind = p_.blind;
  } else {
    if (fs::exists(subject_dir_) && !fs::is_empty(subject_dir_))
      throw InputError(subject_dir_.string() + ": exists and holds files but no " + kManifestName +
                       "; move it away or choose another --subject");
    m_ = Manifest{};
    m_.cybercue_version = Version();
    m_.subject = o_.subject;
    m_.subject_index = p_.subject_index ? *p_.subject_index : DefaultSubjectIndex(o_.data, o_.subject);
    m_.order_source = p_.order.empty() ? "latin_square" : "protocol";
    m_.order = SubjectOrder(p_, m_.subject_index);
    m_.mode = pilot_ ? "pilot" : "human";
    m_.seed = p_.seed;
    m_.inputs = inputs;
    m_.blind = p_.blind;
    m_.created_utc = UtcNow();
  }
  m_.allow_synthetic_stick = o_.allow_synthetic_stick;
  protocol_stick_hash_ = InputFile(inputs, "stick_profile");
  // Opens the LCM provider before anything is written (a bad URL is an input error).
  session_bus_ = std::make_unique<transport::LcmBus>(o_.lcm_url);
}

void Session::Recover() {
  // Temporaries of a manifest write that a kill cut short (io::AtomicFile):
  // the manifest itself is whole (rename), these are never needed.
  for (const auto& e : fs::directory_iterator(subject_dir_))
    if (e.is_regular_file() && e.path().filename().string().rfind(std::string(kManifestName) + ".tmp.", 0) == 0)
      fs::remove(e.path());
  // A run that was flying when the process ended (kill, crash, power loss).
  if (m_.in_progress) {
    AbortRecord a;
    a.run = *m_.in_progress;
    a.reason = "interrupted";
    a.detail = "the session ended during this run (kill, crash or power loss)";
    const int serial = AbortSerial();
    std::vector<std::string> moved;
    for (const auto& rel : a.run.files)
      if (fs::exists(subject_dir_ / rel)) moved.push_back(MoveToAborted(subject_dir_, rel, a.run.condition, serial));
    a.run.files = moved;
    Say("%s %s run %d was interrupted: recorded as aborted, %zu file(s) moved to %s/aborted/", a.run.condition.c_str(),
        a.run.kind.c_str(), a.run.index, moved.size(), a.run.condition.c_str());
    m_.aborted.push_back(std::move(a));
    m_.in_progress.reset();
  }
  // Completed runs whose files are gone are not completed.
  for (size_t i = 0; i < m_.runs.size();) {
    const RunRecord& r = m_.runs[i];
    std::vector<std::string> missing, present;
    for (const auto& f : r.files) (fs::exists(subject_dir_ / f) ? present : missing).push_back(f);
    if (missing.empty()) {
      ++i;
      continue;
    }
    AbortRecord a;
    a.run = r;
    a.reason = "files missing";
    a.detail = "missing " + io::Join(missing) + "; the run is flown again";
    const int serial = AbortSerial();
    a.run.files.clear();
    for (const auto& f : present) a.run.files.push_back(MoveToAborted(subject_dir_, f, r.condition, serial));
    Say("warning: %s %s run %d: %s", r.condition.c_str(), r.kind.c_str(), r.index, a.detail.c_str());
    m_.aborted.push_back(std::move(a));
    m_.runs.erase(m_.runs.begin() + static_cast<long>(i));
  }
  // Stray files (temporaries of a killed writer, a run saved but not yet in
  // the manifest): kept apart, never counted.
  std::set<std::string> known;
  for (const auto& r : m_.runs)
    for (const auto& f : r.files) known.insert(f);
  for (const auto& c : m_.order) {
    for (const auto& [sub, kind] : {std::pair<std::string, const char*>{"", kMeasurement}, {"training", kTraining}}) {
      const fs::path dir = subject_dir_ / c / sub;
      if (!fs::is_directory(dir)) continue;
      std::vector<fs::path> stray;
      for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && !known.count(fs::relative(e.path(), subject_dir_).string()))
          stray.push_back(e.path());
      std::sort(stray.begin(), stray.end());
      for (const auto& f : stray) {
        AbortRecord a;
        a.run.condition = c;
        a.run.kind = kind;
        a.run.index = IndexFromStem(f.filename().string());
        a.run.start_utc = "";
        a.reason = "interrupted";
        a.detail = "stray file " + f.filename().string() + " without a completed run in the manifest";
        a.run.files.push_back(MoveToAborted(subject_dir_, fs::relative(f, subject_dir_).string(), c, AbortSerial()));
        Say("%s: moved to %s", a.detail.c_str(), a.run.files.back().c_str());
        m_.aborted.push_back(std::move(a));
      }
    }
  }
}

int Session::StopCode() const {
  const int s = g_signal.load();
  return s > 0 ? 128 + s : 0;
}

Session::Wait Session::HandleIdleCmd(Cmd c, bool& paused) {
  switch (c) {
    case Cmd::kPause:
      paused = !paused;
      Say(paused ? "paused (p or Enter to go on)" : "going on");
      return Wait::kElapsed;
    case Cmd::kAbort:
      return Wait::kCancelled;
    case Cmd::kQuit:
    case Cmd::kEof:
      return Wait::kStop;
    case Cmd::kStart:
      if (paused) {
        paused = false;
        Say("going on");
      }
      return Wait::kElapsed;
  }
  return Wait::kElapsed;
}

Session::Wait Session::Paused() {
  Publish(ph::kPaused, "paused");
  while (paused_) {
    if (g_signal.load()) return Wait::kStop;
    const auto c = in_->Next(100);
    if (!c) continue;
    if (*c == Cmd::kEof) {
      // Nobody can un-pause: end here, resumable.
      return Wait::kStop;
    }
    const Wait w = HandleIdleCmd(*c, paused_);
    if (w == Wait::kStop) return w;
  }
  return Wait::kElapsed;
}

Session::Wait Session::Timed(int32_t phase, double seconds, const std::string& text) {
  double left = seconds;
  auto last = std::chrono::steady_clock::now();
  Publish(phase, text, left);
  for (;;) {
    if (g_signal.load()) return Wait::kStop;
    if (paused_) {
      if (Paused() == Wait::kStop) return Wait::kStop;
      last = std::chrono::steady_clock::now();
      Publish(phase, text, left);
    }
    if (left <= 0) return Wait::kElapsed;
    const auto c = in_->Next(static_cast<int>(std::min(100.0, left * 1000.0)) + 1);
    const auto now = std::chrono::steady_clock::now();
    left -= std::chrono::duration<double>(now - last).count();
    last = now;
    if (c) {
      if (*c == Cmd::kEof) continue;  // a closed stdin does not stop a timed phase
      const Wait w = HandleIdleCmd(*c, paused_);
      if (w != Wait::kElapsed) return w;
    }
    Publish(phase, text, std::max(0.0, left));
  }
}

Session::Wait Session::WaitForStart(const std::string& text) {
  if (pilot_) {
    if (paused_) return Paused();
    // Keys typed during the last run or break (p, q) act now.
    while (const auto c = in_->Next(0)) {
      if (*c == Cmd::kEof) continue;
      const Wait w = HandleIdleCmd(*c, paused_);
      if (w == Wait::kStop) return w;
      if (paused_ && Paused() == Wait::kStop) return Wait::kStop;
    }
    return g_signal.load() ? Wait::kStop : Wait::kElapsed;
  }
  if (in_->eof()) {
    Say("operator input closed: nobody can start the next run");
    return Wait::kStop;
  }
  Say("%s %s: press Enter to start (p pause, a abort a run, q quit)", cur_condition_.c_str(), text.c_str());
  bool warned_no_stick = false;
  Publish(ph::kWaiting, text);
  for (;;) {
    if (g_signal.load()) return Wait::kStop;
    const auto c = in_->Next(100);
    if (!c) continue;
    if (*c == Cmd::kEof) {
      Say("operator input closed: nobody can start the next run");
      return Wait::kStop;
    }
    if (*c == Cmd::kStart && !paused_) {
      // A run without the cockpit's stick would fade to zero and fault:
      // warn once per run, a second Enter starts anyway.
      const int64_t last = last_stick_ns_.load();
      if (!warned_no_stick && (last < 0 || rt::MonotonicNs() - last > 1'000'000'000LL)) {
        warned_no_stick = true;
        Say("no valid stick on %s in the last second (is `cybercue cockpit` running with its stick?); "
            "Enter again starts anyway",
            transport::kStickChannel);
        continue;
      }
      if (last >= 0 && !StickAllowsStart()) continue;
      return Wait::kElapsed;
    }
    const Wait w = HandleIdleCmd(*c, paused_);
    if (w == Wait::kStop) return w;
    Publish(paused_ ? ph::kPaused : ph::kWaiting, paused_ ? "paused" : text);
  }
}

bool Session::AllDone() const {
  for (const auto& c : m_.order)
    if (!TrainingDone(TrainingScores(c), p_.training) || Completed(c, kMeasurement) < p_.measurement_runs) return false;
  return true;
}

int Session::FlyRun(size_t ci, const std::string& kind, int index, int runs) {
  const std::string& cond = p_.conditions[ci];
  const bool training = kind == kTraining;
  cur_condition_ = cond;
  cur_kind_ = training ? transport::session_kind::kTraining : transport::session_kind::kMeasurement;
  cur_run_ = index;
  cur_runs_ = runs;
  const std::string label = kind + " run " + std::to_string(index) + " of " + std::to_string(runs);

  for (;;) {  // until the run completes (an operator abort flies it again)
    Wait w = WaitForStart(label);
    if (w == Wait::kStop) return StopCode();
    if (w == Wait::kCancelled) continue;
    w = Timed(ph::kCountdown, countdown_s_, label);
    if (w == Wait::kStop) return StopCode();
    if (w == Wait::kCancelled) {
      Say("countdown cancelled");
      if (pilot_) paused_ = true;
      continue;
    }

    const RunPaths rp = PathsFor(subject_dir_, cond, kind, index);
    fs::create_directories(rp.dir);
    RunRecord rec = BeginRun(cond, kind, index, rp);
    // Stale signal or abort from before the run must not stop it; a signal
    // that is pending still does.
    g_run_stop.store(g_signal.load());
    Publish(ph::kRunning, label);
    Say("%s %s: running (%.0f s)", cond.c_str(), label.c_str(), p_.run_length_s);
    const host::HostResult res = FlyHost(ci, rec, rp);
    rec.end_utc = UtcNow();
    if (pilot_) {
      rec.stick = StickProvenance{};
      rec.stick->source = "simulated_pilot";
    } else {
      rec.stick = RunStick();
      rec.synthetic_stick = rec.stick->source != "device";
    }
    // A human run whose stick was not a cockpit's device never counts, unless
    // the operator asked for a rehearsal (--allow-synthetic-stick).
    const bool refused = !pilot_ && rec.synthetic_stick && !o_.allow_synthetic_stick;
    for (const auto& wmsg : res.warnings)
      if (warned_.insert(wmsg).second) Say("warning: %s", wmsg.c_str());  // once per session

    if (res.completed && res.fault == host::FaultCode::kNone && !refused) return KeepRun(rec, res, rp, label);
    const int code = AbortRun(rec, res, rp, label, refused);
    if (code != kFlyAgain) return code;
  }
}

// The manifest's record of a run about to fly, saved as in progress.
RunRecord Session::BeginRun(const std::string& cond, const std::string& kind, int index, const RunPaths& rp) {
  RunRecord rec;
  rec.condition = cond;
  rec.kind = kind;
  rec.index = index;
  rec.platform_on = hp_.platform_on;
  if (pilot_) rec.seed = SessionRunSeed(p_.seed, o_.subject, cond, kind, index);
  rec.start_utc = UtcNow();
  rec.files = {rp.rel_part, rp.rel_csv, rp.rel_lcm};  // what an interruption may leave
  m_.in_progress = rec;
  Save();
  return rec;
}

// One run of the host (the simulated pilot's, or the live stick's), its LCM
// log written to rp.part; the stick's per-run counters reset first.
host::HostResult Session::FlyHost(size_t ci, const RunRecord& rec, const RunPaths& rp) {
  host::HostResult res;
  {
    auto bus = std::make_unique<transport::LcmBus>(o_.lcm_url);
    auto log = std::make_unique<transport::LcmLogWriter>(rp.part.string());
    std::unique_ptr<pilot::SimulatedPilot> pilot;
    if (pilot_) pilot = host::MakePilot(setups_[ci], o_.pilot, *rec.seed, true);
    host::HostIo io;
    io.bus = bus.get();
    io.log = log.get();
    io.source = pilot.get();
    io.live_stick = !pilot_;
    io.stop = &g_run_stop;
    if (!pilot_) {
      std::lock_guard<std::mutex> l(stick_mu_);
      for (auto& [id, seen] : sticks_) seen.run_samples = seen.run_synthetic = 0;
      run_watch_.store(true);
    }
    in_->SetRunning(true);
    res = host::RunHost(setups_[ci], hp_, io);
    in_->SetRunning(false);
    run_watch_.store(false);
  }  // the log is flushed and closed here
  return res;
}

// A completed run: its CSV and log kept, its score shown, the score and break
// phases. -1 to go on, or the stop code.
int Session::KeepRun(RunRecord& rec, const host::HostResult& res, const RunPaths& rp, const std::string& label) {
  const std::string& cond = rec.condition;
  const bool training = rec.kind == kTraining;
  io::WriteRunCsv(rp.csv.string(), res.rows);
  fs::rename(rp.part, rp.lcm);
  rec.score = res.rms_e * kRadToDeg;
  rec.files = {rp.rel_csv, rp.rel_lcm};
  m_.runs.push_back(rec);
  m_.in_progress.reset();
  last_score_ = rec.score;
  char extra[160] = "";
  if (training) {
    const auto s = TrainingScores(cond);
    const double spread = SpreadPct(s, p_.training.last);
    if (std::isfinite(spread))
      std::snprintf(extra, sizeof extra, "; spread of the last %d scores %.1f %% (asymptote: < %g %%)%s",
                    p_.training.last, spread, p_.training.change_pct,
                    TrainingDone(s, p_.training) ? ", training done" : "");
  }
  const bool done = AllDone();
  if (done) m_.complete = true;
  Save();
  char sb[64];
  std::snprintf(sb, sizeof sb, "%.3f", rec.score);
  Say("%s %s: score (RMS e) %s deg%s", cond.c_str(), label.c_str(), sb, extra);
  if (Timed(ph::kScore, score_s_, "score " + std::string(sb) + " deg") == Wait::kStop) return StopCode();
  if (in_->PauseAfterRun()) paused_ = true;
  if (done) return -1;
  if (Timed(ph::kBreak, break_s_, "break") == Wait::kStop) return StopCode();
  return -1;
}

// An aborted run (operator, signal, fault, or a refused synthetic stick),
// kept apart and never a repetition. kFlyAgain to fly it again, or the exit
// code (a fault's, a signal's, or the stop code).
int Session::AbortRun(const RunRecord& rec, const host::HostResult& res, const RunPaths& rp, const std::string& label,
                      bool refused) {
  const std::string& cond = rec.condition;
  AbortRecord a;
  a.run = rec;
  a.run.score = res.run_ticks > 0 ? res.rms_e * kRadToDeg : std::nan("");
  a.ticks = res.run_ticks;
  const int serial = AbortSerial();
  std::vector<std::string> files;
  if (!res.rows.empty()) {
    const fs::path adir = subject_dir_ / cond / "aborted";
    fs::create_directories(adir);
    const std::string rel = (fs::path(cond) / "aborted" / (rp.stem + "-a" + std::to_string(serial) + ".csv")).string();
    io::WriteRunCsv((subject_dir_ / rel).string(), res.rows);
    files.push_back(rel);
  }
  if (fs::exists(rp.part)) files.push_back(MoveToAborted(subject_dir_, rp.rel_part, cond, serial));
  a.run.files = files;
  int code = -1;
  if (res.fault != host::FaultCode::kNone) {
    a.reason = "fault";
    a.detail = host::FaultName(res.fault);
    code = host::kFaultExitCode;
  } else if (res.completed && refused) {
    a.reason = "synthetic stick";
    a.detail = "the run's stick was not a cockpit's device (" + a.run.stick->source + ", publisher " +
               io::Hex64(a.run.stick->publisher_id) + "); --allow-synthetic-stick to rehearse with it";
  } else if (res.stop_value == kOperatorAbort) {
    a.reason = "operator abort";
    a.detail = "";
  } else {
    a.reason = "interrupted";
    a.detail = res.stop_value > 0 ? "signal " + std::string(strsignal(res.stop_value)) : "stopped";
    code = 128 + std::max(0, res.stop_value);
  }
  m_.aborted.push_back(a);
  m_.in_progress.reset();
  Save();
  Say("%s %s: aborted (%s%s%s) after %lld of %lld ticks; platform parked; kept in %s/aborted/", cond.c_str(),
      label.c_str(), a.reason.c_str(), a.detail.empty() ? "" : ": ", a.detail.c_str(),
      static_cast<long long>(res.run_ticks), static_cast<long long>(hp_.run_ticks), cond.c_str());
  if (code >= 0) {
    Publish(ph::kAborted, res.fault != host::FaultCode::kNone ? "run aborted: fault" : "run aborted");
    return code;
  }
  if (Timed(ph::kAborted, score_s_, "run aborted") == Wait::kStop) return StopCode();
  if (Timed(ph::kBreak, break_s_, "break") == Wait::kStop) return StopCode();
  return kFlyAgain;
}

void Session::UpdateTrainingEnds() {
  m_.training.clear();
  for (const auto& c : m_.order) {
    const std::vector<double> s = TrainingScores(c);
    if (!TrainingDone(s, p_.training)) continue;
    TrainingEnd t;
    t.condition = c;
    t.runs = static_cast<int>(s.size());
    t.asymptote_reached = AsymptoteReached(s, p_.training.last, p_.training.change_pct);
    t.spread_pct = SpreadPct(s, p_.training.last);
    t.max_runs_without_asymptote = t.runs >= p_.training.max_runs && !t.asymptote_reached;
    m_.training.push_back(t);
  }
}

void Session::OnStick(const transport::StickMsg& m) {
  last_stick_ns_.store(rt::MonotonicNs());
  last_stick_publisher_.store(m.publisher_id);
  last_stick_synthetic_.store((m.flags & transport::stick_flags::kSynthetic) != 0);
  if (!run_watch_.load()) return;
  std::lock_guard<std::mutex> l(stick_mu_);
  if (!sticks_.count(m.publisher_id) && sticks_.size() >= kMaxStickPublishers) return;
  StickSeen& s = sticks_[m.publisher_id];
  ++s.run_samples;
  if (m.flags & transport::stick_flags::kSynthetic) ++s.run_synthetic;
}

void Session::OnStickInfo(const transport::StickInfoMsg& m) {
  std::lock_guard<std::mutex> l(stick_mu_);
  if (!sticks_.count(m.publisher_id) && sticks_.size() >= kMaxStickPublishers) return;
  sticks_[m.publisher_id].info = m;
}

Session::StickVerdict Session::Verdict(int64_t id, bool synthetic_flag) const {
  StickVerdict v;
  {
    std::lock_guard<std::mutex> l(stick_mu_);
    const auto it = sticks_.find(id);
    if (it != sticks_.end()) v.info = it->second.info;
  }
  if (synthetic_flag) {
    v.why = "its samples are flagged synthetic";
  } else if (!v.info) {
    v.why = "it sent no stick_info_t on " + std::string(transport::kStickInfoChannel) +
            " (not a cybercue cockpit of this version?)";
  } else if (v.info->source == transport::stick_source::kSynthetic) {
    v.why = "it says it is synthetic";
  } else if (v.info->source != transport::stick_source::kDevice || v.info->device_guid.empty()) {
    v.why = "it names no device";
  } else {
    v.device = true;
  }
  if (!v.device && v.info)
    v.why += " (" + v.info->publisher + (v.info->device_name.empty() ? "" : ": " + v.info->device_name) + ")";
  return v;
}

bool Session::StickAllowsStart() {
  const int64_t id = last_stick_publisher_.load();
  const StickVerdict v = Verdict(id, last_stick_synthetic_.load());
  if (!v.device) {
    if (!o_.allow_synthetic_stick) {
      Say("refused: the stick on %s (publisher %s) is not a cockpit's device: %s. A human session needs "
          "`cybercue cockpit` with its stick; --allow-synthetic-stick rehearses with this one (its runs are "
          "marked synthetic_stick)",
          transport::kStickChannel, io::Hex64(id).c_str(), v.why.c_str());
      return false;
    }
    if (said_.insert("synthetic/" + io::Hex64(id)).second)
      Say("rehearsal (--allow-synthetic-stick): the stick (publisher %s) is not a cockpit's device: %s; its runs "
          "are marked synthetic_stick in the manifest",
          io::Hex64(id).c_str(), v.why.c_str());
  }
  // The cockpit's profile against the protocol's: said before the run (a
  // recalibration is legitimate; the run records the cockpit's).
  if (v.info && !protocol_stick_hash_.empty() && v.info->source == transport::stick_source::kDevice &&
      v.info->profile_hash != protocol_stick_hash_ && said_.insert("profile/" + v.info->profile_hash).second)
    Say("warning: the cockpit's stick profile %s (%s) is not the protocol's stick_profile %s (%s); the runs "
        "record the cockpit's",
        v.info->profile_file.c_str(), v.info->profile_hash.empty() ? "no hash" : v.info->profile_hash.c_str(),
        p_.stick_profile.c_str(), protocol_stick_hash_.c_str());
  return true;
}

StickProvenance Session::RunStick() {
  StickProvenance p;
  int64_t best = 0, best_n = -1;
  int publishers = 0;
  {
    std::lock_guard<std::mutex> l(stick_mu_);
    for (const auto& [id, seen] : sticks_)
      if (seen.run_samples > 0) {
        ++publishers;
        if (seen.run_samples > best_n) {
          best = id;
          best_n = seen.run_samples;
        }
      }
    if (best_n > 0) {
      p.samples = best_n;
      p.synthetic_samples = sticks_[best].run_synthetic;
    }
  }
  if (best_n <= 0) {
    p.source = "none";
    return p;
  }
  p.publisher_id = best;
  p.other_publishers = publishers - 1;
  const StickVerdict v = Verdict(best, p.synthetic_samples > 0);
  p.source = v.device ? "device"
             : (p.synthetic_samples > 0 || (v.info && v.info->source == transport::stick_source::kSynthetic))
                 ? "synthetic"
                 : "unknown";
  if (v.info) {
    p.session_nonce = v.info->session_nonce;
    p.publisher = v.info->publisher;
    p.device_name = v.info->device_name;
    p.device_guid = v.info->device_guid;
    p.profile_file = v.info->profile_file;
    p.profile_hash = v.info->profile_hash;
    if (!protocol_stick_hash_.empty() && !v.info->profile_hash.empty())
      p.profile_matches_protocol = v.info->profile_hash == protocol_stick_hash_;
  }
  return p;
}

int Session::Run() {
  Prepare();
  // Nothing was written before this point.
  fs::create_directories(subject_dir_);
  Recover();
  Save();
  pub_ = std::make_unique<Publisher>(*session_bus_, session_id_, p_.blind ? transport::session_flags::kBlind : 0);
  if (!pilot_) {
    session_bus_->SubscribeStick([this](const transport::StickMsg* m, const void*, int) {
      if (m && !(m->flags & transport::stick_flags::kInvalid) && std::isfinite(m->u)) OnStick(*m);
    });
    session_bus_->SubscribeStickInfo([this](const transport::StickInfoMsg& m) { OnStickInfo(m); });
    rx_ = std::thread([this] {
      while (!rx_stop_.load())
        if (session_bus_->Handle(100) < 0) break;
    });
  }
  in_ = std::make_unique<OperatorInput>(o_.input_fd, o_.console);

  Say("subject %s (index %d), order %s (%s)%s%s", o_.subject.c_str(), m_.subject_index, io::Join(m_.order).c_str(),
      m_.order_source == "protocol" ? "protocol" : "Latin square", pilot_ ? ", simulated pilot" : "",
      o_.fast_clock ? ", fast clock: no countdowns, score displays or breaks" : "");
  if (!m_.runs.empty() || !m_.aborted.empty())
    Say("resuming: %zu run(s) completed, %zu aborted", m_.runs.size(), m_.aborted.size());

  int code = -1;
  for (size_t oi = 0; oi < m_.order.size() && code < 0; ++oi) {
    const std::string& c = m_.order[oi];
    const size_t ci =
        static_cast<size_t>(std::find(p_.conditions.begin(), p_.conditions.end(), c) - p_.conditions.begin());
    while (code < 0 && !TrainingDone(TrainingScores(c), p_.training))
      code = FlyRun(ci, kTraining, NextIndex(c, kTraining), p_.training.max_runs);
    while (code < 0 && Completed(c, kMeasurement) < p_.measurement_runs)
      code = FlyRun(ci, kMeasurement, NextIndex(c, kMeasurement), p_.measurement_runs);
  }
  if (code < 0) {
    m_.complete = true;
    Save();
    cur_kind_ = transport::session_kind::kNone;
    cur_run_ = cur_runs_ = 0;
    Publish(ph::kDone, "session complete");
    Say("session complete: %zu runs, %zu aborted; data in %s", m_.runs.size(), m_.aborted.size(),
        subject_dir_.string().c_str());
    code = 0;
  } else if (code == 0 || code >= 128) {
    Publish(ph::kIdle, "session stopped");
    Say("session stopped%s; run the same command to resume", code >= 128 ? " by a signal" : "");
  } else {
    Say("session stopped by a fault; check the platform, then run the same command to resume");
  }
  rx_stop_.store(true);
  if (rx_.joinable()) rx_.join();
  pub_.reset();  // publishes the last state
  in_.reset();
  return code;
}

}  // namespace

void InstallStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int DefaultSubjectIndex(const std::string& data_dir, const std::string& subject) {
  std::set<int> used;
  if (fs::is_directory(data_dir))
    for (const auto& e : fs::directory_iterator(data_dir)) {
      const fs::path mf = e.path() / kManifestName;
      if (!e.is_directory() || !fs::exists(mf)) continue;
      try {
        const Manifest m = ReadManifest(mf.string());
        if (e.path().filename().string() == subject) return m.subject_index;
        used.insert(m.subject_index);
      } catch (const InputError&) {
        // Another subject's unreadable manifest: its index is unknown; skip.
      }
    }
  int i = 0;
  while (used.count(i)) ++i;
  return i;
}

std::vector<std::string> SubjectOrder(const Protocol& p, int subject_index) {
  if (!p.order.empty()) return p.order;
  std::vector<std::string> o;
  for (int i : WilliamsRow(static_cast<int>(p.conditions.size()), subject_index))
    o.push_back(p.conditions[static_cast<size_t>(i)]);
  return o;
}

int RunSession(const SessionOptions& o) {
  g_signal.store(0);
  g_run_stop.store(0);
  Session s(o);
  return s.Run();
}

}  // namespace cybercue::session
