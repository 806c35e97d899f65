#include "dds_endpoint.h"

#include <cstdint>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/TransportDescriptorInterface.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include "cybercue/error.h"

namespace cybercue::transport::dds_endpoint {

void CheckDomain(int domain, const std::string& prefix) {
  if (domain < 0 || domain > 232)
    throw InputError(prefix + "--dds-domain " + std::to_string(domain) + ": must be in 0..232");
}

Participant::Participant(const ParticipantOptions& o, const char* name) {
  CheckDomain(o.domain, o.prefix);
  where_ = o.where.empty() ? o.prefix + "--dds-domain " + std::to_string(o.domain) : o.where;
  dds::DomainParticipantQos pqos = dds::PARTICIPANT_QOS_DEFAULT;
  pqos.name(name);
  for (const auto& [k, v] : o.properties) pqos.properties().properties().emplace_back(k, v);
  if (o.transport) {
    pqos.transport().use_builtin_transports = false;
    pqos.transport().user_transports.push_back(o.transport);
  } else if (o.loopback_only) {
    pqos.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    pqos.transport().user_transports.push_back(udp);
  }
  p_ = dds::DomainParticipantFactory::get_instance()->create_participant(static_cast<dds::DomainId_t>(o.domain), pqos);
  if (!p_) throw InputError(where_ + ": Fast DDS cannot create " + o.what);
}

dds::Topic* Participant::MakeTopic(dds::TypeSupport& ts, const char* name, const TopicQos& q, const char* hint) {
  if (ts.register_type(p_) != ReturnCode_t::RETCODE_OK)
    Fail("cannot register the type " + ts.get_type_name() + " of " + name);
  dds::TopicQos tq = p_->get_default_topic_qos();
  Apply(q, tq);
  dds::Topic* t = p_->create_topic(name, ts.get_type_name(), tq);
  if (!t) Fail(std::string("cannot create the topic ") + name + hint);
  return t;
}

dds::DataWriter* Participant::MakeWriter(dds::Topic* topic, const TopicQos& q, bool own_path,
                                         dds::DataWriterListener* l, const dds::StatusMask& mask, const char* hint) {
  if (!pub_ && !(pub_ = p_->create_publisher(dds::PUBLISHER_QOS_DEFAULT))) Fail("cannot create a publisher");
  dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
  Apply(q, wq);
  if (own_path) wq.data_sharing().off();
  dds::DataWriter* w = pub_->create_datawriter(topic, wq, l, mask);
  if (!w) Fail("cannot create a writer of " + topic->get_name() + hint);
  return w;
}

dds::DataReader* Participant::MakeReader(dds::Topic* topic, const TopicQos& q, bool own_path,
                                         dds::DataReaderListener* l, const dds::StatusMask& mask, const char* hint) {
  if (!sub_ && !(sub_ = p_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT))) Fail("cannot create a subscriber");
  dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
  Apply(q, rq);
  if (own_path) rq.data_sharing().off();
  dds::DataReader* r = sub_->create_datareader(topic, rq, l, mask);
  if (!r) Fail("cannot create a reader of " + topic->get_name() + hint);
  return r;
}

void Participant::Fail(const std::string& what) {
  Teardown();
  throw InputError(where_ + ": Fast DDS " + what);
}

void Participant::Teardown() {
  if (!p_) return;
  p_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(p_);
  p_ = nullptr;
  pub_ = nullptr;
  sub_ = nullptr;
}

bool WaitForUnread(dds::DataReader* r, int timeout_ms) {
  if (r->get_unread_count() > 0) return true;
  const int ms = timeout_ms < 0 ? 0 : timeout_ms;
  return r->wait_for_unread_message(
      eprosima::fastrtps::Duration_t(ms / 1000, static_cast<uint32_t>(ms % 1000) * 1'000'000u));
}

}  // namespace cybercue::transport::dds_endpoint
