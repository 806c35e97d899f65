#pragma once
// The live stick over Fast DDS 2.9 with DDS Security: topic rt/cybercue/stick,
// type cybercue::msg::Stick (msg/Stick.idl, the twin of stick_t.lcm; registered
// as cybercue::msg::dds_::Stick_), cockpit -> host. QoS: best effort, keep-last
// 16, volatile: a control stream where the newest sample counts and a resend
// would arrive too late (the host's stick guard handles loss and staleness).
//
// Security (docs/dds-security.md): the builtin plugins of the OMG DDS Security
// spec, set through participant properties: PKI-DH authentication (an identity
// certificate signed by the lab CA), Access-Permissions access control (a
// governance and a permissions document signed by the lab CA: only the cockpit
// identity may write the stick) and AES-GCM-GMAC encryption of every message.
// A participant without them, or whose permissions the lab CA did not sign, is
// never matched: its samples are dropped inside Fast DDS, below this code.
//
// Not for the tick: the host calls Handle() on its stick receiver thread and the
// cockpit publishes from its own loop.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cybercue/transport/lcm_bus.h"
#include "cybercue/transport/messages.h"

namespace cybercue::transport {

inline constexpr const char* kDdsStickTopic = "rt/cybercue/stick";

// The six files of the builtin plugins (paths; made absolute and given to Fast
// DDS as file: URIs). scripts/make-dds-security.sh writes them into one folder.
struct DdsSecurity {
  std::string identity_ca;           // CA that signs identities (ca_cert.pem)
  std::string identity_certificate;  // <name>_cert.pem
  std::string private_key;           // <name>_key.pem (unencrypted PKCS#8 PEM)
  std::string permissions_ca;        // CA that signs the documents (ca_cert.pem)
  std::string governance;            // governance.p7s
  std::string permissions;           // permissions_<name>.p7s
  // The layout of scripts/make-dds-security.sh: DIR/ca_cert.pem,
  // DIR/governance.p7s, DIR/<name>_cert.pem, DIR/<name>_key.pem and
  // DIR/permissions_<name>.p7s.
  static DdsSecurity FromDir(const std::string& dir, const std::string& name);
};

// Throws InputError "<flag> <dir>: <file>: missing or unreadable" for the first
// file that cannot be read.
void CheckSecurityFiles(const DdsSecurity& s, const std::string& flag = "--dds-security");

// The (name, value) participant properties that enable the three builtin
// plugins with these files: for any Fast DDS participant of the lab (the host's
// state/setpoints publisher should carry the same ones).
std::vector<std::pair<std::string, std::string>> SecurityProperties(const DdsSecurity& s);

struct DdsStickOptions {
  int domain = 0;              // 0..232
  bool loopback_only = false;  // UDPv4 on 127.0.0.1 only (tests)
  DdsSecurity security;
  // A plain RTPS participant, no security at all, `security` ignored: only for
  // tests of what an attacker can do. Never set by the CLI.
  bool insecure = false;
  std::string flag = "--dds-security";  // named in errors
};

// Reads rt/cybercue/stick for the host (transport::StickInput). Handle() takes
// every waiting sample on the calling thread and hands each to the handler,
// decoded and LCM-encoded (transport::Encode) for the host's log.
class DdsStickReader final : public StickInput {
 public:
  // Throws InputError naming the flag and the file or what Fast DDS refused
  // (security plugins that do not load, a document that does not verify).
  explicit DdsStickReader(const DdsStickOptions& o);
  ~DdsStickReader() override;
  DdsStickReader(const DdsStickReader&) = delete;
  DdsStickReader& operator=(const DdsStickReader&) = delete;

  void SubscribeStick(StickHandler h) override;
  // Waits up to timeout_ms for a sample, then dispatches all waiting ones.
  // Returns the number dispatched (0: timeout).
  int Handle(int timeout_ms) override;
  // Writers currently matched (authenticated and permitted, when secure).
  int matched() const;
  int64_t taken() const { return taken_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  StickHandler handler_;
  int64_t taken_ = 0;
};

// Writes rt/cybercue/stick (the cockpit; tests). All StickMsg fields go out.
class DdsStickWriter {
 public:
  // Throws InputError as the reader does, and also when the permissions deny
  // this identity a writer on the stick topic.
  explicit DdsStickWriter(const DdsStickOptions& o);
  ~DdsStickWriter();
  DdsStickWriter(const DdsStickWriter&) = delete;
  DdsStickWriter& operator=(const DdsStickWriter&) = delete;
  bool Publish(const StickMsg& m);
  // Readers currently matched.
  int matched() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cybercue::transport
