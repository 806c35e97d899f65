#include "cybercue/transport/dds_publisher.h"

#include <memory>
#include <string>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "ActuatorSetpointsPubSubTypes.h"
#include "TrackingStatePubSubTypes.h"
#include "dds_codec.h"
#include "dds_endpoint.h"

namespace cybercue::transport {
namespace dds = eprosima::fastdds::dds;
namespace {

// The QoS: reliable, keep-last 10, volatile. Reliable repairs come from
// the writer's history, so a reader that misses samples (its side of
// discovery completing after the writer's, a stall, lost datagrams) gets back
// at most the newest 10 written (tests/transport/dds_test.cpp measures it).
// Keep-last never blocks the writer. The one QoS of both topics, their
// writers and their readers.
constexpr int kHistoryDepth = 10;
constexpr dds_endpoint::TopicQos kStateQos{true, kHistoryDepth};

dds_endpoint::ParticipantOptions Options(const DdsOptions& o) {
  dds_endpoint::ParticipantOptions p;
  p.domain = o.domain;
  p.loopback_only = o.loopback_only;
  p.properties = o.properties;
  p.transport = o.transport;
  return p;
}

// The participant and both topics: shared by the publisher and subscriber.
struct Endpoint {
  Endpoint(const DdsOptions& o, const char* name) : p(Options(o), name) {
    state = p.MakeTopic<cybercue::msg::TrackingStatePubSubType>(kDdsStateTopic, kStateQos);
    setpoints = p.MakeTopic<cybercue::msg::ActuatorSetpointsPubSubType>(kDdsSetpointsTopic, kStateQos);
  }
  dds_endpoint::Participant p;
  dds::Topic* state = nullptr;
  dds::Topic* setpoints = nullptr;
};

}  // namespace

struct DdsPublisher::Impl {
  explicit Impl(const DdsOptions& o) : ep(o, "cybercue_host") {
    // Secured: every sample through the crypto plugin. A transport of the
    // caller's: every sample through it (data sharing would pass it by).
    const bool own_path = !o.properties.empty() || o.transport;
    state_w = ep.p.MakeWriter(ep.state, kStateQos, own_path, &state_l);
    setpoints_w = ep.p.MakeWriter(ep.setpoints, kStateQos, own_path, &setpoints_l);
  }
  ~Impl() {
    // Reliable: let matched readers acknowledge the last samples (the final
    // PARKED setpoint) before the writers go, or a reader can miss them.
    const eprosima::fastrtps::Duration_t wait(1, 0);
    for (dds::DataWriter* w : {state_w, setpoints_w})
      if (w) (void)w->wait_for_acknowledgments(wait);
    ep.p.Teardown();  // writers go before their listeners
  }
  dds_endpoint::MatchCount state_l, setpoints_l;
  Endpoint ep;
  dds::DataWriter* state_w = nullptr;
  dds::DataWriter* setpoints_w = nullptr;
  cybercue::msg::TrackingState state;
  cybercue::msg::ActuatorSetpoints setpoints;
};

DdsPublisher::DdsPublisher(const DdsOptions& o) : impl_(std::make_unique<Impl>(o)) {}
DdsPublisher::~DdsPublisher() = default;

bool DdsPublisher::Publish(const StateMsg& m) {
  dds_codec::ToDds(m, impl_->state);
  return impl_->state_w->write(&impl_->state);
}
bool DdsPublisher::Publish(const SetpointsMsg& m) {
  dds_codec::ToDds(m, impl_->setpoints);
  return impl_->setpoints_w->write(&impl_->setpoints);
}
int DdsPublisher::matched_state() const { return impl_->state_l.matched; }
int DdsPublisher::matched_setpoints() const { return impl_->setpoints_l.matched; }

namespace {
// Decodes each sample a reader takes and hands it on; counts the matched writers.
template <typename Dds, typename Msg>
class Forwarder : public dds_endpoint::MatchCount {
 public:
  explicit Forwarder(std::function<void(const Msg&)> f) : f_(std::move(f)) {}
  void on_data_available(dds::DataReader* r) override {
    Dds d;
    dds::SampleInfo info;
    while (r->take_next_sample(&d, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      Msg m;
      dds_codec::FromDds(d, m);
      if (f_) f_(m);
    }
  }

 private:
  std::function<void(const Msg&)> f_;
};
}  // namespace

struct DdsSubscriber::Impl {
  Impl(const DdsOptions& o, std::function<void(const StateMsg&)> a, std::function<void(const SetpointsMsg&)> b)
      : state_f(std::move(a)), setpoints_f(std::move(b)), ep(o, "cybercue_reader") {
    const bool own_path = o.transport != nullptr;
    ep.p.MakeReader(ep.state, kStateQos, own_path, &state_f);
    ep.p.MakeReader(ep.setpoints, kStateQos, own_path, &setpoints_f);
  }
  ~Impl() { ep.p.Teardown(); }  // readers go before their listeners
  Forwarder<cybercue::msg::TrackingState, StateMsg> state_f;
  Forwarder<cybercue::msg::ActuatorSetpoints, SetpointsMsg> setpoints_f;
  Endpoint ep;
};

DdsSubscriber::DdsSubscriber(const DdsOptions& o, std::function<void(const StateMsg&)> on_state,
                             std::function<void(const SetpointsMsg&)> on_setpoints)
    : impl_(std::make_unique<Impl>(o, std::move(on_state), std::move(on_setpoints))) {}
DdsSubscriber::~DdsSubscriber() = default;
int DdsSubscriber::matched_state() const { return impl_->state_f.matched; }
int DdsSubscriber::matched_setpoints() const { return impl_->setpoints_f.matched; }

}  // namespace cybercue::transport
