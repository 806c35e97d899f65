#include "cybercue/transport/dds_motion.h"

#include <memory>
#include <string>

#include "AircraftMotionPubSubTypes.h"
#include "dds_endpoint.h"

namespace cybercue::transport {
namespace {

// The one QoS of the topic, its reader and its writer: best effort, keep-last
// 16, volatile (dds_motion.h says why). Data sharing off on both sides: every
// sample through the transport (no /dev/shm segments).
constexpr dds_endpoint::TopicQos kMotionQos{false, 16};
constexpr bool kMotionOwnPath = true;

dds_endpoint::ParticipantOptions Options(const DdsMotionOptions& o) {
  dds_endpoint::ParticipantOptions p;
  p.domain = o.domain;
  p.prefix = "--motion dds: ";
  p.loopback_only = o.loopback_only;
  return p;
}
constexpr dds_endpoint::OneTopicOptions kEndpoint{
    .topic = kDdsAircraftMotionTopic, .qos = kMotionQos, .own_path = kMotionOwnPath};

class DdsMotionSource final : public MotionSource {
 public:
  explicit DdsMotionSource(const DdsMotionOptions& o) : r_(Options(o), "cybercue_host_motion", kEndpoint) {}
  const std::string& name() const override { return name_; }
  // Receiver thread: one sample per call, in the order the writer wrote
  // them (a typed sample always decodes: *result is kOk).
  int Receive(int timeout_ms, MotionSample* out, PacketResult* result, uint32_t* version) override {
    for (;;) {
      if (!r_.Wait(timeout_ms)) return 0;
      AircraftMotionMsg m;
      bool valid = false;
      const ReturnCode_t rc = r_.TakeNext(m, &valid);
      if (rc == ReturnCode_t::RETCODE_NO_DATA) return 0;
      if (rc != ReturnCode_t::RETCODE_OK) return -1;
      if (!valid) continue;  // a writer went away: not a sample
      *out = ToMotionSample(m);
      *result = PacketResult::kOk;
      *version = 0;
      return 1;
    }
  }

 private:
  std::string name_ = "dds";
  dds_endpoint::Reader<cybercue::msg::AircraftMotionPubSubType> r_;
};

}  // namespace

std::unique_ptr<MotionSource> OpenDdsMotionSource(const DdsMotionOptions& o) {
  return std::make_unique<DdsMotionSource>(o);
}

struct DdsMotionWriter::Impl : dds_endpoint::Writer<cybercue::msg::AircraftMotionPubSubType> {
  explicit Impl(const DdsMotionOptions& o) : Writer(Options(o), "cybercue_flight_model", kEndpoint) {}
};

DdsMotionWriter::DdsMotionWriter(const DdsMotionOptions& o) : impl_(std::make_unique<Impl>(o)) {}
DdsMotionWriter::~DdsMotionWriter() = default;

bool DdsMotionWriter::Publish(const AircraftMotionMsg& m) { return impl_->Write(m); }

int DdsMotionWriter::matched() const { return impl_->matched(); }

}  // namespace cybercue::transport
