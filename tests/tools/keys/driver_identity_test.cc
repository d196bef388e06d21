// One identity per vehicle driver, enforced by DDS Security (tools/keys/keystore.h): a
// participant written here with the plain Fast DDS API, none of the project's DDS code, holding
// driver 2's certificate, key and signed permissions from a keystore that dnmpc-keys made, may
// write vehicle 2's measurements and read its commands in vehicle 2's partition
// ("P/vehicle_2", docs/vehicle-interface.md) and nothing of vehicle 3's: Fast DDS refuses the
// endpoints locally, and when the driver moves an allowed endpoint into vehicle 3's partition
// afterwards (a change Fast DDS does not check locally, as a modified driver would skip any
// local check), agent 3's participant refuses to match it: its permissions are signed, and
// the receiving side checks them.
// Network safety: the plain participant is UDPv4 on 127.0.0.1 only with unicast peers
// (tests/tools/launch/plain_dds_loopback.h), the project's ones are loopback-only.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/endpoints.h"
#include "common/dds/participant.h"
#include "common/dds/security.h"
#include "common/settings/scenario_yaml.h"
#include "idl/dnmpcPubSubTypes.h"
#include "tests/common/dds/dds_test_support.h"
#include "tests/tools/launch/plain_dds_loopback.h"
#include "tools/keys/keystore.h"

namespace dnmpc {
namespace {

namespace fs = std::filesystem;
using namespace eprosima::fastdds::dds;
using testing::kDiscoveryTimeout;
using testing::testParticipantOptions;
using testing::testPartition;

// One keystore of paper_weak's five agents for the test process, removed at exit.
const std::string& keystore() {
  struct Directory {
    std::string path = "/tmp/dnmpc_driver_identity_test_" + std::to_string(::getpid());
    Directory() {
      fs::remove_all(path);
      KeystoreOptions options;
      options.quiet = true;
      createKeystore(path,
                     keystoreIdentities(loadScenarioFile(
                         testing::sourcePath("scenarios/paper_weak.yaml"))),
                     options);
    }
    ~Directory() { fs::remove_all(path); }
  };
  static const Directory directory;
  return directory.path;
}

std::string uri(const std::string& relative) {
  return "file://" + fs::absolute(keystore() + "/" + relative).string();
}

// The driver as a user writes one: the plain API, the keystore's files named in the
// participant's properties (Fast DDS's builtin security plugins).
class PlainSecuredDriver {
 public:
  explicit PlainSecuredDriver(const std::string& identity) {
    DomainParticipantQos qos = dnmpc::testing::plainLoopbackQos("plain_" + identity);
    auto& properties = qos.properties().properties();
    properties.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri("identity_ca.pem"));
    properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate",
                            uri(identity + "/cert.pem"));
    properties.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(identity + "/key.pem"));
    properties.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca",
                            uri("permissions_ca.pem"));
    properties.emplace_back("dds.sec.access.builtin.Access-Permissions.governance",
                            uri("governance.p7s"));
    properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions",
                            uri(identity + "/permissions.p7s"));
    properties.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
    participant_ = DomainParticipantFactory::get_instance()->create_participant(
        static_cast<DomainId_t>(testing::testDomainId()), qos);
    if (participant_ == nullptr) throw std::runtime_error("no secured participant");
    TypeSupport measurement_type(new dnmpc_idl::VehicleMeasurementPubSubType());
    TypeSupport command_type(new dnmpc_idl::VehicleCommandPubSubType());
    measurement_type.register_type(participant_);
    command_type.register_type(participant_);
    measurements_ = participant_->create_topic("dnmpc/vehicle_measurement",
                                               measurement_type.get_type_name(), TOPIC_QOS_DEFAULT);
    commands_ = participant_->create_topic("dnmpc/vehicle_command", command_type.get_type_name(),
                                           TOPIC_QOS_DEFAULT);
    if (measurements_ == nullptr || commands_ == nullptr) throw std::runtime_error("no topics");
  }
  ~PlainSecuredDriver() {
    participant_->delete_contained_entities();
    DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  static DataWriterQos writerQos() {
    DataWriterQos qos = DATAWRITER_QOS_DEFAULT;
    qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
    qos.durability().kind = VOLATILE_DURABILITY_QOS;
    qos.history().kind = KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 2;
    return qos;
  }
  static DataReaderQos readerQos() {
    DataReaderQos qos = DATAREADER_QOS_DEFAULT;
    qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
    qos.durability().kind = VOLATILE_DURABILITY_QOS;
    qos.history().kind = KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 2;
    return qos;
  }

  // A publisher in these partitions (none: the default partition) and a writer of `topic` on
  // it; null when Fast DDS refuses the writer.
  DataWriter* writer(Topic* topic, const std::vector<std::string>& partitions,
                     Publisher** publisher_out = nullptr) {
    PublisherQos qos;
    for (const std::string& partition : partitions) qos.partition().push_back(partition.c_str());
    Publisher* publisher = participant_->create_publisher(qos);
    if (publisher == nullptr) throw std::runtime_error("no publisher");
    if (publisher_out != nullptr) *publisher_out = publisher;
    return publisher->create_datawriter(topic, writerQos());
  }
  DataReader* reader(Topic* topic, const std::vector<std::string>& partitions,
                     Subscriber** subscriber_out = nullptr) {
    SubscriberQos qos;
    for (const std::string& partition : partitions) qos.partition().push_back(partition.c_str());
    Subscriber* subscriber = participant_->create_subscriber(qos);
    if (subscriber == nullptr) throw std::runtime_error("no subscriber");
    if (subscriber_out != nullptr) *subscriber_out = subscriber;
    return subscriber->create_datareader(topic, readerQos());
  }

  Topic* measurements() const { return measurements_; }
  Topic* commands() const { return commands_; }

 private:
  DomainParticipant* participant_ = nullptr;
  Topic* measurements_ = nullptr;
  Topic* commands_ = nullptr;
};

std::string vehicle(int id) { return testPartition() + "/vehicle_" + std::to_string(id); }

dnmpc_idl::VehicleMeasurement measurementOf(int id, double x_m) {
  dnmpc_idl::VehicleMeasurement measurement;
  measurement.agent_id(id);
  measurement.stamp_ns(0);
  measurement.state().x_m(x_m);
  return measurement;
}

// The project's participant of `identity` (an agent, the simulator), in the test partition.
ParticipantOptions secured(const std::string& identity) {
  ParticipantOptions options = testParticipantOptions("driver_test_" + identity);
  options.keystore = keystore();
  options.identity = identity;
  return options;
}

// Waits up to `timeout` for the reader's messages; returns those taken.
template <typename Message>
std::vector<Message> received(DdsReader<Message>& reader, std::chrono::milliseconds timeout) {
  std::vector<Message> messages;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (messages.empty() && std::chrono::steady_clock::now() < deadline) {
    reader.waitForMessages(std::chrono::milliseconds(20));
    reader.take(&messages);
  }
  return messages;
}

TEST(DriverIdentity, DriverTwoMayUseVehicleTwosTopicsOnlyAndNothingElse) {
  PlainSecuredDriver driver("driver_2");
  // Vehicle 2's measurements out, its commands in: allowed, under any run partition and in
  // the default partition's vehicle_2.
  EXPECT_NE(driver.writer(driver.measurements(), {vehicle(2)}), nullptr);
  EXPECT_NE(driver.writer(driver.measurements(), {"vehicle_2"}), nullptr);
  EXPECT_NE(driver.reader(driver.commands(), {vehicle(2)}), nullptr);
  // Vehicle 3's: refused, also beside vehicle 2's, and so are the partitions that would match
  // vehicle 3's as patterns, the run's own partition and the default one.
  for (const std::vector<std::string>& partitions : std::vector<std::vector<std::string>>{
           {vehicle(3)},
           {vehicle(2), vehicle(3)},
           {"*"},
           {testPartition() + "/vehicle_*"},
           {testPartition() + "/vehicle_[23]"},
           {testPartition()},
           {},
           {vehicle(12)}}) {
    const std::string named = partitions.empty() ? "(default)" : partitions.front();
    EXPECT_EQ(driver.writer(driver.measurements(), partitions), nullptr) << named;
    EXPECT_EQ(driver.reader(driver.commands(), partitions), nullptr) << named;
  }
  // A driver neither commands nor reads measurements, not even its own vehicle's.
  EXPECT_EQ(driver.writer(driver.commands(), {vehicle(2)}), nullptr);
  EXPECT_EQ(driver.reader(driver.measurements(), {vehicle(2)}), nullptr);
}

// Vehicle 2's measurement reaches agent 2. Moved into vehicle 3's partition, the same writer
// never matches agent 3's reader and nothing it writes arrives there, while the simulator's
// writer in that partition (which may write every vehicle's) does, in the time the driver had.
TEST(DriverIdentity, AgentThreeRefusesDriverTwosMeasurementsMovedIntoItsPartition) {
  testing::IntraprocessDeliveryOff through_the_transport;
  PlainSecuredDriver driver("driver_2");
  DdsParticipant agent2(secured("agent_2"));
  DdsParticipant agent3(secured("agent_3"));
  DdsReader<VehicleMeasurement> reader2(agent2, TopicTraits<VehicleMeasurement>::readerQos(),
                                        std::nullopt,
                                        agent2.subscriberIn({vehiclePartition(testPartition(), 2)}));
  DdsReader<VehicleMeasurement> reader3(agent3, TopicTraits<VehicleMeasurement>::readerQos(),
                                        std::nullopt,
                                        agent3.subscriberIn({vehiclePartition(testPartition(), 3)}));
  Publisher* publisher = nullptr;
  DataWriter* writer = driver.writer(driver.measurements(), {vehicle(2)}, &publisher);
  ASSERT_NE(writer, nullptr);
  ASSERT_EQ(reader2.waitForMatchedWriters(1, kDiscoveryTimeout), 1);
  // The writer's side too (its crypto tokens exchanged): a volatile sample written before would
  // be lost.
  const auto deadline = std::chrono::steady_clock::now() + kDiscoveryTimeout;
  PublicationMatchedStatus matched;
  while (writer->get_publication_matched_status(matched) == ReturnCode_t::RETCODE_OK &&
         matched.current_count < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(matched.current_count, 1);
  dnmpc_idl::VehicleMeasurement own = measurementOf(2, 2.0);
  ASSERT_TRUE(writer->write(&own));
  const std::vector<VehicleMeasurement> at2 = received(reader2, std::chrono::seconds(5));
  ASSERT_EQ(at2.size(), 1u);
  EXPECT_EQ(at2[0].agent_id, 2);
  EXPECT_EQ(at2[0].state(kX), 2.0);

  PublisherQos moved = publisher->get_qos();
  moved.partition().clear();
  moved.partition().push_back(vehicle(3).c_str());
  ASSERT_EQ(publisher->set_qos(moved), ReturnCode_t::RETCODE_OK);  // not checked locally
  for (int i = 0; i < 20; ++i) {
    dnmpc_idl::VehicleMeasurement forged = measurementOf(3, 300.0);
    writer->write(&forged);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // The move was announced (agent 2's reader let the writer go), and agent 3 refused it.
  EXPECT_EQ(reader2.matchedWriterCount(), 0);
  EXPECT_EQ(reader3.matchedWriterCount(), 0);
  EXPECT_TRUE(received(reader3, std::chrono::milliseconds(200)).empty());
  // The control: the simulator's writer there is matched and heard within the same time.
  DdsParticipant simulator(secured("simulator"));
  DdsWriter<VehicleMeasurement> genuine(simulator, TopicTraits<VehicleMeasurement>::writerQos(),
                                        simulator.publisherIn({vehiclePartition(testPartition(), 3)}));
  ASSERT_EQ(genuine.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
  VehicleMeasurement measurement;
  measurement.agent_id = 3;
  measurement.state(kX) = 3.0;
  ASSERT_TRUE(genuine.write(measurement));
  const std::vector<VehicleMeasurement> at3 = received(reader3, std::chrono::seconds(1));
  ASSERT_EQ(at3.size(), 1u);
  EXPECT_EQ(at3[0].state(kX), 3.0);  // the simulator's, none of the driver's 300 m
  EXPECT_EQ(reader3.matchedWriterCount(), 1);
}

// The other way: agent 2's commands reach driver 2; driver 2's reader moved into vehicle 3's
// partition is refused by agent 3's writer and hears none of agent 3's commands.
TEST(DriverIdentity, AgentThreeKeepsItsCommandsFromDriverTwo) {
  testing::IntraprocessDeliveryOff through_the_transport;
  PlainSecuredDriver driver("driver_2");
  DdsParticipant agent2(secured("agent_2"));
  DdsParticipant agent3(secured("agent_3"));
  DdsWriter<VehicleCommand> writer2(agent2, TopicTraits<VehicleCommand>::writerQos(),
                                    agent2.publisherIn({vehiclePartition(testPartition(), 2)}));
  DdsWriter<VehicleCommand> writer3(agent3, TopicTraits<VehicleCommand>::writerQos(),
                                    agent3.publisherIn({vehiclePartition(testPartition(), 3)}));
  Subscriber* subscriber = nullptr;
  DataReader* reader = driver.reader(driver.commands(), {vehicle(2)}, &subscriber);
  ASSERT_NE(reader, nullptr);
  ASSERT_EQ(writer2.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
  auto take = [&](std::chrono::milliseconds timeout) {
    std::vector<dnmpc_idl::VehicleCommand> taken;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (taken.empty() && std::chrono::steady_clock::now() < deadline) {
      reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 20'000'000));
      dnmpc_idl::VehicleCommand command;
      SampleInfo info;
      while (reader->take_next_sample(&command, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) taken.push_back(command);
      }
    }
    return taken;
  };
  VehicleCommand command;
  command.agent_id = 2;
  ASSERT_TRUE(writer2.write(command));
  const auto own = take(std::chrono::seconds(5));
  ASSERT_EQ(own.size(), 1u);
  EXPECT_EQ(own[0].agent_id(), 2);

  SubscriberQos moved = subscriber->get_qos();
  moved.partition().clear();
  moved.partition().push_back(vehicle(3).c_str());
  ASSERT_EQ(subscriber->set_qos(moved), ReturnCode_t::RETCODE_OK);
  command.agent_id = 3;
  for (int i = 0; i < 20; ++i) {
    writer3.write(command);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(writer2.matchedReaderCount(), 0);  // the move was announced
  EXPECT_EQ(writer3.matchedReaderCount(), 0);  // and agent 3 refused it
  EXPECT_TRUE(take(std::chrono::milliseconds(200)).empty());
  // The control: the simulator's reader there hears agent 3.
  DdsParticipant simulator(secured("simulator"));
  DdsReader<VehicleCommand> genuine(simulator, TopicTraits<VehicleCommand>::readerQos(),
                                    std::nullopt,
                                    simulator.subscriberIn({vehiclePartition(testPartition(), 3)}));
  ASSERT_EQ(writer3.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
  ASSERT_TRUE(writer3.write(command));
  const std::vector<VehicleCommand> heard = received(genuine, std::chrono::seconds(1));
  ASSERT_EQ(heard.size(), 1u);
  EXPECT_EQ(heard[0].agent_id, 3);
}

}  // namespace
}  // namespace dnmpc
