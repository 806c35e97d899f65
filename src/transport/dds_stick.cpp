#include "cybercue/transport/dds_stick.h"

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "StickPubSubTypes.h"
#include "cybercue/error.h"
#include "dds_endpoint.h"

namespace cybercue::transport {

DdsSecurity DdsSecurity::FromDir(const std::string& dir, const std::string& name) {
  const std::filesystem::path d(dir);
  DdsSecurity s;
  s.identity_ca = (d / "ca_cert.pem").string();
  s.permissions_ca = s.identity_ca;
  s.identity_certificate = (d / (name + "_cert.pem")).string();
  s.private_key = (d / (name + "_key.pem")).string();
  s.governance = (d / "governance.p7s").string();
  s.permissions = (d / ("permissions_" + name + ".p7s")).string();
  return s;
}

void CheckSecurityFiles(const DdsSecurity& s, const std::string& flag) {
  for (const std::string* f :
       {&s.identity_ca, &s.identity_certificate, &s.private_key, &s.permissions_ca, &s.governance, &s.permissions}) {
    if (f->empty()) throw InputError(flag + ": a security file is not given");
    std::ifstream in(*f, std::ios::binary);
    if (!in || in.peek() == std::ifstream::traits_type::eof())
      throw InputError(flag + ": " + *f + ": missing, empty or unreadable (scripts/make-dds-security.sh makes it)");
  }
}

std::vector<std::pair<std::string, std::string>> SecurityProperties(const DdsSecurity& s) {
  auto uri = [](const std::string& p) { return "file://" + std::filesystem::absolute(p).lexically_normal().string(); };
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", uri(s.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(s.identity_certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", uri(s.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(s.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", uri(s.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", uri(s.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

namespace {

// Best effort, keep-last 16, volatile on the topic, the reader and the writer
// (dds_stick.h says why).
constexpr dds_endpoint::TopicQos kStickQos{false, 16};
// Data sharing off on both sides: Fast DDS's default (AUTO) would hand the
// samples of a writer and reader on one host through /dev/shm, past the
// transport, and so past the crypto plugin. Every stick sample takes the same
// authenticated, encrypted path, on one host or across machines
// (tests/transport/dds_security_test.cpp captures it on the wire).
constexpr bool kStickOwnPath = true;

// A participant secured unless the options say insecure: the domain is
// checked first, then the security files, then Fast DDS is asked.
dds_endpoint::ParticipantOptions Options(const DdsStickOptions& o) {
  dds_endpoint::CheckDomain(o.domain);
  dds_endpoint::ParticipantOptions p;
  p.domain = o.domain;
  p.loopback_only = o.loopback_only;
  if (o.insecure) {
    p.what = "the participant";
  } else {
    p.where = o.flag + " (identity " + o.security.identity_certificate + ")";
    p.what =
        "the secured participant (its log above says why: a certificate or signed document that does not verify "
        "against its CA, a key that does not match, or DDS Security not built in)";
    CheckSecurityFiles(o.security, o.flag);
    p.properties = SecurityProperties(o.security);
  }
  return p;
}

// Fast DDS's refusals of the topic or an endpoint point at the permissions
// (governance or permissions documents that deny them).
constexpr dds_endpoint::OneTopicOptions kReader{.topic = kDdsStickTopic,
                                                .qos = kStickQos,
                                                .own_path = kStickOwnPath,
                                                .topic_hint = " (not permitted?)",
                                                .endpoint_hint = " (not permitted?)"};
constexpr dds_endpoint::OneTopicOptions kWriter{.topic = kDdsStickTopic,
                                                .qos = kStickQos,
                                                .own_path = kStickOwnPath,
                                                .topic_hint = " (not permitted?)",
                                                .endpoint_hint = " (this identity's permissions do not grant it?)"};

}  // namespace

struct DdsStickReader::Impl : dds_endpoint::Reader<cybercue::msg::StickPubSubType> {
  explicit Impl(const DdsStickOptions& o) : Reader(Options(o), "cybercue_host_stick", kReader) {}
};

DdsStickReader::DdsStickReader(const DdsStickOptions& o) : impl_(std::make_unique<Impl>(o)) {}
DdsStickReader::~DdsStickReader() = default;

void DdsStickReader::SubscribeStick(StickHandler h) { handler_ = std::move(h); }

int DdsStickReader::Handle(int timeout_ms) {
  if (!impl_->Wait(timeout_ms)) return 0;
  int n = 0;
  StickMsg m;
  bool valid = false;
  while (impl_->TakeNext(m, &valid) == ReturnCode_t::RETCODE_OK) {
    if (!valid) continue;  // a writer went away
    unsigned char buf[kMaxEncoded];
    const int size = Encode(m, buf, sizeof buf);
    ++taken_;
    ++n;
    if (handler_) handler_(size > 0 ? &m : nullptr, buf, size > 0 ? size : 0);
  }
  return n;
}

int DdsStickReader::matched() const { return impl_->matched(); }

struct DdsStickWriter::Impl : dds_endpoint::Writer<cybercue::msg::StickPubSubType> {
  explicit Impl(const DdsStickOptions& o) : Writer(Options(o), "cybercue_cockpit_stick", kWriter) {}
};

DdsStickWriter::DdsStickWriter(const DdsStickOptions& o) : impl_(std::make_unique<Impl>(o)) {}
DdsStickWriter::~DdsStickWriter() = default;

bool DdsStickWriter::Publish(const StickMsg& m) { return impl_->Write(m); }

int DdsStickWriter::matched() const { return impl_->matched(); }

}  // namespace cybercue::transport
