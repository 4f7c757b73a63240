// The shipped Fast DDS XML profiles (deploy/fastdds-profiles.xml) load, and each topic class's
// profile carries what the compiled-in preset sets (a profile replaces the whole QoS).
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "services/common/dds/participant.h"

namespace arl::dds {
namespace {

TEST(QosProfilesTest, XmlProfilesMatchTheCompiledPresets) {
  auto* factory = fd::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(ARL_SOURCE_DIR "/deploy/fastdds-profiles.xml"),
            ReturnCode_t::RETCODE_OK);
  Participant p(150, "qos-profiles-test");
  fd::Publisher* pub = p.get()->create_publisher(fd::PUBLISHER_QOS_DEFAULT);
  fd::Subscriber* sub = p.get()->create_subscriber(fd::SUBSCRIBER_QOS_DEFAULT);
  for (TopicClass c :
       {TopicClass::kWork, TopicClass::kQuery, TopicClass::kState, TopicClass::kWorker}) {
    SCOPED_TRACE(profileName(c));
    fd::DataWriterQos w;
    ASSERT_EQ(pub->get_datawriter_qos_from_profile(profileName(c), w), ReturnCode_t::RETCODE_OK);
    const fd::DataWriterQos wc = writerQos(c);
    EXPECT_EQ(w.reliability().kind, wc.reliability().kind);
    EXPECT_EQ(w.durability().kind, wc.durability().kind);
    EXPECT_EQ(w.history().kind, wc.history().kind);
    EXPECT_EQ(w.resource_limits().max_instances, wc.resource_limits().max_instances);
    EXPECT_EQ(w.resource_limits().max_samples_per_instance,
              wc.resource_limits().max_samples_per_instance);
    EXPECT_EQ(w.liveliness().kind, wc.liveliness().kind);
    EXPECT_EQ(w.liveliness().lease_duration, wc.liveliness().lease_duration);
    EXPECT_EQ(w.reliable_writer_qos().times.heartbeatPeriod,
              wc.reliable_writer_qos().times.heartbeatPeriod);
    EXPECT_EQ(w.reliable_writer_qos().times.initialHeartbeatDelay,
              wc.reliable_writer_qos().times.initialHeartbeatDelay);
    fd::DataReaderQos r;
    ASSERT_EQ(sub->get_datareader_qos_from_profile(profileName(c), r), ReturnCode_t::RETCODE_OK);
    const fd::DataReaderQos rc = readerQos(c);
    EXPECT_EQ(r.reliability().kind, rc.reliability().kind);
    EXPECT_EQ(r.durability().kind, rc.durability().kind);
    EXPECT_EQ(r.history().kind, rc.history().kind);
    EXPECT_EQ(r.resource_limits().max_instances, rc.resource_limits().max_instances);
    EXPECT_EQ(r.reliable_reader_qos().times.initialAcknackDelay,
              rc.reliable_reader_qos().times.initialAcknackDelay);
  }
  p.get()->delete_publisher(pub);
  p.get()->delete_subscriber(sub);
}

}  // namespace
}  // namespace arl::dds
