#include "cybercue/transport/dds_stick.h"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include "Stick.h"
#include "StickPubSubTypes.h"
#include "cybercue/error.h"

namespace cybercue::transport {
namespace dds = eprosima::fastdds::dds;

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
  for (const std::string* f : {&s.identity_ca, &s.identity_certificate, &s.private_key, &s.permissions_ca,
                               &s.governance, &s.permissions}) {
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

constexpr int kDepth = 16;
// Data sharing off on both sides: Fast DDS's default (AUTO) would hand the
// samples of a writer and reader on one host through /dev/shm, past the
// transport, and so past the crypto plugin. Every stick sample takes the same
// authenticated, encrypted path, on one host or across machines
// (tests/transport/dds_security_test.cpp captures it on the wire).

void Fill(const StickMsg& m, cybercue::msg::Stick& d) {
  d.utime(m.utime);
  d.seq(m.seq);
  d.u(m.u);
  d.publisher_id(m.publisher_id);
  d.session_nonce(m.session_nonce);
  d.flags(m.flags);
}
void Read(const cybercue::msg::Stick& d, StickMsg& m) {
  m.utime = d.utime();
  m.seq = d.seq();
  m.u = d.u();
  m.publisher_id = d.publisher_id();
  m.session_nonce = d.session_nonce();
  m.flags = d.flags();
}

class WriterMatch : public dds::DataWriterListener {
 public:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    matched = s.current_count;
  }
  std::atomic<int> matched{0};
};
class ReaderMatch : public dds::DataReaderListener {
 public:
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    matched = s.current_count;
  }
  std::atomic<int> matched{0};
};

// A participant (secured unless the options say insecure), the stick type and
// topic.
struct Endpoint {
  dds::DomainParticipant* p = nullptr;
  dds::TypeSupport ts{new cybercue::msg::StickPubSubType()};
  dds::Topic* topic = nullptr;
  std::string where;

  Endpoint(const DdsStickOptions& o, const char* name) {
    if (o.domain < 0 || o.domain > 232)
      throw InputError("--dds-domain " + std::to_string(o.domain) + ": must be in 0..232");
    where = o.insecure ? "--dds-domain " + std::to_string(o.domain) : o.flag + " (identity " + o.security.identity_certificate + ")";
    dds::DomainParticipantQos pqos = dds::PARTICIPANT_QOS_DEFAULT;
    pqos.name(name);
    if (!o.insecure) {
      CheckSecurityFiles(o.security, o.flag);
      for (auto& [k, v] : SecurityProperties(o.security)) pqos.properties().properties().emplace_back(k, v);
    }
    if (o.loopback_only) {
      pqos.transport().use_builtin_transports = false;
      auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
      udp->interfaceWhiteList.emplace_back("127.0.0.1");
      pqos.transport().user_transports.push_back(udp);
    }
    p = dds::DomainParticipantFactory::get_instance()->create_participant(static_cast<dds::DomainId_t>(o.domain),
                                                                           pqos);
    if (!p)
      throw InputError(where + ": Fast DDS cannot create the " +
                       std::string(o.insecure ? "participant" :
                                   "secured participant (its log above says why: a certificate or signed document "
                                   "that does not verify against its CA, a key that does not match, or DDS "
                                   "Security not built in)"));
    if (ts.register_type(p) != ReturnCode_t::RETCODE_OK) Fail("cannot register the stick type");
    dds::TopicQos q = p->get_default_topic_qos();
    q.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
    q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = kDepth;
    q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    topic = p->create_topic(kDdsStickTopic, ts.get_type_name(), q);
    if (!topic) Fail(std::string("cannot create the topic ") + kDdsStickTopic + " (not permitted?)");
  }
  [[noreturn]] void Fail(const std::string& what) {
    Teardown();
    throw InputError(where + ": Fast DDS " + what);
  }
  void Teardown() {
    if (!p) return;
    p->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(p);
    p = nullptr;
  }
  ~Endpoint() { Teardown(); }
};

}  // namespace

struct DdsStickReader::Impl {
  explicit Impl(const DdsStickOptions& o) : ep(o, "cybercue_host_stick") {
    sub = ep.p->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!sub) ep.Fail("cannot create a subscriber");
    dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
    rq.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = kDepth;
    rq.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    rq.data_sharing().off();  // see the note by kDepth
    reader = sub->create_datareader(ep.topic, rq, &match, dds::StatusMask::subscription_matched());
    if (!reader) ep.Fail(std::string("cannot create a reader of ") + kDdsStickTopic + " (not permitted?)");
  }
  ~Impl() { ep.Teardown(); }  // the reader goes before its listener
  ReaderMatch match;
  Endpoint ep;
  dds::Subscriber* sub = nullptr;
  dds::DataReader* reader = nullptr;
  cybercue::msg::Stick sample;
  dds::SampleInfo info;
};

DdsStickReader::DdsStickReader(const DdsStickOptions& o) : impl_(std::make_unique<Impl>(o)) {}
DdsStickReader::~DdsStickReader() = default;

void DdsStickReader::SubscribeStick(StickHandler h) { handler_ = std::move(h); }

int DdsStickReader::Handle(int timeout_ms) {
  dds::DataReader* r = impl_->reader;
  if (r->get_unread_count() == 0) {
    const int ms = timeout_ms < 0 ? 0 : timeout_ms;
    if (!r->wait_for_unread_message(eprosima::fastrtps::Duration_t(ms / 1000, static_cast<uint32_t>(ms % 1000) * 1'000'000u)))
      return 0;
  }
  int n = 0;
  while (r->take_next_sample(&impl_->sample, &impl_->info) == ReturnCode_t::RETCODE_OK) {
    if (!impl_->info.valid_data) continue;  // a writer went away
    StickMsg m;
    Read(impl_->sample, m);
    unsigned char buf[kMaxEncoded];
    const int size = Encode(m, buf, sizeof buf);
    ++taken_;
    ++n;
    if (handler_) handler_(size > 0 ? &m : nullptr, buf, size > 0 ? size : 0);
  }
  return n;
}

int DdsStickReader::matched() const { return impl_->match.matched; }

struct DdsStickWriter::Impl {
  explicit Impl(const DdsStickOptions& o) : ep(o, "cybercue_cockpit_stick") {
    pub = ep.p->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    if (!pub) ep.Fail("cannot create a publisher");
    dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
    wq.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = kDepth;
    wq.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    wq.data_sharing().off();  // see the note by kDepth
    writer = pub->create_datawriter(ep.topic, wq, &match, dds::StatusMask::publication_matched());
    if (!writer)
      ep.Fail(std::string("cannot create a writer of ") + kDdsStickTopic +
              " (this identity's permissions do not grant it?)");
  }
  ~Impl() { ep.Teardown(); }
  WriterMatch match;
  Endpoint ep;
  dds::Publisher* pub = nullptr;
  dds::DataWriter* writer = nullptr;
  cybercue::msg::Stick sample;
};

DdsStickWriter::DdsStickWriter(const DdsStickOptions& o) : impl_(std::make_unique<Impl>(o)) {}
DdsStickWriter::~DdsStickWriter() = default;

bool DdsStickWriter::Publish(const StickMsg& m) {
  Fill(m, impl_->sample);
  return impl_->writer->write(&impl_->sample);
}

int DdsStickWriter::matched() const { return impl_->match.matched; }

}  // namespace cybercue::transport
