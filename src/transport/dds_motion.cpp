#include "cybercue/transport/dds_motion.h"

#include <memory>
#include <string>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "AircraftMotionPubSubTypes.h"
#include "dds_codec.h"
#include "dds_endpoint.h"

namespace cybercue::transport {
namespace dds = eprosima::fastdds::dds;
namespace {

// The one QoS of the topic, its reader and its writer: best effort, keep-last
// 16, volatile (dds_motion.h says why). Data sharing off on both sides: every
// sample through the transport (no /dev/shm segments).
constexpr dds_endpoint::TopicQos kQos{false, 16};
constexpr bool kOwnPath = true;

// The participant and the aircraft motion topic.
struct Endpoint {
  Endpoint(const DdsMotionOptions& o, const char* name) : p(Options(o), name) {
    topic = p.MakeTopic<cybercue::msg::AircraftMotionPubSubType>(kDdsAircraftMotionTopic, kQos);
  }
  static dds_endpoint::ParticipantOptions Options(const DdsMotionOptions& o) {
    dds_endpoint::ParticipantOptions p;
    p.domain = o.domain;
    p.prefix = "--motion dds: ";
    p.loopback_only = o.loopback_only;
    return p;
  }
  dds_endpoint::Participant p;
  dds::Topic* topic = nullptr;
};

class DdsMotionSource final : public MotionSource {
 public:
  explicit DdsMotionSource(const DdsMotionOptions& o) : ep_(o, "cybercue_host_motion") {
    reader_ = ep_.p.MakeReader(ep_.topic, kQos, kOwnPath);
  }
  ~DdsMotionSource() override { ep_.p.Teardown(); }
  const std::string& name() const override { return name_; }
  // Receiver thread: one sample per call, in the order the writer wrote
  // them (a typed sample always decodes: *result is kOk).
  int Receive(int timeout_ms, MotionSample* out, PacketResult* result, uint32_t* version) override {
    for (;;) {
      if (!dds_endpoint::WaitForUnread(reader_, timeout_ms)) return 0;
      const ReturnCode_t rc = reader_->take_next_sample(&d_, &info_);
      if (rc == ReturnCode_t::RETCODE_NO_DATA) return 0;
      if (rc != ReturnCode_t::RETCODE_OK) return -1;
      if (!info_.valid_data) continue;  // a writer went away: not a sample
      AircraftMotionMsg m;
      dds_codec::FromDds(d_, m);
      *out = ToMotionSample(m);
      *result = PacketResult::kOk;
      *version = 0;
      return 1;
    }
  }

 private:
  std::string name_ = "dds";
  Endpoint ep_;
  dds::DataReader* reader_ = nullptr;
  cybercue::msg::AircraftMotion d_;
  dds::SampleInfo info_;
};

}  // namespace

std::unique_ptr<MotionSource> OpenDdsMotionSource(const DdsMotionOptions& o) {
  return std::make_unique<DdsMotionSource>(o);
}

struct DdsMotionWriter::Impl {
  explicit Impl(const DdsMotionOptions& o) : ep(o, "cybercue_flight_model") {
    writer = ep.p.MakeWriter(ep.topic, kQos, kOwnPath, &match, dds::StatusMask::publication_matched());
  }
  ~Impl() { ep.p.Teardown(); }  // the writer goes before its listener
  dds_endpoint::MatchCount match;
  Endpoint ep;
  dds::DataWriter* writer = nullptr;
  cybercue::msg::AircraftMotion d;
};

DdsMotionWriter::DdsMotionWriter(const DdsMotionOptions& o) : impl_(std::make_unique<Impl>(o)) {}
DdsMotionWriter::~DdsMotionWriter() = default;

bool DdsMotionWriter::Publish(const AircraftMotionMsg& m) {
  dds_codec::ToDds(m, impl_->d);
  return impl_->writer->write(&impl_->d);
}

int DdsMotionWriter::matched() const { return impl_->match.matched; }

}  // namespace cybercue::transport
