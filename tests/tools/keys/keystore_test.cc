// The keystore of a scenario (tools/keys/keystore.h) and DDS Security with it over loopback:
// the permissions follow the roles, keys are private, nothing is overwritten, secured
// participants talk while an unsecured one hears nothing, a permission not granted is refused,
// and a broken keystore is reported with the file at fault.
#include "tools/keys/keystore.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "common/dds/dds_error.h"
#include "common/dds/endpoints.h"
#include "common/dds/security.h"
#include "common/settings/scenario_yaml.h"
#include "tests/common/dds/dds_test_support.h"

namespace dnmpc {
namespace {

namespace fs = std::filesystem;
using testing::kDiscoveryTimeout;
using testing::testParticipantOptions;

bool contains(const std::vector<std::string>& topics, const std::string& name) {
  return std::find(topics.begin(), topics.end(), name) != topics.end();
}

const KeystoreIdentity& identityNamed(const std::vector<KeystoreIdentity>& all,
                                      const std::string& name) {
  const auto found = std::find_if(all.begin(), all.end(),
                                  [&](const KeystoreIdentity& i) { return i.name == name; });
  if (found == all.end()) throw std::runtime_error("no identity " + name);
  return *found;
}

ScenarioSettings paperWeak() {
  return loadScenarioFile(testing::sourcePath("scenarios/paper_weak.yaml"));
}

// One keystore for the whole test process (openssl takes ~0.1 s per identity), removed at exit.
const std::string& sharedKeystore() {
  struct Directory {
    std::string path = "/tmp/dnmpc_keystore_test_" + std::to_string(::getpid());
    Directory() {
      fs::remove_all(path);
      KeystoreOptions options;
      options.quiet = true;
      createKeystore(path, keystoreIdentities(paperWeak()), options);
    }
    ~Directory() { fs::remove_all(path); }
  };
  static const Directory directory;
  return directory.path;
}

ParticipantOptions securedOptions(const std::string& name, const std::string& identity) {
  ParticipantOptions options = testParticipantOptions(name);
  options.keystore = sharedKeystore();
  options.identity = identity;
  return options;
}

TrajectoryPacket planOf(int origin_id) {
  TrajectoryPacket packet;
  packet.origin_id = packet.sender_id = origin_id;
  packet.sequence = 1;
  packet.trajectory.codec = CodecKind::kRaw;
  packet.trajectory.payload.assign(84, 1.5f);
  return packet;
}

TEST(Keystore, PermissionsFollowTheRolesOfTheScenario) {
  const std::vector<KeystoreIdentity> all = keystoreIdentities(paperWeak());
  // Five agents, the recorder, an operator, the simulator, five drivers, a monitor.
  ASSERT_EQ(all.size(), 14u);
  const std::string mission = "dnmpc/mission";
  const KeystoreIdentity& leader = identityNamed(all, "agent_1");
  const KeystoreIdentity& follower = identityNamed(all, "agent_4");
  const KeystoreIdentity& recorder = identityNamed(all, "recorder");
  const KeystoreIdentity& operator_identity = identityNamed(all, "operator");
  EXPECT_TRUE(contains(leader.publish, mission));
  EXPECT_FALSE(contains(follower.publish, mission));
  EXPECT_TRUE(contains(follower.subscribe, mission));
  // Only the leader writes the mission; the operator (dnmpc-mission) requests one.
  EXPECT_FALSE(contains(operator_identity.publish, mission));
  EXPECT_TRUE(contains(operator_identity.publish, "dnmpc/mission_request"));
  EXPECT_TRUE(contains(operator_identity.subscribe, mission));
  EXPECT_TRUE(contains(leader.subscribe, "dnmpc/mission_request"));
  for (const KeystoreIdentity& identity : all) {
    EXPECT_EQ(contains(identity.publish, mission), identity.name == "agent_1") << identity.name;
  }
  EXPECT_EQ(recorder.publish,
            (std::vector<std::string>{"dnmpc/clock_tick", "dnmpc/resume_point"}));
  // Only the clock ticks, and only the recorder says where a lost agent's vehicle was left.
  for (const KeystoreIdentity& identity : all) {
    EXPECT_EQ(contains(identity.publish, "dnmpc/clock_tick"), identity.name == "recorder")
        << identity.name;
    EXPECT_EQ(contains(identity.publish, "dnmpc/resume_point"), identity.name == "recorder")
        << identity.name;
  }
  EXPECT_TRUE(contains(follower.subscribe, "dnmpc/resume_point"));
  // The vehicle interface: only the simulator (every vehicle) and driver N (vehicle N's
  // partition only) measure vehicles; agent N commands its own vehicle only.
  const std::string measurements = "dnmpc/vehicle_measurement";
  const std::string commands = "dnmpc/vehicle_command";
  const KeystoreIdentity& simulator = identityNamed(all, "simulator");
  EXPECT_TRUE(contains(simulator.publish, measurements));
  EXPECT_TRUE(contains(simulator.subscribe, commands));
  for (const KeystoreIdentity& identity : all) {
    EXPECT_EQ(contains(identity.publish, measurements), identity.name == "simulator")
        << identity.name;
    EXPECT_EQ(contains(identity.subscribe, commands), identity.name == "simulator")
        << identity.name;
    EXPECT_FALSE(contains(identity.publish, commands)) << identity.name;  // any partition
    EXPECT_FALSE(contains(identity.subscribe, measurements)) << identity.name;
  }
  for (int id = 1; id <= 5; ++id) {
    const std::vector<std::string> own = {"vehicle_" + std::to_string(id),
                                          "*/vehicle_" + std::to_string(id)};
    EXPECT_EQ(vehiclePartitionPatterns(id), own);
    const KeystoreIdentity& driver = identityNamed(all, "driver_" + std::to_string(id));
    ASSERT_EQ(driver.partition_rules.size(), 1u);
    EXPECT_EQ(driver.partition_rules[0].publish, std::vector<std::string>{measurements});
    EXPECT_EQ(driver.partition_rules[0].subscribe, std::vector<std::string>{commands});
    EXPECT_EQ(driver.partition_rules[0].partitions, own);
    EXPECT_TRUE(driver.publish.empty());
    EXPECT_EQ(driver.subscribe, (std::vector<std::string>{"dnmpc/clock_tick", "dnmpc/run_start"}));
    const KeystoreIdentity& agent = identityNamed(all, "agent_" + std::to_string(id));
    ASSERT_EQ(agent.partition_rules.size(), 1u);
    EXPECT_EQ(agent.partition_rules[0].publish, std::vector<std::string>{commands});
    EXPECT_EQ(agent.partition_rules[0].subscribe, std::vector<std::string>{measurements});
    EXPECT_EQ(agent.partition_rules[0].partitions, own);
  }
  // Each partition rule is an allow rule of its own, after the one of any partition.
  const std::string driver_xml = permissionsXml(identityNamed(all, "driver_2"));
  const std::size_t any = driver_xml.find("<partition>*</partition>");
  const std::size_t own = driver_xml.find(
      "<partitions><partition>vehicle_2</partition><partition>*/vehicle_2</partition>"
      "</partitions>");
  ASSERT_NE(any, std::string::npos) << driver_xml;
  ASSERT_NE(own, std::string::npos) << driver_xml;
  EXPECT_LT(driver_xml.find("<allow_rule>"), any);
  EXPECT_LT(any, driver_xml.rfind("<allow_rule>"));
  EXPECT_LT(driver_xml.rfind("<allow_rule>"), own);
  const std::string xml = permissionsXml(follower);
  EXPECT_NE(xml.find("<subject_name>CN=dnmpc agent_4,O=dnmpc,C=ZZ</subject_name>"),
            std::string::npos);
  EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
}

TEST(Keystore, KeysArePrivateAndNothingIsOverwritten) {
  const std::string& directory = sharedKeystore();
  for (const auto& entry : fs::recursive_directory_iterator(directory)) {
    const fs::perms perms = fs::status(entry.path()).permissions();
    EXPECT_EQ(perms & (fs::perms::group_all | fs::perms::others_all), fs::perms::none)
        << entry.path();
  }
  EXPECT_TRUE(fs::exists(directory + "/private/identity_ca_key.pem"));
  const auto before = fs::last_write_time(directory + "/agent_1/key.pem");
  KeystoreOptions options;
  options.quiet = true;
  EXPECT_THROW(createKeystore(directory, keystoreIdentities(paperWeak()), options),
               std::invalid_argument);
  EXPECT_EQ(fs::last_write_time(directory + "/agent_1/key.pem"), before);
}

// Two agents of the keystore exchange a plan; a participant without a certificate on the same
// domain and partition matches neither of them and receives nothing.
TEST(Keystore, SecuredParticipantsTalkAndAnUnsecuredOneHearsNothing) {
  DdsParticipant agent1(securedOptions("secure_agent_1", "agent_1"));
  DdsParticipant agent2(securedOptions("secure_agent_2", "agent_2"));
  // Two outsiders (one would match its own writer with its own reader).
  DdsParticipant listening(testParticipantOptions("outsider_listening"));
  DdsParticipant forging(testParticipantOptions("outsider_forging"));
  DdsWriter<TrajectoryPacket> writer(agent1);
  DdsReader<TrajectoryPacket> reader(agent2);
  DdsReader<TrajectoryPacket> eavesdropper(listening);
  DdsWriter<TrajectoryPacket> forger(forging);
  ASSERT_EQ(writer.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
  ASSERT_TRUE(writer.write(planOf(1)));
  std::vector<TrajectoryPacket> received;
  const auto deadline = std::chrono::steady_clock::now() + kDiscoveryTimeout;
  while (received.empty() && std::chrono::steady_clock::now() < deadline) {
    reader.waitForMessages(std::chrono::milliseconds(50));
    reader.take(&received);
  }
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0].trajectory.payload, planOf(1).trajectory.payload);
  // The outsider's forgery goes nowhere and it hears nothing, even given the time it took.
  forger.write(planOf(3));
  std::this_thread::sleep_for(std::chrono::seconds(1));
  std::vector<TrajectoryPacket> heard;
  eavesdropper.take(&heard);
  for (const TrajectoryPacket& packet : heard) EXPECT_EQ(packet.origin_id, 3);  // the forger's
  // The outsiders meet each other (both unsecured), never the agents.
  EXPECT_EQ(eavesdropper.matchedWriterCount(), 1);
  EXPECT_EQ(forger.matchedReaderCount(), 1);
  std::vector<TrajectoryPacket> forged;
  reader.take(&forged);
  EXPECT_TRUE(forged.empty());
  EXPECT_EQ(writer.matchedReaderCount(), 1);  // agent 2 only
}

TEST(Keystore, ATopicInAPartitionRuleAndAnotherRuleIsRefused) {
  KeystoreIdentity identity{"driver_7", {"dnmpc/vehicle_measurement"}, {}, {}};
  identity.partition_rules.push_back({{"dnmpc/vehicle_measurement"}, {}, {"vehicle_7"}});
  KeystoreOptions options;
  options.quiet = true;
  const std::string directory = "/tmp/dnmpc_keystore_rule_" + std::to_string(::getpid());
  try {
    createKeystore(directory, {identity}, options);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("topic 'dnmpc/vehicle_measurement' is in a partition "
                                             "rule and in another rule"),
              std::string::npos)
        << error.what();
  }
  EXPECT_FALSE(fs::exists(directory));  // refused before anything was made
}

TEST(Keystore, APermissionNotGrantedIsRefused) {
  DdsParticipant follower(securedOptions("secure_follower", "agent_2"));
  EXPECT_THROW(DdsWriter<MissionMessage> mission(follower), DdsError);
  EXPECT_THROW(DdsWriter<ClockTick> ticks(follower), DdsError);
  EXPECT_NO_THROW(DdsReader<MissionMessage> mission(follower));
}

// dnmpc-keys export: one host's directory holds the CA certificates, the governance, its own
// identities whole and the other agents' certificates alone; never a CA key nor another
// identity's key or permissions. Agents started from two such directories still talk, and a
// program that is not the host's finds no identity there.
TEST(Keystore, AHostsDirectoryHoldsOnlyItsIdentitiesAndTheCaCertificates) {
  const std::string base = "/tmp/dnmpc_keystore_hosts_" + std::to_string(::getpid());
  fs::remove_all(base);
  const std::string host1 = base + "/host1";
  const std::string host2 = base + "/host2";
  exportHostKeystore(sharedKeystore(), host1, {"agent_1"});
  exportHostKeystore(sharedKeystore(), host2, {"agent_2", "driver_2"});
  std::set<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(host2)) {
    if (entry.is_regular_file()) files.insert(fs::relative(entry.path(), host2).string());
    const fs::perms perms = fs::status(entry.path()).permissions();
    EXPECT_EQ(perms & (fs::perms::group_all | fs::perms::others_all), fs::perms::none)
        << entry.path();
  }
  const std::set<std::string> expected = {
      "identity_ca.pem",          "permissions_ca.pem",     "governance.p7s",
      "agent_1/cert.pem",         "agent_2/cert.pem",       "agent_2/key.pem",
      "agent_2/permissions.p7s",  "agent_2/permissions.xml", "agent_3/cert.pem",
      "agent_4/cert.pem",         "agent_5/cert.pem",       "driver_2/cert.pem",
      "driver_2/key.pem",         "driver_2/permissions.p7s", "driver_2/permissions.xml"};
  EXPECT_EQ(files, expected);
  EXPECT_NO_THROW(keystoreFiles(host2, "driver_2"));
  EXPECT_THROW(keystoreFiles(host2, "agent_1"), std::invalid_argument);  // a certificate only
  EXPECT_THROW(keystoreFiles(host2, "recorder"), std::invalid_argument);
  {
    ParticipantOptions one = testParticipantOptions("host_agent_1");
    one.keystore = host1;
    one.identity = "agent_1";
    ParticipantOptions two = testParticipantOptions("host_agent_2");
    two.keystore = host2;
    two.identity = "agent_2";
    DdsParticipant agent1(one);
    DdsParticipant agent2(two);
    DdsWriter<TrajectoryPacket> writer(agent1);
    DdsReader<TrajectoryPacket> reader(agent2);
    ASSERT_EQ(writer.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
    ASSERT_TRUE(writer.write(planOf(1)));
    std::vector<TrajectoryPacket> received;
    const auto deadline = std::chrono::steady_clock::now() + kDiscoveryTimeout;
    while (received.empty() && std::chrono::steady_clock::now() < deadline) {
      reader.waitForMessages(std::chrono::milliseconds(50));
      reader.take(&received);
    }
    EXPECT_EQ(received.size(), 1u);
  }
  auto refusal = [&](const std::string& directory, const std::vector<std::string>& identities) {
    try {
      exportHostKeystore(sharedKeystore(), directory, identities);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(refusal(base + "/host9", {"agent_9"}).find("no identity 'agent_9'"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(base + "/host9/identity_ca.pem"));  // checked before anything is copied
  EXPECT_NE(refusal(host1, {"agent_3"}).find("exists and is not empty"), std::string::npos);
  EXPECT_NE(refusal(base + "/none", {}).find("at least one --identity"), std::string::npos);
  fs::remove_all(base);
}

// dnmpc-monitor's identity may read the step logs and the mission and write nothing: its
// permissions grant no topic to publish, so Fast DDS refuses it every writer, and a secured
// agent's step log reaches it.
TEST(Keystore, TheMonitorReadsStepLogsAndMayWriteNothing) {
  const std::vector<KeystoreIdentity> all = keystoreIdentities(paperWeak());
  const KeystoreIdentity& monitor = identityNamed(all, "monitor");
  EXPECT_TRUE(monitor.publish.empty());
  EXPECT_EQ(monitor.subscribe, (std::vector<std::string>{"dnmpc/agent_step_log", "dnmpc/mission"}));
  EXPECT_EQ(permissionsXml(monitor).find("<publish>"), std::string::npos);

  DdsParticipant watcher(securedOptions("secure_monitor", kMonitorIdentity));
  EXPECT_THROW(DdsWriter<AgentStepLog> logs(watcher), DdsError);
  EXPECT_THROW(DdsWriter<TrajectoryPacket> plans(watcher), DdsError);
  EXPECT_THROW(DdsWriter<ClockTick> ticks(watcher), DdsError);
  EXPECT_THROW(DdsWriter<MissionRequest> requests(watcher), DdsError);
  EXPECT_THROW(DdsReader<TrajectoryPacket> plans(watcher), DdsError);
  EXPECT_NO_THROW(DdsReader<MissionMessage> mission(watcher));

  DdsParticipant agent(securedOptions("secure_logging_agent", "agent_3"));
  DdsWriter<AgentStepLog> writer(agent);
  DdsReader<AgentStepLog> reader(watcher);
  ASSERT_EQ(writer.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
  AgentStepLog log;
  log.agent_id = 3;
  log.step = 7;
  ASSERT_TRUE(writer.write(log));
  std::vector<AgentStepLog> received;
  const auto deadline = std::chrono::steady_clock::now() + kDiscoveryTimeout;
  while (received.empty() && std::chrono::steady_clock::now() < deadline) {
    reader.waitForMessages(std::chrono::milliseconds(50));
    reader.take(&received);
  }
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0].agent_id, 3);
  EXPECT_EQ(received[0].step, 7u);
}

TEST(Keystore, ABrokenKeystoreNamesTheFileAtFault) {
  const std::string broken = "/tmp/dnmpc_keystore_broken_" + std::to_string(::getpid());
  fs::remove_all(broken);
  fs::copy(sharedKeystore(), broken, fs::copy_options::recursive);
  auto message = [&](const std::string& identity) {
    try {
      keystoreFiles(broken, identity);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("agent_9").find("no identity 'agent_9'"), std::string::npos);
  std::ofstream(broken + "/agent_2/key.pem") << "not a key\n";
  EXPECT_NE(message("agent_2").find(broken + "/agent_2/key.pem (private key)"),
            std::string::npos)
      << message("agent_2");
  fs::remove(broken + "/governance.p7s");
  EXPECT_NE(message("agent_1").find("governance.p7s (signed governance) does not exist"),
            std::string::npos)
      << message("agent_1");
  EXPECT_NE(message("x").find("no identity"), std::string::npos);
  ParticipantOptions options = testParticipantOptions("no_keystore");
  options.keystore = broken + "/missing";
  options.identity = "agent_1";
  EXPECT_THROW(DdsParticipant participant(options), std::invalid_argument);
  fs::remove_all(broken);
}

}  // namespace
}  // namespace dnmpc
