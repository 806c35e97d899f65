// The live stick over Fast DDS with DDS Security (rt/cybercue/stick): the
// builtin plugins load and verify, the cockpit's identity gets its samples to
// the host's reader field for field, and neither an unauthenticated
// participant nor one with a valid identity but no (or forged) write permission
// gets a single sample accepted. Each attack runs beside the authorised cockpit
// on the same reader, so the reader is shown to be live while it refuses, and an
// unsecured control reader shows the attacker really is publishing.
// Everything runs in a private loopback-only network namespace, with the
// security files made by scripts/make-dds-security.sh at the start of each test.
#include "cybercue/transport/dds_publisher.h"
#include "cybercue/transport/dds_stick.h"

#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/time.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <mutex>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cybercue/error.h"
#include "cybercue/io/csv.h"
#include "host/host_test_util.h"

namespace cybercue::testing {
namespace {

using transport::DdsSecurity;
using transport::DdsStickOptions;
using transport::DdsStickReader;
using transport::DdsStickWriter;
using transport::StickMsg;
using Clock = std::chrono::steady_clock;

constexpr double kMatchTimeoutS = 20.0;        // discovery + PKI-DH handshake, generous for a loaded machine
constexpr double kAttackS = 3.0;               // how long each attacker publishes
constexpr int kRateHz = 100;                   // stick samples per second, as a cockpit sends
constexpr double kMinDeliveredFraction = 0.9;  // best effort on loopback: nearly all arrive

// Enters the private network namespace once per process, before any thread
// (gtest starts none; Fast DDS's start with the first participant).
bool InPrivateNetns() {
  static const bool ok = [] {
    if (!std::getenv("SKIP_DEFAULT_XML_FILE")) setenv("SKIP_DEFAULT_XML_FILE", "1", 1);
    return EnterPrivateNetns();
  }();
  return ok;
}

// Makes the lab's files (and the test peers) into dir; returns the script's
// output for failure messages.
bool MakeSecurity(const ScratchDir& d, const std::string& dir) {
  const std::string cmd = ScriptsDir() + "/make-dds-security.sh " + dir + " --test-peers > " + d / "mk.out" + " 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) ADD_FAILURE() << cmd << "\n" << Slurp(d / "mk.out");
  return rc == 0;
}

DdsStickOptions Secure(int domain, const std::string& dir, const std::string& name) {
  DdsStickOptions o;
  o.domain = domain;
  o.loopback_only = true;
  o.security = DdsSecurity::FromDir(dir, name);
  return o;
}
DdsStickOptions Insecure(int domain) {
  DdsStickOptions o;
  o.domain = domain;
  o.loopback_only = true;
  o.insecure = true;
  return o;
}

bool WaitFor(const std::function<bool()>& pred, double seconds) {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (!pred()) {
    if (Clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// The sample writer `id` sends as number k: every field depends on both, so a
// sample that arrives is checked field by field against what was sent.
StickMsg SampleOf(int64_t id, int64_t k) {
  StickMsg m;
  m.seq = k;
  m.utime = 1'700'000'000'000'000 + id * 1'000'000 + k;
  m.u = 7.5 * std::sin(0.37 * static_cast<double>(k)) + 0.001 * static_cast<double>(id);
  m.publisher_id = id;
  m.session_nonce = id * 1000003 + 17;
  m.flags = k % 5 == 0 ? transport::stick_flags::kInvalid : 0;
  return m;
}

void ExpectSampleOf(const StickMsg& got, const std::string& where) {
  const StickMsg want = SampleOf(got.publisher_id, got.seq);
  EXPECT_EQ(got.utime, want.utime) << where;
  EXPECT_EQ(got.u, want.u) << where;  // bit for bit: DDS carries the double as is
  EXPECT_EQ(got.session_nonce, want.session_nonce) << where;
  EXPECT_EQ(got.flags, want.flags) << where;
}

// Runs a reader's Handle() on a thread of its own, as the host does, and keeps
// every sample per publisher_id. Each sample's LCM encoding (what the host
// logs) must decode to the same message.
class Collector {
 public:
  explicit Collector(DdsStickReader& r) : r_(r) {
    r_.SubscribeStick([this](const StickMsg* m, const void* data, int size) {
      std::lock_guard<std::mutex> l(mu_);
      if (!m) {
        ++undecodable_;
        return;
      }
      StickMsg back;
      if (!transport::Decode(data, size, back) || back.seq != m->seq || back.u != m->u ||
          back.publisher_id != m->publisher_id || back.session_nonce != m->session_nonce || back.flags != m->flags ||
          back.utime != m->utime)
        ++bad_encoding_;
      if (m->seq < 0 && warmed_.count(m->publisher_id)) return;
      by_id_[m->publisher_id].push_back(*m);
    });
    t_ = std::thread([this] {
      while (!stop_.load())
        if (r_.Handle(20) < 0) ++errors_;
    });
  }
  ~Collector() {
    stop_.store(true);
    t_.join();
  }
  std::vector<StickMsg> Of(int64_t id) {
    std::lock_guard<std::mutex> l(mu_);
    return by_id_[id];
  }
  size_t Count(int64_t id) { return Of(id).size(); }
  // Drops what arrived from `id`, and from now on its warm-up samples (seq <
  // 0; see ReadyFor) that were still in flight.
  void Forget(int64_t id) {
    std::lock_guard<std::mutex> l(mu_);
    by_id_.erase(id);
    warmed_.insert(id);
  }
  std::map<int64_t, size_t> Counts() {
    std::lock_guard<std::mutex> l(mu_);
    std::map<int64_t, size_t> c;
    for (auto& [id, v] : by_id_) c[id] = v.size();
    return c;
  }
  int undecodable() {
    std::lock_guard<std::mutex> l(mu_);
    return undecodable_;
  }
  int bad_encoding() {
    std::lock_guard<std::mutex> l(mu_);
    return bad_encoding_;
  }
  int errors() const { return errors_.load(); }

 private:
  DdsStickReader& r_;
  std::mutex mu_;
  std::map<int64_t, std::vector<StickMsg>> by_id_;
  std::set<int64_t> warmed_;
  int undecodable_ = 0, bad_encoding_ = 0;
  std::atomic<int> errors_{0};
  std::atomic<bool> stop_{false};
  std::thread t_;
};

// Publishes from every writer at kRateHz for `seconds`, sample k of writer i
// being SampleOf(ids[i], k). Returns how many each wrote successfully.
std::vector<int> PublishAll(const std::vector<DdsStickWriter*>& ws, const std::vector<int64_t>& ids, double seconds) {
  std::vector<int> ok(ws.size(), 0);
  const int n = static_cast<int>(seconds * kRateHz);
  const auto t0 = Clock::now();
  for (int k = 0; k < n; ++k) {
    std::this_thread::sleep_until(t0 + std::chrono::microseconds(k * (1'000'000 / kRateHz)));
    for (size_t i = 0; i < ws.size(); ++i)
      if (ws[i]->Publish(SampleOf(ids[i], k))) ++ok[i];
  }
  return ok;
}

// Matching is not the end of the secure handshake: the data keys follow, and
// a sample sent before they arrive is dropped. Under a sanitizer on a loaded
// machine that took longer than a fixed 300 ms, so the measured burst starts
// once a warm-up sample of `id` (seq < 0, sent every 10 ms) has arrived; the
// warm-up's samples are then forgotten. False if none came in kMatchTimeoutS.
bool ReadyFor(DdsStickWriter& w, Collector& c, int64_t id) {
  const auto until = Clock::now() + std::chrono::seconds(static_cast<int>(kMatchTimeoutS));
  for (int64_t k = -1; c.Count(id) == 0; --k) {
    if (Clock::now() > until) return false;
    w.Publish(SampleOf(id, k));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  c.Forget(id);
  return true;
}

std::string CountsText(Collector& c) {
  std::string s;
  for (auto& [id, n] : c.Counts()) s += " id " + std::to_string(id) + ": " + std::to_string(n);
  return s.empty() ? " none" : s;
}

// The check that everything else rests on: Debian's libfastrtps has the
// builtin security plugins, and they really verify. A secured participant with
// the lab's files is created; the same participant with a governance document
// altered by one byte after signing, or with a private key that does not
// belong to its certificate, is refused. (Were the plugins absent, Fast DDS
// would ignore the dds.sec.* properties and accept all three.)
TEST(DdsSecurity, BuiltinPluginsLoadAndVerify) {
  ASSERT_TRUE(InPrivateNetns());
  ScratchDir d("dds_sec_plugins");
  const std::string sec = d / "sec";
  ASSERT_TRUE(MakeSecurity(d, sec));
  EXPECT_NO_THROW({ DdsStickReader r(Secure(60, sec, "host")); });
  EXPECT_NO_THROW({ DdsStickWriter w(Secure(60, sec, "cockpit")); });

  // The governance, signed, then one letter of its body changed: ENCRYPT -> ENCRYPU.
  std::string gov = Slurp(sec + "/governance.p7s");
  const auto at = gov.find("<rtps_protection_kind>ENCRYPT<");
  ASSERT_NE(at, std::string::npos);
  gov[at + std::string("<rtps_protection_kind>ENCRYP").size()] = 'U';
  std::ofstream(d / "tampered.p7s") << gov;
  auto tampered = Secure(60, sec, "host");
  tampered.security.governance = d / "tampered.p7s";
  EXPECT_THROW({ DdsStickReader r(tampered); }, InputError);

  auto wrong_key = Secure(60, sec, "host");
  wrong_key.security.private_key = sec + "/cockpit_key.pem";
  EXPECT_THROW({ DdsStickReader r(wrong_key); }, InputError);

  // A missing file is named before Fast DDS is asked.
  auto missing = Secure(60, sec, "host");
  missing.security.permissions = sec + "/permissions_nobody.p7s";
  try {
    DdsStickReader r(missing);
    ADD_FAILURE() << "a missing permissions file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("permissions_nobody.p7s"), std::string::npos) << e.what();
  }
}

// The authorised cockpit reaches the host's reader: every field of every
// sample as sent, in order, nearly all of them (best effort).
TEST(DdsSecurity, AuthorisedCockpitReachesHost) {
  ASSERT_TRUE(InPrivateNetns());
  ScratchDir d("dds_sec_cockpit");
  const std::string sec = d / "sec";
  ASSERT_TRUE(MakeSecurity(d, sec));
  DdsStickReader reader(Secure(61, sec, "host"));
  Collector got(reader);
  DdsStickWriter cockpit(Secure(61, sec, "cockpit"));
  ASSERT_TRUE(WaitFor([&] { return cockpit.matched() >= 1 && reader.matched() >= 1; }, kMatchTimeoutS))
      << "the cockpit and the host did not match within " << kMatchTimeoutS << " s";
  constexpr int64_t kCockpit = 11;
  ASSERT_TRUE(ReadyFor(cockpit, got, kCockpit)) << "no sample got through within " << kMatchTimeoutS << " s";

  constexpr double kSeconds = 1.0;
  const auto sent = PublishAll({&cockpit}, {kCockpit}, kSeconds);
  const int n = static_cast<int>(kSeconds * kRateHz);
  ASSERT_EQ(sent[0], n);
  WaitFor([&] { return got.Count(kCockpit) >= static_cast<size_t>(n); }, 2.0);
  const auto v = got.Of(kCockpit);
  EXPECT_GE(static_cast<double>(v.size()), kMinDeliveredFraction * n) << CountsText(got);
  EXPECT_LE(v.size(), static_cast<size_t>(n));
  for (size_t i = 0; i < v.size(); ++i) {
    ExpectSampleOf(v[i], "sample " + std::to_string(i));
    if (i > 0) EXPECT_GT(v[i].seq, v[i - 1].seq) << i;
  }
  EXPECT_EQ(got.Counts().size(), 1u) << CountsText(got);
  EXPECT_EQ(got.undecodable(), 0);
  EXPECT_EQ(got.bad_encoding(), 0);
  EXPECT_EQ(got.errors(), 0);
}

// A participant without any security publishes rt/cybercue/stick on the
// host's domain. An unsecured control reader on the same domain receives it
// (so it really is on the wire); the host's secured reader, at the same time,
// receives the authorised cockpit and not one sample of the intruder.
TEST(DdsSecurity, UnauthenticatedParticipantNeverAccepted) {
  ASSERT_TRUE(InPrivateNetns());
  ScratchDir d("dds_sec_unauth");
  const std::string sec = d / "sec";
  ASSERT_TRUE(MakeSecurity(d, sec));
  constexpr int kDomain = 62;
  DdsStickReader reader(Secure(kDomain, sec, "host"));
  Collector got(reader);
  DdsStickReader control_reader(Insecure(kDomain));
  Collector control(control_reader);
  DdsStickWriter cockpit(Secure(kDomain, sec, "cockpit"));
  DdsStickWriter intruder(Insecure(kDomain));
  ASSERT_TRUE(WaitFor([&] { return cockpit.matched() >= 1 && reader.matched() >= 1; }, kMatchTimeoutS));
  ASSERT_TRUE(WaitFor([&] { return intruder.matched() >= 1; }, kMatchTimeoutS))
      << "the intruder did not even match the unsecured control reader";
  constexpr int64_t kCockpit = 21, kIntruder = 666;
  // (The intruder's warm-up reaches the control; were any of it to reach the
  // secured reader, that would stay in got's count of kIntruder.)
  ASSERT_TRUE(ReadyFor(cockpit, got, kCockpit));
  ASSERT_TRUE(ReadyFor(intruder, control, kIntruder));

  const auto sent = PublishAll({&cockpit, &intruder}, {kCockpit, kIntruder}, kAttackS);
  const int n = static_cast<int>(kAttackS * kRateHz);
  EXPECT_EQ(sent[1], n) << "the intruder's writes failed locally";
  WaitFor(
      [&] {
        return got.Count(kCockpit) >= static_cast<size_t>(n) && control.Count(kIntruder) >= static_cast<size_t>(n);
      },
      2.0);

  EXPECT_EQ(got.Count(kIntruder), 0u) << "the secured reader accepted the unauthenticated writer:" << CountsText(got);
  EXPECT_EQ(reader.matched(), 1) << "only the cockpit may match the host's reader";
  EXPECT_GE(static_cast<double>(got.Count(kCockpit)), kMinDeliveredFraction * n) << CountsText(got);
  for (const auto& m : got.Of(kCockpit)) ExpectSampleOf(m, "cockpit seq " + std::to_string(m.seq));
  // The control: the intruder's samples were on the wire.
  EXPECT_GE(static_cast<double>(control.Count(kIntruder)), kMinDeliveredFraction * n) << CountsText(control);
  // Nor can the unsecured control reader see the cockpit: its data is encrypted
  // and its participant never authenticates to it.
  EXPECT_EQ(control.Count(kCockpit), 0u) << CountsText(control);
  EXPECT_EQ(got.undecodable() + got.bad_encoding() + got.errors(), 0);
}

// A participant whose identity the lab CA signed, with a permissions document
// the lab CA signed that grants it no write at all ("rogue"). Its Fast DDS
// refuses it a stick writer: the builtin access control checks the local
// permissions at create_datawriter. Its identity is valid: the same
// participant may read the stick, which its permissions grant.
TEST(DdsSecurity, ValidIdentityWithoutWritePermissionGetsNoWriter) {
  ASSERT_TRUE(InPrivateNetns());
  ScratchDir d("dds_sec_rogue");
  const std::string sec = d / "sec";
  ASSERT_TRUE(MakeSecurity(d, sec));
  constexpr int kDomain = 63;
  DdsStickReader reader(Secure(kDomain, sec, "host"));
  Collector got(reader);
  // Its identity authenticates: it gets a (permitted) reader of the stick.
  EXPECT_NO_THROW({ DdsStickReader rogue_reader(Secure(kDomain, sec, "rogue")); });
  bool writer_refused = false;
  std::unique_ptr<DdsStickWriter> rogue;
  try {
    rogue = std::make_unique<DdsStickWriter>(Secure(kDomain, sec, "rogue"));
  } catch (const InputError& e) {
    writer_refused = true;
    EXPECT_NE(std::string(e.what()).find("cannot create a writer"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(writer_refused) << "Fast DDS gave the rogue identity a stick writer";
  // Whatever happened above, the host accepts nothing from the rogue while the
  // cockpit flies.
  DdsStickWriter cockpit(Secure(kDomain, sec, "cockpit"));
  ASSERT_TRUE(WaitFor([&] { return cockpit.matched() >= 1 && reader.matched() >= 1; }, kMatchTimeoutS));
  constexpr int64_t kCockpit = 31, kRogue = 667;
  ASSERT_TRUE(ReadyFor(cockpit, got, kCockpit));
  std::vector<DdsStickWriter*> ws{&cockpit};
  std::vector<int64_t> ids{kCockpit};
  if (rogue) {
    ws.push_back(rogue.get());
    ids.push_back(kRogue);
  }
  PublishAll(ws, ids, kAttackS);
  const int n = static_cast<int>(kAttackS * kRateHz);
  WaitFor([&] { return got.Count(kCockpit) >= static_cast<size_t>(n); }, 2.0);
  EXPECT_EQ(got.Count(kRogue), 0u) << CountsText(got);
  EXPECT_GE(static_cast<double>(got.Count(kCockpit)), kMinDeliveredFraction * n) << CountsText(got);
  EXPECT_EQ(reader.matched(), 1);
}

// A participant with a valid identity whose permissions grant it the stick,
// but are signed by a CA of its own instead of the lab's ("forger"): the attack
// that remains once the local check above is bypassed. Its own Fast DDS trusts
// its own CA and so gives it a stick writer, which writes; the host's reader,
// which validates the remote permissions against the lab CA during the
// handshake, never matches it and accepts not one sample, while the cockpit's
// arrive.
TEST(DdsSecurity, ForgedPermissionsNeverAccepted) {
  ASSERT_TRUE(InPrivateNetns());
  ScratchDir d("dds_sec_forger");
  const std::string sec = d / "sec";
  ASSERT_TRUE(MakeSecurity(d, sec));
  constexpr int kDomain = 64;
  DdsStickReader reader(Secure(kDomain, sec, "host"));
  Collector got(reader);
  auto fo = Secure(kDomain, sec, "forger");
  fo.security.permissions_ca = sec + "/forger_ca_cert.pem";  // it trusts its own CA for documents,
  fo.security.governance = sec + "/governance_forger.p7s";   // so the governance is signed by it too
  std::unique_ptr<DdsStickWriter> forger;
  ASSERT_NO_THROW(forger = std::make_unique<DdsStickWriter>(fo))
      << "the forger must get a writer locally, or this test shows nothing about the host's side";
  DdsStickWriter cockpit(Secure(kDomain, sec, "cockpit"));
  ASSERT_TRUE(WaitFor([&] { return cockpit.matched() >= 1 && reader.matched() >= 1; }, kMatchTimeoutS));
  constexpr int64_t kCockpit = 41, kForger = 668;
  ASSERT_TRUE(ReadyFor(cockpit, got, kCockpit));
  const auto sent = PublishAll({&cockpit, forger.get()}, {kCockpit, kForger}, kAttackS);
  const int n = static_cast<int>(kAttackS * kRateHz);
  EXPECT_EQ(sent[1], n) << "the forger's writes failed locally";
  WaitFor([&] { return got.Count(kCockpit) >= static_cast<size_t>(n); }, 2.0);
  EXPECT_EQ(got.Count(kForger), 0u) << CountsText(got);
  EXPECT_EQ(forger->matched(), 0) << "the host's reader matched the forger";
  EXPECT_EQ(reader.matched(), 1);
  EXPECT_GE(static_cast<double>(got.Count(kCockpit)), kMinDeliveredFraction * n) << CountsText(got);
}

// Every frame on the namespace's loopback, as seen by an AF_PACKET socket:
// what anyone on the network would see of the DDS traffic.
class LoopbackCapture {
 public:
  LoopbackCapture() {
    fd_ = socket(AF_PACKET, SOCK_DGRAM, htons(ETH_P_ALL));
    if (fd_ < 0) {
      ADD_FAILURE() << "cannot open an AF_PACKET socket: " << std::strerror(errno);
      return;
    }
    sockaddr_ll a{};
    a.sll_family = AF_PACKET;
    a.sll_protocol = htons(ETH_P_ALL);
    a.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    if (bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) ADD_FAILURE() << "bind lo: " << std::strerror(errno);
    timeval tv{0, 50'000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    t_ = std::thread([this] {
      std::vector<uint8_t> buf(65536);
      while (!stop_.load()) {
        const ssize_t n = recv(fd_, buf.data(), buf.size(), 0);
        if (n <= 0) continue;
        std::lock_guard<std::mutex> l(mu_);
        bytes_.insert(bytes_.end(), buf.begin(), buf.begin() + n);
        ++frames_;
      }
    });
  }
  ~LoopbackCapture() {
    stop_.store(true);
    if (t_.joinable()) t_.join();
    if (fd_ >= 0) close(fd_);
  }
  // How often the 8 bytes of v occur, little endian (as Fast DDS's CDR
  // carries them here) or big endian (as LCM does).
  int Occurrences(int64_t v, bool big_endian = false) {
    uint8_t pat[8];
    std::memcpy(pat, &v, 8);
    if (big_endian) std::reverse(pat, pat + 8);
    std::lock_guard<std::mutex> l(mu_);
    int n = 0;
    for (auto it = bytes_.begin(); (it = std::search(it, bytes_.end(), pat, pat + 8)) != bytes_.end(); ++it) ++n;
    return n;
  }
  int64_t frames() {
    std::lock_guard<std::mutex> l(mu_);
    return frames_;
  }

 private:
  int fd_ = -1;
  std::mutex mu_;
  std::vector<uint8_t> bytes_;
  int64_t frames_ = 0;
  std::atomic<bool> stop_{false};
  std::thread t_;
};

// Encryption, seen from the wire: `cybercue stick --dds` (another process, so
// the samples cross lo as UDP) sends the sine to the host's reader here, and
// they arrive; no captured frame holds the plaintext bytes of the cockpit's
// publisher id, sent in every sample. The control: the same capture of
// `cybercue stick` over LCM (no encryption; big-endian integers) finds its id
// in the frames.
TEST(DdsSecurity, StickSamplesAreEncryptedOnTheWire) {
  ASSERT_TRUE(InPrivateNetns());
  ScratchDir d("dds_sec_wire");
  const std::string sec = d / "sec";
  ASSERT_TRUE(MakeSecurity(d, sec));
  constexpr int64_t kCockpit = 0x5A17C0DE0B57AC1ELL;
  constexpr int64_t kPlain = 0x6E0C1EA27E577E57LL;
  constexpr size_t kSamples = 100;
  LoopbackCapture wire;
  {
    DdsStickReader reader(Secure(65, sec, "host"));
    Collector got(reader);
    const std::string cmd = std::string(CYBERCUE_BIN) + " stick --dds --dds-security " + sec +
                            " --dds-loopback --dds-domain 65 --sine-amp 5 --sine-freq 0.5 --duration 4 "
                            "--publisher-id " +
                            std::to_string(kCockpit) + " 2> " + d / "stick.err";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << Slurp(d / "stick.err");
    EXPECT_GE(got.Count(kCockpit), kSamples) << "the cockpit's samples did not reach the host:" << CountsText(got);
    for (const auto& m : got.Of(kCockpit)) {
      const double want = 5.0 * std::sin(2.0 * std::numbers::pi * 0.5 * static_cast<double>(m.seq) / 100.0);
      EXPECT_NEAR(m.u, want, 1e-12) << m.seq;
    }
  }
  EXPECT_GE(wire.frames(), static_cast<int64_t>(kSamples)) << "the capture saw too little traffic";
  EXPECT_EQ(wire.Occurrences(kCockpit), 0) << "the cockpit's publisher id is readable on the wire";
  EXPECT_EQ(wire.Occurrences(kCockpit, true), 0) << "the cockpit's publisher id is readable on the wire";

  LoopbackCapture control;
  const std::string lcm = std::string(CYBERCUE_BIN) +
                          " stick --lcm-url 'udpm://239.255.76.67:7667?ttl=1' --sine-amp 5 --sine-freq 0.5 "
                          "--duration 1 --publisher-id " +
                          std::to_string(kPlain) + " 2> " + d / "lcm.err";
  ASSERT_EQ(std::system(lcm.c_str()), 0) << Slurp(d / "lcm.err");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_GE(static_cast<size_t>(control.Occurrences(kPlain, true)), kSamples)
      << "the control found no plaintext: the capture does not see the samples";
}

// End to end, two processes in a private network namespace: `cybercue stick
// --dds` as the cockpit (a 5 deg, 0.5 Hz sine) and `cybercue host --stick dds`,
// both secured with the lab's files. Every stick sample the host logs carries
// the cockpit's publisher id and the sine's value for its seq; the run CSV's u
// is one of those samples on every tick once the first has arrived, never an
// older one than the tick before's, and follows the sine: the least-squares
// amplitude, and the age of the sample each tick used (the tick's utime minus
// the cockpit's utime for that sample), which stays within one sample period
// plus transport on nearly every tick.
//
// Why an age and not a residual: the two processes share a two-core machine
// with whatever else runs (CI builds the next stage beside the tests). One
// stall of ~100 ms in either process holds u for ten ticks; the RMS residual
// against the fitted sine (it was bounded by 0.25 deg) then grows to ~0.26
// deg, as CI saw once, although the host did the right thing. The age check
// tolerates a few stalls and still fails when the host falls behind for good
// (a growing backlog of samples), holds a stale sample, or goes back to an
// older one.
constexpr double kSineAmpDeg = 5.0;
constexpr double kSineHz = 0.5;
constexpr double kStickRateHz = 100.0;
constexpr double kFieldTol = 1e-12;  // deg: the sine recomputed here vs. the cockpit's
constexpr double kCsvTol = 1e-9;     // deg: u through the host's deg -> rad -> deg and the CSV
constexpr double kAmpRelTol = 0.02;  // fitted amplitude vs. the sine's
// Latency: each row's sample is told by its value. The sine repeats a value at
// seq s and 100 - s (mod 200), so near a peak the match may be a few seqs
// early; the earliest candidate not older than the last row's is taken.
// Sample-and-hold of a 100 Hz stick at a 100 Hz host, over loopback, gives an
// age of 0-10 ms plus the transport's fraction of a ms.
constexpr double kMaxMedianLatencyS = 0.020;  // both clocks are this machine's CLOCK_REALTIME
constexpr double kOnTimeLatencyS = 0.050;     // a row is late past this: a stall of either process
constexpr double kMinOnTimeFraction = 0.9;    // of the checked rows: 10 % (~30 ticks) may be stalls
// The tick's utime is read before the slot, so a sample can be up to the
// tick's own few us younger than it; more than this is a stall inside the tick.
constexpr double kClockSkewS = 0.001;
constexpr int kRunTicks = 400;  // host --duration 4 at 100 Hz
// The host ticks from its start; the cockpit's samples arrive once discovery
// and the PKI-DH handshake are done (about 1 s, tick 97, measured here). Before the stick
// loss would fault (0.1 + 0.5 + 2 s), and leaving 1.5 s of run to check.
constexpr size_t kMaxTicksBeforeFirstSample = 250;

double Sine(int64_t seq) {
  const double t = static_cast<double>(seq) / kStickRateHz;
  return kSineAmpDeg * std::sin(2.0 * std::numbers::pi * kSineHz * t);
}

std::string StickCmd(const std::string& sec, int domain, const std::string& extra) {
  return "$BIN stick --dds --dds-security " + sec + " --dds-loopback --dds-domain " + std::to_string(domain) +
         " --sine-amp 5 --sine-freq 0.5 --rate 100 " + extra;
}
std::string HostCmd(const ScratchDir& d, const std::string& sec, int domain, const std::string& extra) {
  return "$BIN host --condition k1-w0.5 --stick dds --dds-security " + sec + " --dds-loopback --dds-domain " +
         std::to_string(domain) + " --no-platform --duration 4 --lcm-url memq:// --csv " + d / "run.csv" + " --log " +
         d / "run.lcm" + " " + extra + " > /dev/null 2> " + d / "host.err";
}

TEST(DdsSecurity, HostFollowsSecuredCockpitEndToEnd) {
  ScratchDir d("dds_sec_e2e");
  const std::string sec = d / "sec";
  ASSERT_TRUE(MakeSecurity(d, sec));
  constexpr int64_t kId = 4242;
  const int rc = RunInNetns(StickCmd(sec, 70, "--duration 8 --publisher-id 4242 2> " + d / "stick.err") + " &\n" +
                                "SP=$!\n" + HostCmd(d, sec, 70, "") + "\nH=$?\nwait $SP\nS=$?\n" +
                                "echo \"host $H stick $S\" > " + d / "rc\n[ $H -eq 0 ] && [ $S -eq 0 ]",
                            d / "run.sh");
  ASSERT_EQ(rc, 0) << Slurp(d / "rc") << Slurp(d / "host.err") << Slurp(d / "stick.err");

  const auto log = DecodeLog(d / "run.lcm");
  ASSERT_GE(log.stick.size(), static_cast<size_t>(kRunTicks) - kMaxTicksBeforeFirstSample)
      << "the host logged too few stick samples\n"
      << Slurp(d / "host.err");
  for (size_t i = 0; i < log.stick.size(); ++i) {
    const auto& m = log.stick[i];
    EXPECT_EQ(m.publisher_id, kId) << i;
    EXPECT_NEAR(m.u, Sine(m.seq), kFieldTol) << "seq " << m.seq;
    EXPECT_EQ(m.flags, transport::stick_flags::kSynthetic) << i;  // cybercue stick says it is generated, over DDS too
    EXPECT_NE(m.session_nonce, 0) << i;
    EXPECT_EQ(m.session_nonce, log.stick.front().session_nonce) << i;
    if (i > 0) EXPECT_GT(m.seq, log.stick[i - 1].seq) << i;
  }

  const auto csv = io::ReadCsv(d / "run.csv");
  const auto t = csv.Column("t");
  const auto u = csv.Column("u");
  ASSERT_EQ(u.size(), static_cast<size_t>(kRunTicks));
  // Rows before the first sample arrived (discovery and the PKI-DH handshake
  // while the host is already ticking) hold u = 0; from the first nonzero row
  // on, every row's u is one of the logged samples.
  size_t first = 0;
  while (first < u.size() && u[first] == 0.0) ++first;
  ASSERT_LT(first, kMaxTicksBeforeFirstSample) << "the host's u stayed 0 for " << first << " ticks";
  std::printf("first cockpit sample in the run CSV at tick %zu (discovery + handshake)\n", first);
  // Each row's sample: the earliest logged sample with that value whose seq is
  // not below the previous row's. Its latency: the tick's wake time (the state
  // message's utime for that seq) minus the time the cockpit took the sample.
  std::map<int64_t, int64_t> tick_utime;  // seq -> us
  for (const auto& m : log.state) tick_utime[m.seq] = m.utime;
  std::vector<double> latency_s;
  int64_t prev_seq = std::numeric_limits<int64_t>::min();
  for (size_t k = first; k < u.size(); ++k) {
    const StickMsg* hit = nullptr;
    const StickMsg* older = nullptr;
    for (const auto& m : log.stick) {
      if (std::abs(m.u - u[k]) > kCsvTol) continue;
      if (m.seq < prev_seq)
        older = &m;
      else if (hit == nullptr || m.seq < hit->seq)
        hit = &m;
    }
    if (hit == nullptr) {
      ADD_FAILURE() << "row " << k << " u " << u[k]
                    << (older != nullptr ? " is an older sample than the row before's"
                                         : " is no sample of the cockpit");
      continue;
    }
    prev_seq = hit->seq;
    const auto tick = tick_utime.find(static_cast<int64_t>(k));
    if (tick == tick_utime.end()) {
      ADD_FAILURE() << "no state message for tick " << k;
      continue;
    }
    latency_s.push_back(1e-6 * static_cast<double>(tick->second - hit->utime));
  }
  ASSERT_EQ(latency_s.size(), u.size() - first);
  std::vector<double> sorted = latency_s;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  const auto on_time = static_cast<size_t>(std::count_if(
      latency_s.begin(), latency_s.end(), [](double l) { return l >= -kClockSkewS && l <= kOnTimeLatencyS; }));
  const double on_time_fraction = static_cast<double>(on_time) / static_cast<double>(latency_s.size());
  std::printf("stick sample age at the host's tick: median %.1f ms, max %.1f ms, %.1f %% of %zu rows <= %.0f ms\n",
              1e3 * median, 1e3 * sorted.back(), 100.0 * on_time_fraction, latency_s.size(), 1e3 * kOnTimeLatencyS);
  EXPECT_LE(median, kMaxMedianLatencyS);
  EXPECT_GE(on_time_fraction, kMinOnTimeFraction);
  // u follows the sine: fit a sin(wt) + b cos(wt) + c over those rows.
  const double w = 2.0 * std::numbers::pi * kSineHz;
  double S[3][3] = {}, r[3] = {};
  for (size_t k = first; k < u.size(); ++k) {
    const double f[3] = {std::sin(w * t[k]), std::cos(w * t[k]), 1.0};
    for (int i = 0; i < 3; ++i) {
      r[i] += f[i] * u[k];
      for (int j = 0; j < 3; ++j) S[i][j] += f[i] * f[j];
    }
  }
  // Solve the 3x3 normal equations (Cramer).
  auto det = [](double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double D = det(S);
  ASSERT_GT(std::abs(D), 0.0);
  double x[3];
  for (int c = 0; c < 3; ++c) {
    double M[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) M[i][j] = j == c ? r[i] : S[i][j];
    x[c] = det(M) / D;
  }
  const double amp = std::hypot(x[0], x[1]);
  EXPECT_NEAR(amp, kSineAmpDeg, kAmpRelTol * kSineAmpDeg);
  const std::string err = Slurp(d / "host.err");
  EXPECT_NE(err.find("foreign rejected 0"), std::string::npos) << err;
}

// The same two processes, but the cockpit's files come from another lab's CA
// (a second run of the script): a fully valid identity and signed documents,
// just not this lab's. The host never authenticates it: it logs not one stick
// sample, u stays 0 and the lost stick faults the run (exit 3). And a
// "rogue" of this lab (valid identity, no write permission) cannot even start
// `cybercue stick --dds`: exit 1 naming the refused writer.
TEST(DdsSecurity, HostRefusesOtherLabsCockpitAndRogueEndToEnd) {
  ScratchDir d("dds_sec_e2e_neg");
  const std::string sec = d / "sec";
  const std::string other = d / "other_lab";
  ASSERT_TRUE(MakeSecurity(d, sec));
  ASSERT_TRUE(MakeSecurity(d, other));
  const int rc = RunInNetns(StickCmd(sec, 71, "--dds-identity rogue --duration 1 2> " + d / "rogue.err") + "\nR=$?\n" +
                                StickCmd(other, 71, "--duration 4 --publisher-id 777 2> " + d / "stick.err") +
                                " &\nSP=$!\n" + HostCmd(d, sec, 71, "--stick-loss-s 0.5") + "\nH=$?\nwait $SP\nS=$?\n" +
                                "echo \"$R $H $S\" > " + d / "rc",
                            d / "run.sh");
  ASSERT_EQ(rc, 0);
  int rogue_rc = -1, host_rc = -1, stick_rc = -1;
  std::istringstream(Slurp(d / "rc")) >> rogue_rc >> host_rc >> stick_rc;
  EXPECT_EQ(rogue_rc, 1) << Slurp(d / "rogue.err");
  EXPECT_NE(Slurp(d / "rogue.err").find("cannot create a writer of rt/cybercue/stick"), std::string::npos)
      << Slurp(d / "rogue.err");
  EXPECT_EQ(stick_rc, 0) << "the other lab's cockpit must run (it is valid in its own lab)\n" << Slurp(d / "stick.err");
  EXPECT_EQ(host_rc, 3) << "the host must fault on the lost stick\n" << Slurp(d / "host.err");
  const auto log = DecodeLog(d / "run.lcm");
  EXPECT_EQ(log.stick.size(), 0u) << "the host accepted the other lab's cockpit";
  const auto u = io::ReadCsv(d / "run.csv").Column("u");
  ASSERT_FALSE(u.empty());
  for (size_t k = 0; k < u.size(); ++k) ASSERT_EQ(u[k], 0.0) << "row " << k;
  const std::string err = Slurp(d / "host.err");
  EXPECT_NE(err.find("stick: received 0,"), std::string::npos) << err;
  EXPECT_NE(err.find("stick_lost"), std::string::npos) << err;
}

}  // namespace
}  // namespace cybercue::testing

namespace cybercue::testing {
namespace {

// The host's own DDS output under DDS Security (host --dds --dds-security):
// a participant with the cockpit's identity (allowed to read state and
// setpoints) receives them; an unauthenticated one receives nothing.
TEST(DdsSecurity, HostStateAndSetpointsOnlyToAuthenticatedReaders) {
  ASSERT_TRUE(InPrivateNetns());
  ScratchDir d("dds_sec_host_out");
  const std::string sec = d / "sec";
  ASSERT_TRUE(MakeSecurity(d, sec));
  constexpr int kDomain = 57;
  std::atomic<int> secure_state{0}, secure_sp{0}, open_state{0}, open_sp{0};
  transport::DdsOptions so{kDomain, true, {}};
  so.properties = transport::SecurityProperties(DdsSecurity::FromDir(sec, "cockpit"));
  transport::DdsSubscriber secure(
      so, [&](const transport::StateMsg&) { ++secure_state; }, [&](const transport::SetpointsMsg&) { ++secure_sp; });
  transport::DdsSubscriber open(
      transport::DdsOptions{kDomain, true, {}, nullptr}, [&](const transport::StateMsg&) { ++open_state; },
      [&](const transport::SetpointsMsg&) { ++open_sp; });
  const std::string cmd = std::string(CYBERCUE_BIN) +
                          " host --condition k1-w0.5 --stick pilot --no-platform --duration 6 --lcm-url memq:// "
                          "--dds --dds-loopback --dds-domain " +
                          std::to_string(kDomain) + " --dds-security " + sec + " > " + d / "host.out" + " 2> " +
                          d / "host.err";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << Slurp(d / "host.err");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // 600 run ticks; the handshake takes ~1 s of them here, longer under a
  // sanitizer on a loaded machine: 100 still leaves it 5 s.
  EXPECT_GT(secure_state.load(), 100) << Slurp(d / "host.err");
  EXPECT_GT(secure_sp.load(), 100);
  EXPECT_EQ(open_state.load(), 0);
  EXPECT_EQ(open_sp.load(), 0);
}

}  // namespace
}  // namespace cybercue::testing
