// StickReader against SDL2 virtual joysticks (headless): the published u
// follows the profile, the stream's seq / publisher_id / nonce properties,
// polling on an absolute >= 500 Hz grid, unplug -> invalid, replug -> valid,
// device selection by name and GUID, and the errors naming what SDL sees.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <SDL.h>
#include <gtest/gtest.h>

#include "cybercue/error.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/stick/stick_reader.h"

namespace cybercue::stick {
namespace {

constexpr double kTol = 1e-12;  // deg
// A guard against a hang, not a timing check: how long a test waits for a
// message it knows must come.
constexpr auto kWaitGuard = std::chrono::seconds(10);

class SdlJoysticks : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("SDL_VIDEODRIVER", "dummy", 1);
    ASSERT_EQ(SDL_Init(SDL_INIT_JOYSTICK), 0) << SDL_GetError();
  }
  void TearDown() override {
    for (SDL_Joystick* j : open_) SDL_JoystickClose(j);
    while (SDL_NumJoysticks() > 0 && SDL_JoystickIsVirtual(0)) SDL_JoystickDetachVirtual(0);
    SDL_Quit();
  }

  // Attaches a virtual joystick and opens it (to drive its axes); returns it.
  SDL_Joystick* Attach(const char* name, int naxes, Uint16 type = SDL_JOYSTICK_TYPE_FLIGHT_STICK) {
    SDL_VirtualJoystickDesc d;
    SDL_zero(d);
    d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    d.type = type;
    d.naxes = static_cast<Uint16>(naxes);
    d.nbuttons = 2;
    d.name = name;
    const int index = SDL_JoystickAttachVirtualEx(&d);
    EXPECT_GE(index, 0) << SDL_GetError();
    SDL_Joystick* j = SDL_JoystickOpen(index);
    EXPECT_NE(j, nullptr) << SDL_GetError();
    open_.push_back(j);
    return j;
  }
  // Unplugs it (SDL_JoystickDetachVirtual takes a device index).
  void Detach(SDL_Joystick* j) {
    const SDL_JoystickID id = SDL_JoystickInstanceID(j);
    for (int i = 0; i < SDL_NumJoysticks(); ++i)
      if (SDL_JoystickGetDeviceInstanceID(i) == id) {
        ASSERT_EQ(SDL_JoystickDetachVirtual(i), 0) << SDL_GetError();
        break;
      }
    SDL_JoystickClose(j);
    open_.erase(std::find(open_.begin(), open_.end(), j));
  }
  static void SetAxis(SDL_Joystick* j, int axis, int raw) {
    ASSERT_EQ(SDL_JoystickSetVirtualAxis(j, axis, static_cast<Sint16>(raw)), 0) << SDL_GetError();
  }

  std::vector<SDL_Joystick*> open_;
};

// Collects what the reader publishes (the callback runs on its thread).
class Sink {
 public:
  void operator()(const transport::StickMsg& m) {
    std::lock_guard<std::mutex> lock(mu_);
    msgs_.push_back(m);
    cv_.notify_all();
  }
  // Waits until pred holds for some message at or after index `from`; returns
  // its index, or -1 after the guard.
  int WaitFor(size_t from, const std::function<bool(const transport::StickMsg&)>& pred) {
    std::unique_lock<std::mutex> lock(mu_);
    int found = -1;
    cv_.wait_for(lock, kWaitGuard, [&] {
      for (size_t i = from; i < msgs_.size(); ++i)
        if (pred(msgs_[i])) return found = static_cast<int>(i), true;
      return false;
    });
    return found;
  }
  std::vector<transport::StickMsg> Copy() {
    std::lock_guard<std::mutex> lock(mu_);
    return msgs_;
  }
  size_t size() {
    std::lock_guard<std::mutex> lock(mu_);
    return msgs_.size();
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<transport::StickMsg> msgs_;
};

bool Valid(const transport::StickMsg& m) { return (m.flags & transport::stick_flags::kInvalid) == 0; }

// centre 1000, 20000 raw units up, 10000 down; deadband 0.2 (rescaled);
// inverted; 8 deg per full deflection (the header's equation, by hand below).
StickProfile TestProfile(const std::string& device) {
  StickProfile p;
  p.device = device;
  p.axis = 1;
  p.invert = true;
  p.gain_deg = 8.0;
  p.deadband = 0.2;
  p.centre = 1000;
  p.min = -9000;
  p.max = 21000;
  return p;
}

TEST_F(SdlJoysticks, PublishesTheProfilesUForAKnownSequence) {
  SDL_Joystick* j = Attach("cybercue test stick", 2);
  Sink sink;
  StickReader reader(TestProfile("test stick"), std::ref(sink));
  const int64_t t0_us = rt::RealtimeUs();
  reader.Start();
  // raw on axis 1 -> u by hand: d = (raw-1000)/20000 up, /10000 down;
  // d' = sign(d)(|d|-0.2)/0.8 outside the deadband; inverted; times 8.
  struct Step {
    int raw;
    double u;
  };
  const std::vector<Step> steps = {
      {11000, -3.0},  // d 0.5 -> 0.375 -> -3
      {-4000, 3.0},   // d -0.5
      {32767, -8.0},  // beyond max: clamped
      {-9000, 8.0},   // min
      {2000, 0.0},    // d 0.05: inside the deadband
      {13000, -4.0},  // d 0.6 -> 0.5
      {21000, -8.0},  // max
  };
  // The virtual axis starts at raw 0: d = -0.1, inside the deadband -> 0.
  ASSERT_GE(sink.WaitFor(0, [](const auto& m) { return Valid(m) && m.u == 0.0; }), 0);
  std::vector<double> expected = {0.0};
  for (const Step& s : steps) {
    const size_t from = sink.size();
    SetAxis(j, 1, s.raw);
    SetAxis(j, 0, s.raw / 2);  // the other axis moves too and must not matter
    ASSERT_GE(sink.WaitFor(from, [&](const auto& m) { return std::fabs(m.u - s.u) < kTol; }), 0)
        << "raw " << s.raw << " never published as u " << s.u;
    expected.push_back(s.u);
  }
  reader.Stop();
  const int64_t t1_us = rt::RealtimeUs();
  const std::vector<transport::StickMsg> msgs = sink.Copy();
  ASSERT_FALSE(msgs.empty());

  // The distinct consecutive u values are exactly the mapped sequence.
  std::vector<double> seen;
  for (const auto& m : msgs)
    if (seen.empty() || std::fabs(seen.back() - m.u) > kTol) seen.push_back(m.u);
  ASSERT_EQ(seen.size(), expected.size());
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_NEAR(seen[i], expected[i], kTol) << i;

  // Stream properties.
  const int64_t nonce = msgs[0].session_nonce;
  EXPECT_NE(nonce, 0);
  EXPECT_NE(msgs[0].publisher_id, 0);
  EXPECT_EQ(msgs[0].publisher_id, ProcessPublisherId());
  for (size_t i = 0; i < msgs.size(); ++i) {
    EXPECT_EQ(msgs[i].seq, static_cast<int64_t>(i));
    EXPECT_EQ(msgs[i].publisher_id, msgs[0].publisher_id);
    EXPECT_EQ(msgs[i].session_nonce, nonce);
    EXPECT_TRUE(Valid(msgs[i]));
    EXPECT_GE(msgs[i].utime, t0_us);
    EXPECT_LE(msgs[i].utime, t1_us);
    if (i) EXPECT_GE(msgs[i].utime, msgs[i - 1].utime);
  }
  const StickStatus st = reader.status();
  EXPECT_EQ(st.published, static_cast<int64_t>(msgs.size()));
  EXPECT_EQ(st.invalid_published, 0);
  EXPECT_GE(st.events, static_cast<int64_t>(expected.size()));
  EXPECT_EQ(st.device_name, "cybercue test stick");
  // Every event was timed.
  EXPECT_EQ(reader.event_to_publish().count(), st.events);
  EXPECT_NE(reader.TimingJsonMember().find("\"stick_event_to_publish_us\""), std::string::npos);

  // A restart is a new stream: new nonce, seq from 0, same publisher id.
  Sink sink2;
  StickReader again(TestProfile("test stick"), std::ref(sink2));
  again.Start();
  ASSERT_GE(sink2.WaitFor(0, [](const auto&) { return true; }), 0);
  again.Stop();
  const auto m2 = sink2.Copy();
  EXPECT_EQ(m2[0].seq, 0);
  EXPECT_NE(m2[0].session_nonce, nonce);
  EXPECT_EQ(m2[0].publisher_id, msgs[0].publisher_id);
  EXPECT_NEAR(m2[0].u, -8.0, kTol);  // the axis was left at max
}

TEST_F(SdlJoysticks, PublishesAHeartbeatWhileTheStickIsStill) {
  Attach("still stick", 2);
  Sink sink;
  StickReader reader(TestProfile(""), std::ref(sink));
  reader.Start();
  // Nothing moves: messages keep coming (the host must not see a stale stick).
  ASSERT_GE(sink.WaitFor(0, [](const auto& m) { return m.seq >= 5; }), 0);
  reader.Stop();
  const StickStatus st = reader.status();
  EXPECT_EQ(st.events, 1);  // only the first poll (the device appearing) was an event
  EXPECT_GE(st.published, 6);
  for (const auto& m : sink.Copy()) EXPECT_EQ(m.u, 0.0);
}

// Polls sit on an absolute grid of period <= 2 ms: every deadline is either
// polled or counted as skipped, and the grid spans the time the reader ran.
TEST_F(SdlJoysticks, PollsEveryDeadlineOfA500HzOrFasterGrid) {
  Attach("grid stick", 2);
  Sink sink;
  StickReaderOptions opt;
  opt.poll_period_ns = 1'000'000;
  StickReader reader(TestProfile(""), std::ref(sink), opt);
  reader.Start();
  ASSERT_GE(sink.WaitFor(0, [](const auto&) { return true; }), 0);
  const int64_t ta = rt::MonotonicNs();  // after the first poll
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const int64_t tb = rt::MonotonicNs();
  // Wait (guarded) until a poll at or after tb has happened.
  const auto guard = std::chrono::steady_clock::now() + kWaitGuard;
  while (reader.status().last_deadline_ns < tb && std::chrono::steady_clock::now() < guard)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  reader.Stop();
  const StickStatus st = reader.status();
  ASSERT_GT(st.polls, 0);
  EXPECT_EQ(st.last_deadline_ns - st.first_deadline_ns, (st.polls + st.skipped_deadlines - 1) * opt.poll_period_ns);
  EXPECT_LE(st.first_deadline_ns, ta);
  EXPECT_GE(st.last_deadline_ns, tb);
  // So [ta, tb] holds at least (tb - ta) / period deadlines, each polled or skipped.
  std::printf("polls %lld, skipped deadlines %lld over %.1f ms\n", static_cast<long long>(st.polls),
              static_cast<long long>(st.skipped_deadlines),
              static_cast<double>(st.last_deadline_ns - st.first_deadline_ns) / 1e6);
  EXPECT_THROW(StickReader(TestProfile(""), std::ref(sink), StickReaderOptions{2'000'001, 5'000'000, 0}),
               InputError);  // slower than 500 Hz is refused
}

TEST_F(SdlJoysticks, UnplugGivesInvalidSamplesAndReplugRecovers) {
  SDL_Joystick* j = Attach("cybercue test stick", 2);
  Sink sink;
  StickReader reader(TestProfile("TEST STICK"), std::ref(sink));  // case-insensitive substring
  reader.Start();
  SetAxis(j, 1, 11000);
  ASSERT_GE(sink.WaitFor(0, [](const auto& m) { return std::fabs(m.u + 3.0) < kTol; }), 0);
  EXPECT_EQ(reader.status().state, StickState::kConnected);

  Detach(j);
  const int first_invalid = sink.WaitFor(0, [](const auto& m) { return !Valid(m); });
  ASSERT_GE(first_invalid, 0);
  // A device that does not match appears: the reader must not fly it.
  SDL_Joystick* other = Attach("rudder pedals", 3);
  SetAxis(other, 1, -4000);
  const size_t n_other = sink.size();
  ASSERT_GE(sink.WaitFor(n_other, [&](const auto& m) { return m.seq >= static_cast<int64_t>(n_other) + 10; }), 0);
  StickStatus st = reader.status();
  EXPECT_EQ(st.state, StickState::kUnplugged);
  EXPECT_NE(st.Text().find("UNPLUGGED"), std::string::npos) << st.Text();
  EXPECT_NE(st.Text().find("cybercue test stick"), std::string::npos) << st.Text();
  EXPECT_EQ(st.unplugs, 1);

  // The stick comes back (a new device instance), at raw -4000 -> u +3.
  const size_t before_replug = sink.size();
  SDL_Joystick* back = Attach("cybercue test stick", 2);
  SetAxis(back, 1, -4000);
  const int recovered =
      sink.WaitFor(before_replug, [](const auto& m) { return Valid(m) && std::fabs(m.u - 3.0) < kTol; });
  ASSERT_GE(recovered, 0);
  reader.Stop();
  st = reader.status();
  EXPECT_EQ(st.replugs, 1);
  EXPECT_EQ(st.unplugs, 1);

  const auto msgs = sink.Copy();
  int first_valid_again = -1;
  for (size_t i = static_cast<size_t>(first_invalid); i < msgs.size(); ++i)
    if (Valid(msgs[i])) {
      first_valid_again = static_cast<int>(i);
      break;
    }
  ASSERT_GT(first_valid_again, first_invalid);
  for (int i = 0; i < static_cast<int>(msgs.size()); ++i) {
    const auto& m = msgs[static_cast<size_t>(i)];
    EXPECT_EQ(m.seq, i);  // one stream across the unplug
    const bool unplugged = i >= first_invalid && i < first_valid_again;
    EXPECT_EQ(Valid(m), !unplugged) << i;
    if (unplugged) EXPECT_EQ(m.u, 0.0) << i;  // never the pedals' value
  }
  // The first valid sample after the replug is the new device's value: its
  // initial 0 (d = -0.1, deadband -> 0) or the -4000 just set (+3).
  const double u_back = msgs[static_cast<size_t>(first_valid_again)].u;
  EXPECT_TRUE(std::fabs(u_back) < kTol || std::fabs(u_back - 3.0) < kTol) << u_back;
  EXPECT_EQ(st.invalid_published, first_valid_again - first_invalid);
}

TEST_F(SdlJoysticks, SelectsTheDeviceByGuidOrName) {
  Attach("Alpha Pad", 2, SDL_JOYSTICK_TYPE_GAMECONTROLLER);
  SDL_Joystick* beta = Attach("Beta Wheel", 2, SDL_JOYSTICK_TYPE_WHEEL);
  char guid[33];
  SDL_JoystickGetGUIDString(SDL_JoystickGetGUID(beta), guid, sizeof guid);
  for (const std::string& device : {std::string(guid), std::string("beta"), std::string("Wheel")}) {
    Sink sink;
    StickReader reader(TestProfile(device), std::ref(sink));
    reader.Start();
    EXPECT_EQ(reader.status().device_name, "Beta Wheel") << device;
    EXPECT_EQ(reader.status().guid, guid) << device;
  }
  Sink sink;
  StickReader first(TestProfile(""), std::ref(sink));
  first.Start();
  EXPECT_EQ(first.status().device_name, "Alpha Pad");  // "" = the first joystick SDL lists
}

TEST_F(SdlJoysticks, NoMatchingJoystickNamesWhatSdlSees) {
  SDL_Joystick* a = Attach("Alpha Pad", 2);
  SDL_Joystick* b = Attach("Beta Wheel", 4);
  char ga[33], gb[33];
  SDL_JoystickGetGUIDString(SDL_JoystickGetGUID(a), ga, sizeof ga);
  SDL_JoystickGetGUIDString(SDL_JoystickGetGUID(b), gb, sizeof gb);
  StickProfile p = TestProfile("Gamma");
  p.file = "lab/stick.yaml";
  Sink sink;
  StickReader reader(p, std::ref(sink));
  try {
    reader.Start();
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.rfind("lab/stick.yaml: key 'device': no joystick matches 'Gamma'; SDL sees 2: ", 0), 0u) << m;
    EXPECT_NE(m.find(std::string("'Alpha Pad' (GUID ") + ga + ", 2 axes)"), std::string::npos) << m;
    EXPECT_NE(m.find(std::string("'Beta Wheel' (GUID ") + gb + ", 4 axes)"), std::string::npos) << m;
  }
  EXPECT_TRUE(sink.Copy().empty());
  // The device is there but lacks the profile's axis.
  p.device = "Alpha";
  p.axis = 3;
  StickReader few_axes(p, std::ref(sink));
  try {
    few_axes.Start();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "lab/stick.yaml: key 'axis': 3, but 'Alpha Pad' has 2 axes (0..1)");
  }
}

TEST_F(SdlJoysticks, NoJoystickAtAllSaysSo) {
  if (SDL_NumJoysticks() != 0) GTEST_SKIP() << "this machine has a real joystick";
  StickProfile p = TestProfile("");
  p.file = "stick.yaml";
  Sink sink;
  StickReader reader(p, std::ref(sink));
  try {
    reader.Start();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "stick.yaml: key 'device': no joystick found; SDL sees no joystick");
  }
  EXPECT_FALSE(reader.running());
}

}  // namespace
}  // namespace cybercue::stick
