#pragma once
// One Fast DDS 2.9 participant with its topics, writers and readers: the
// set-up every DDS endpoint of transport shares (dds_publisher.cpp,
// dds_stick.cpp, dds_motion.cpp), the one match listener, and the typed
// single-topic Writer and Reader of the stick and aircraft motion. Private to
// transport. Nothing here runs in the tick: endpoints are made and torn down
// by the threads that own them.
//
// Errors are InputError lines naming the flag: "<where>: Fast DDS <what>",
// where <where> is "[<prefix>]--dds-domain N" unless the options name it.
#include <atomic>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "dds_codec.h"

namespace eprosima::fastdds::rtps {
struct TransportDescriptorInterface;
}

namespace cybercue::transport::dds_endpoint {
namespace dds = eprosima::fastdds::dds;

// The QoS of a topic and of every writer and reader on it; durability is
// always volatile (no endpoint replays history to a late joiner).
struct TopicQos {
  bool reliable = false;  // false: best effort
  int depth = 1;          // keep-last depth
};
template <typename Qos>
void Apply(const TopicQos& t, Qos& q) {
  q.reliability().kind = t.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = t.depth;
  q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
}

// Throws InputError "<prefix>--dds-domain N: must be in 0..232".
void CheckDomain(int domain, const std::string& prefix = "");

struct ParticipantOptions {
  int domain = 0;      // 0..232
  std::string prefix;  // put before "--dds-domain N" in errors ("--motion dds: ")
  std::string where;   // names the endpoint in errors after the domain check; "" = prefix + "--dds-domain N"
  std::string what = "a participant";  // "Fast DDS cannot create <what>"
  // UDPv4 on 127.0.0.1 only: no shared memory, no other interface (tests).
  bool loopback_only = false;
  std::vector<std::pair<std::string, std::string>> properties;  // e.g. SecurityProperties() (dds_stick.h)
  // The only transport when set, in place of loopback_only's.
  std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> transport;
};

// The peers currently matched to one writer or reader (the current_count of
// its publication or subscription matched status). Set on a Fast DDS thread,
// read on any.
class MatchCount : public dds::DataWriterListener, public dds::DataReaderListener {
 public:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    matched = s.current_count;
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    matched = s.current_count;
  }
  std::atomic<int> matched{0};
};

// A participant and what it contains. Its owner declares the listeners it
// passes before the Participant (or calls Teardown() first), so that the
// writers and readers go before their listeners.
class Participant {
 public:
  // Throws InputError when the domain is out of range or Fast DDS refuses.
  Participant(const ParticipantOptions& o, const char* name);
  ~Participant() { Teardown(); }
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // Registers the generated type PubSubType and creates topic `name` with q.
  template <typename PubSubType>
  dds::Topic* MakeTopic(const char* name, const TopicQos& q, const char* hint = "") {
    types_.emplace_back(new PubSubType());
    return MakeTopic(types_.back(), name, q, hint);
  }
  // A writer (reader) on `topic` with the topic's QoS. own_path switches data
  // sharing off, so every sample goes through the participant's transport
  // (and its crypto plugin, when secured). `hint` ends the error line.
  dds::DataWriter* MakeWriter(dds::Topic* topic, const TopicQos& q, bool own_path, dds::DataWriterListener* l = nullptr,
                              const dds::StatusMask& mask = dds::StatusMask::all(), const char* hint = "");
  dds::DataReader* MakeReader(dds::Topic* topic, const TopicQos& q, bool own_path, dds::DataReaderListener* l = nullptr,
                              const dds::StatusMask& mask = dds::StatusMask::all(), const char* hint = "");

  [[noreturn]] void Fail(const std::string& what);  // tears down, throws "<where>: Fast DDS <what>"
  // Deletes every entity and the participant; idempotent.
  void Teardown();

 private:
  dds::Topic* MakeTopic(dds::TypeSupport& ts, const char* name, const TopicQos& q, const char* hint);
  dds::DomainParticipant* p_ = nullptr;
  dds::Publisher* pub_ = nullptr;   // made with the first writer
  dds::Subscriber* sub_ = nullptr;  // made with the first reader
  std::vector<dds::TypeSupport> types_;
  std::string where_;
};

// Waits up to timeout_ms (< 0: not at all) until r holds an unread sample;
// false on a timeout.
bool WaitForUnread(dds::DataReader* r, int timeout_ms);

// A participant of its own with one topic of the generated type PubSub: the
// stick's and the aircraft motion's endpoints.
template <typename PubSub>
struct OneTopic {
  OneTopic(const ParticipantOptions& o, const char* name, const char* topic_name, const TopicQos& q, const char* hint)
      : p(o, name), topic(p.MakeTopic<PubSub>(topic_name, q, hint)) {}
  Participant p;
  dds::Topic* topic;
};

// What a single-topic endpoint is made with; the hints end the error line
// when Fast DDS refuses the topic or the writer/reader.
struct OneTopicOptions {
  const char* topic = "";
  TopicQos qos;
  bool own_path = true;  // data sharing off (Participant::MakeWriter)
  const char* topic_hint = "";
  const char* endpoint_hint = "";
};

// The one writer of a OneTopic. Write() fills the one sample it keeps from a
// message mirror (dds_codec.h) and writes it; matched() counts the readers.
template <typename PubSub>
class Writer {
 public:
  Writer(const ParticipantOptions& po, const char* participant_name, const OneTopicOptions& o)
      : ep_(po, participant_name, o.topic, o.qos, o.topic_hint) {
    w_ = ep_.p.MakeWriter(ep_.topic, o.qos, o.own_path, &match_, dds::StatusMask::publication_matched(),
                          o.endpoint_hint);
  }
  ~Writer() { ep_.p.Teardown(); }  // the writer goes before its listener
  template <typename Msg>
  bool Write(const Msg& m) {
    dds_codec::ToDds(m, sample_);
    return w_->write(&sample_);
  }
  int matched() const { return match_.matched; }

 private:
  MatchCount match_;
  OneTopic<PubSub> ep_;
  dds::DataWriter* w_ = nullptr;
  typename PubSub::type sample_;
};

// The one reader of a OneTopic, taken from by one thread. matched() counts
// the writers.
template <typename PubSub>
class Reader {
 public:
  Reader(const ParticipantOptions& po, const char* participant_name, const OneTopicOptions& o)
      : ep_(po, participant_name, o.topic, o.qos, o.topic_hint) {
    r_ = ep_.p.MakeReader(ep_.topic, o.qos, o.own_path, &match_, dds::StatusMask::subscription_matched(),
                          o.endpoint_hint);
  }
  ~Reader() { ep_.p.Teardown(); }  // the reader goes before its listener
  bool Wait(int timeout_ms) { return WaitForUnread(r_, timeout_ms); }
  // Takes the next sample. RETCODE_OK with *valid false: no data (a writer
  // went away); with *valid true: m holds the sample, decoded.
  template <typename Msg>
  ReturnCode_t TakeNext(Msg& m, bool* valid) {
    const ReturnCode_t rc = r_->take_next_sample(&sample_, &info_);
    *valid = rc == ReturnCode_t::RETCODE_OK && info_.valid_data;
    if (*valid) dds_codec::FromDds(sample_, m);
    return rc;
  }
  int matched() const { return match_.matched; }

 private:
  MatchCount match_;
  OneTopic<PubSub> ep_;
  dds::DataReader* r_ = nullptr;
  typename PubSub::type sample_;
  dds::SampleInfo info_;
};

}  // namespace cybercue::transport::dds_endpoint
