// The cockpit's side of the stick's provenance (stick/stick_provenance.h): a
// virtual joystick (SDL_JoystickAttachVirtual) read through a profile; what
// the StickInfoBeacon sends must name that device as SDL itself reports it
// (name, GUID), hash the profile file as the session manifest does
// (session::HashFile, a second implementation), carry the publisher_id of the
// samples, and say within a poll when the device is unplugged.
#include <SDL.h>

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "common/cli.h"
#include "cybercue/session/manifest.h"
#include "cybercue/stick/stick_profile.h"
#include "cybercue/stick/stick_provenance.h"
#include "cybercue/stick/stick_reader.h"

namespace cybercue::stick {
namespace {

constexpr auto kWaitGuard = std::chrono::seconds(10);  // against a hang, not a timing check

class Collect {
 public:
  void operator()(const transport::StickInfoMsg& m) {
    std::lock_guard<std::mutex> l(mu_);
    msgs_.push_back(m);
    cv_.notify_all();
  }
  bool WaitFor(const std::function<bool(const transport::StickInfoMsg&)>& pred, transport::StickInfoMsg* out) {
    std::unique_lock<std::mutex> l(mu_);
    return cv_.wait_for(l, kWaitGuard, [&] {
      for (const auto& m : msgs_)
        if (pred(m)) return *out = m, true;
      return false;
    });
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<transport::StickInfoMsg> msgs_;
};

TEST(StickProvenance, CockpitInfoNamesTheDeviceAndHashesTheProfile) {
  setenv("SDL_VIDEODRIVER", "dummy", 1);
  ASSERT_EQ(SDL_Init(SDL_INIT_JOYSTICK), 0) << SDL_GetError();
  SDL_VirtualJoystickDesc d;
  SDL_zero(d);
  d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
  d.type = SDL_JOYSTICK_TYPE_FLIGHT_STICK;
  d.naxes = 2;
  d.name = "cybercue provenance stick";
  const int index = SDL_JoystickAttachVirtualEx(&d);
  ASSERT_GE(index, 0) << SDL_GetError();
  char guid[33];
  SDL_JoystickGetGUIDString(SDL_JoystickGetDeviceGUID(index), guid, sizeof guid);
  const std::string sdl_name = SDL_JoystickNameForIndex(index);

  cybercue::testing::TempDir t;
  const std::string file = t / "stick.yaml";
  cybercue::testing::WriteFile(file, "device: provenance stick\naxis: 1\ngain: 10\n");
  const StickProfile profile = LoadStickProfile(file);
  std::vector<int64_t> sample_ids;
  std::mutex smu;
  {
    StickReader reader(profile, [&](const transport::StickMsg& m) {
      std::lock_guard<std::mutex> l(smu);
      if (sample_ids.size() < 10) sample_ids.push_back(m.publisher_id);
    });
    reader.Start();
    Collect got;
    StickInfoBeacon beacon([&, hash = ProfileHash(file)] { return CockpitStickInfo(reader, hash); }, std::ref(got));
    transport::StickInfoMsg m;
    ASSERT_TRUE(got.WaitFor([](const auto& x) { return x.flags & transport::stick_info_flags::kConnected; }, &m));
    EXPECT_EQ(m.source, transport::stick_source::kDevice);
    EXPECT_EQ(m.device_name, sdl_name);
    EXPECT_EQ(m.device_guid, guid);
    EXPECT_EQ(m.device_guid.size(), 32u);
    EXPECT_EQ(m.profile_file, file);
    EXPECT_EQ(m.profile_hash, session::HashFile(file));  // the manifest's own hash of the same bytes
    EXPECT_EQ(m.publisher, "cybercue cockpit " + session::Version());
    EXPECT_EQ(m.publisher_id, reader.publisher_id());
    EXPECT_EQ(m.session_nonce, reader.session_nonce());
    // The info can come before the first sample: wait for a few samples.
    for (auto until = std::chrono::steady_clock::now() + kWaitGuard; std::chrono::steady_clock::now() < until;) {
      {
        std::lock_guard<std::mutex> l(smu);
        if (sample_ids.size() >= 3) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    {
      std::lock_guard<std::mutex> l(smu);
      ASSERT_FALSE(sample_ids.empty());
      for (int64_t id : sample_ids) EXPECT_EQ(id, m.publisher_id);  // the samples it describes
    }
    // Unplugged: said at once (a change), not at the next 2 Hz beat only.
    ASSERT_EQ(SDL_JoystickDetachVirtual(index), 0) << SDL_GetError();
    ASSERT_TRUE(got.WaitFor([](const auto& x) { return !(x.flags & transport::stick_info_flags::kConnected); }, &m));
    EXPECT_EQ(m.device_guid, guid);  // the last device seen
    reader.Stop();
  }
  SDL_Quit();
}

TEST(StickProvenance, SyntheticInfoSaysSo) {
  const auto m = SyntheticStickInfo(7, 9, "sine 2 deg 0.5 Hz");
  EXPECT_EQ(m.source, transport::stick_source::kSynthetic);
  EXPECT_EQ(m.publisher_id, 7);
  EXPECT_EQ(m.session_nonce, 9);
  EXPECT_EQ(m.device_name, "sine 2 deg 0.5 Hz");
  EXPECT_EQ(m.device_guid, "");
  EXPECT_EQ(m.profile_hash, "");
  EXPECT_EQ(m.publisher, "cybercue stick " + session::Version());
}

}  // namespace
}  // namespace cybercue::stick
