#include "tools/keys/keystore.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/dds/participant.h"
#include "common/dds/security.h"
#include "common/dds/topic_traits.h"

extern char** environ;

namespace dnmpc {
namespace {

constexpr const char* kSubjectSuffix = ",O=dnmpc,C=ZZ";  // RFC 2253 order: most specific first

std::string subjectOf(const std::string& identity) { return "CN=dnmpc " + identity + kSubjectSuffix; }
// The same subject for openssl's -subj, which lists the components the other way round.
std::string opensslSubject(const std::string& common_name) {
  return "/C=ZZ/O=dnmpc/CN=" + common_name;
}

template <typename Message>
std::string topic() {
  return TopicTraits<Message>::kTopicName;
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("dnmpc-keys: cannot write " + path);
}

// Runs openssl with `args` (no shell); its output goes to log_path, shown when it fails.
void runOpenssl(const KeystoreOptions& options, const std::vector<std::string>& args,
                const std::string& log_path) {
  std::vector<std::string> argv_text = {options.openssl};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& arg : argv_text) argv.push_back(arg.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int spawned = posix_spawnp(&pid, options.openssl.c_str(), &actions, nullptr, argv.data(),
                                   environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    throw std::runtime_error("dnmpc-keys: cannot run '" + options.openssl +
                             "' (install the openssl package): " + std::strerror(spawned));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream log(log_path);
    std::ostringstream text;
    text << log.rdbuf();
    std::string command;
    for (const std::string& arg : argv_text) command += (command.empty() ? "" : " ") + arg;
    throw std::runtime_error("dnmpc-keys: '" + command + "' failed:\n" + text.str());
  }
}

std::string topicList(const std::vector<std::string>& topics) {
  std::string xml;
  for (const std::string& name : topics) xml += "              <topic>" + name + "</topic>\n";
  return xml;
}

std::string partitionList(const std::vector<std::string>& partitions) {
  std::string xml;
  for (const std::string& name : partitions) xml += "<partition>" + name + "</partition>";
  return xml;
}

// One <allow_rule>: publish and subscribe lists in these partitions.
std::string allowRule(const std::vector<std::string>& publish,
                      const std::vector<std::string>& subscribe,
                      const std::vector<std::string>& partitions) {
  std::string xml = R"(      <allow_rule>
        <domains>
          <id_range><min>0</min><max>232</max></id_range>
        </domains>
)";
  if (!publish.empty()) {
    xml += "        <publish>\n          <topics>\n" + topicList(publish) +
           "          </topics>\n          <partitions>" + partitionList(partitions) +
           "</partitions>\n        </publish>\n";
  }
  if (!subscribe.empty()) {
    xml += "        <subscribe>\n          <topics>\n" + topicList(subscribe) +
           "          </topics>\n          <partitions>" + partitionList(partitions) +
           "</partitions>\n        </subscribe>\n";
  }
  return xml + "      </allow_rule>\n";
}

// Throws std::invalid_argument when a topic of a partition rule is named anywhere else.
void checkPartitionRules(const KeystoreIdentity& identity) {
  std::set<std::string> elsewhere(identity.publish.begin(), identity.publish.end());
  elsewhere.insert(identity.subscribe.begin(), identity.subscribe.end());
  for (const KeystorePartitionRule& rule : identity.partition_rules) {
    if (rule.partitions.empty()) {
      throw std::invalid_argument("dnmpc-keys: identity '" + identity.name +
                                  "' has a partition rule without partitions");
    }
    std::set<std::string> own(rule.publish.begin(), rule.publish.end());
    own.insert(rule.subscribe.begin(), rule.subscribe.end());
    for (const std::string& topic_name : own) {
      if (!elsewhere.insert(topic_name).second) {
        throw std::invalid_argument("dnmpc-keys: identity '" + identity.name + "': topic '" +
                                    topic_name +
                                    "' is in a partition rule and in another rule; Fast DDS "
                                    "would check it against the first only");
      }
    }
  }
}

}  // namespace

std::vector<std::string> vehiclePartitionPatterns(int vehicle_id) {
  return {vehiclePartition("", vehicle_id), vehiclePartition("*", vehicle_id)};
}

std::vector<KeystoreIdentity> keystoreIdentities(const ScenarioSettings& scenario) {
  const std::string plans = topic<TrajectoryPacket>();
  const std::string states = topic<VehicleStateSample>();
  const std::string logs = topic<AgentStepLog>();
  const std::string done = topic<StepDone>();
  const std::string ticks = topic<ClockTick>();
  const std::string mission = topic<MissionMessage>();
  const std::string request = topic<MissionRequest>();
  const std::string start = topic<RunStart>();
  const std::string resume = topic<ResumePoint>();
  const std::string measurements = topic<VehicleMeasurement>();
  const std::string commands = topic<VehicleCommand>();
  bool has_leader = false;
  int lowest_id = 0;
  for (const AgentSettings& agent : scenario.agents) {
    has_leader = has_leader || agent.role == AgentRole::kLeader;
    lowest_id = lowest_id == 0 ? agent.id : std::min(lowest_id, agent.id);
  }
  std::vector<KeystoreIdentity> identities;
  for (const AgentSettings& agent : scenario.agents) {
    KeystoreIdentity identity;
    identity.name = agentIdentity(agent.id);
    identity.publish = {plans, states, logs, done};
    identity.subscribe = {plans, states, ticks, resume};
    identity.partition_rules = {{{commands}, {measurements}, vehiclePartitionPatterns(agent.id)}};
    const bool leader = agent.role == AgentRole::kLeader;
    if (has_leader && leader) {
      identity.publish.insert(identity.publish.end(), {mission, start});
      identity.subscribe.push_back(request);
    } else if (has_leader) {
      identity.subscribe.insert(identity.subscribe.end(), {mission, start});
    } else if (agent.id == lowest_id) {
      identity.publish.push_back(start);
    } else {
      identity.subscribe.push_back(start);
    }
    identities.push_back(std::move(identity));
  }
  identities.push_back({kRecorderIdentity, {ticks, resume}, {logs, done, start, mission}, {}});
  identities.push_back({kOperatorIdentity, {request}, {mission, logs}, {}});
  identities.push_back({kSimulatorIdentity, {measurements}, {commands, ticks, start}, {}});
  for (const AgentSettings& agent : scenario.agents) {
    identities.push_back({driverIdentity(agent.id),
                          {},
                          {ticks, start},
                          {{{measurements}, {commands}, vehiclePartitionPatterns(agent.id)}}});
  }
  identities.push_back({kMonitorIdentity, {}, {logs, mission}, {}});
  return identities;
}

std::string governanceXml() {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- dnmpc-keys: every domain; only authenticated participants; discovery, liveliness, the
     RTPS messages and every topic's metadata and data encrypted; reading and writing any topic
     needs a permission. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string permissionsXml(const KeystoreIdentity& identity) {
  std::string xml = R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- dnmpc-keys: what )" + identity.name +
                    R"( may publish and subscribe in any domain: the first rule's topics in any
     partition, each further rule's only in its partitions; nothing else. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")" + identity.name +
                    R"(">
      <subject_name>)" + subjectOf(identity.name) +
                    R"(</subject_name>
      <validity>
        <not_before>2020-01-01T00:00:00</not_before>
        <not_after>2100-01-01T00:00:00</not_after>
      </validity>
)";
  if (!identity.publish.empty() || !identity.subscribe.empty()) {
    xml += allowRule(identity.publish, identity.subscribe, {"*"});
  }
  for (const KeystorePartitionRule& rule : identity.partition_rules) {
    xml += allowRule(rule.publish, rule.subscribe, rule.partitions);
  }
  xml += R"(      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
  return xml;
}

void createKeystore(const std::string& directory, const std::vector<KeystoreIdentity>& identities,
                    const KeystoreOptions& options) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::exists(directory, error) && !fs::is_empty(directory, error)) {
    throw std::invalid_argument("dnmpc-keys: " + directory +
                                " exists and is not empty; a keystore is never overwritten "
                                "(remove it, or choose another directory)");
  }
  std::set<std::string> names;
  for (const KeystoreIdentity& identity : identities) {
    if (identity.name.empty() || identity.name.find_first_of("/ ,=") != std::string::npos ||
        !names.insert(identity.name).second) {
      throw std::invalid_argument("dnmpc-keys: identity name '" + identity.name +
                                  "' is empty, repeated or contains '/', ' ', ',' or '='");
    }
    checkPartitionRules(identity);
  }
  const mode_t previous_umask = umask(077);  // keys 0600, directories 0700
  struct RestoreUmask {
    mode_t mask;
    ~RestoreUmask() { umask(mask); }
  } restore{previous_umask};
  fs::create_directories(directory + "/private");
  const std::string log = directory + "/private/openssl.log";
  const std::string days = std::to_string(options.validity_days);
  auto progress = [&](const std::string& what) {
    if (!options.quiet) std::fprintf(stderr, "dnmpc-keys: %s\n", what.c_str());
  };
  auto newKey = [&](const std::string& path) {
    runOpenssl(options,
               {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", path},
               log);
  };
  // The two CAs: self-signed, keys kept under private/.
  for (const std::string ca : {"identity_ca", "permissions_ca"}) {
    progress("making " + ca);
    const std::string key = directory + "/private/" + ca + "_key.pem";
    newKey(key);
    runOpenssl(options,
               {"req", "-x509", "-new", "-key", key, "-out", directory + "/" + ca + ".pem", "-days",
                days, "-sha256", "-subj", opensslSubject("dnmpc " + ca)},
               log);
  }
  auto sign = [&](const std::string& in, const std::string& out) {
    runOpenssl(options,
               {"smime", "-sign", "-text", "-in", in, "-out", out, "-signer",
                directory + "/permissions_ca.pem", "-inkey",
                directory + "/private/permissions_ca_key.pem"},
               log);
  };
  writeText(directory + "/governance.xml", governanceXml());
  sign(directory + "/governance.xml", directory + "/governance.p7s");
  for (const KeystoreIdentity& identity : identities) {
    progress("making identity " + identity.name);
    const std::string own = directory + "/" + identity.name;
    fs::create_directories(own);
    newKey(own + "/key.pem");
    runOpenssl(options,
               {"req", "-new", "-key", own + "/key.pem", "-out", own + "/cert.csr", "-subj",
                opensslSubject("dnmpc " + identity.name)},
               log);
    runOpenssl(options,
               {"x509", "-req", "-in", own + "/cert.csr", "-CA", directory + "/identity_ca.pem",
                "-CAkey", directory + "/private/identity_ca_key.pem", "-CAcreateserial", "-CAserial",
                directory + "/private/identity_ca.srl", "-out", own + "/cert.pem", "-days", days,
                "-sha256"},
               log);
    fs::remove(own + "/cert.csr");
    writeText(own + "/permissions.xml", permissionsXml(identity));
    sign(own + "/permissions.xml", own + "/permissions.p7s");
  }
  // Readable by the owner only, whatever the umask was when a file was made.
  for (const auto& entry : fs::recursive_directory_iterator(directory)) {
    const bool is_directory = entry.is_directory();
    fs::permissions(entry.path(), is_directory ? fs::perms::owner_all
                                               : fs::perms::owner_read | fs::perms::owner_write);
  }
  progress("keystore ready in " + directory + " (" + std::to_string(identities.size()) +
           " identities)");
}

void exportHostKeystore(const std::string& keystore, const std::string& directory,
                        const std::vector<std::string>& identities) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (identities.empty()) {
    throw std::invalid_argument("dnmpc-keys: export needs at least one --identity");
  }
  if (fs::exists(directory, error) && !fs::is_empty(directory, error)) {
    throw std::invalid_argument("dnmpc-keys: " + directory +
                                " exists and is not empty; a host's keystore is written into a "
                                "new or empty directory only");
  }
  if (fs::weakly_canonical(directory, error) == fs::weakly_canonical(keystore, error)) {
    throw std::invalid_argument("dnmpc-keys: the host's directory is the keystore itself");
  }
  // Every file checked before anything is written (keystoreFiles names what is wrong).
  for (const std::string& identity : identities) keystoreFiles(keystore, identity);
  std::vector<std::string> agent_certificates;
  const bool has_agent = std::any_of(identities.begin(), identities.end(), [](const std::string& name) {
    return name.rfind("agent_", 0) == 0;
  });
  if (has_agent) {
    for (const auto& entry : fs::directory_iterator(keystore)) {
      const std::string name = entry.path().filename().string();
      if (entry.is_directory() && name.rfind("agent_", 0) == 0 &&
          fs::is_regular_file(entry.path() / "cert.pem")) {
        agent_certificates.push_back(name);
      }
    }
    std::sort(agent_certificates.begin(), agent_certificates.end());
  }
  const mode_t previous_umask = umask(077);
  struct RestoreUmask {
    mode_t mask;
    ~RestoreUmask() { umask(mask); }
  } restore{previous_umask};
  fs::create_directories(directory);
  auto copy = [&](const std::string& relative) {
    const fs::path to = fs::path(directory) / relative;
    fs::create_directories(to.parent_path());
    fs::copy_file(fs::path(keystore) / relative, to, fs::copy_options::overwrite_existing, error);
    if (error) {
      throw std::runtime_error("dnmpc-keys: cannot copy " + keystore + "/" + relative + " to " +
                               to.string() + ": " + error.message());
    }
  };
  for (const char* file : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"}) copy(file);
  for (const std::string& agent : agent_certificates) copy(agent + "/cert.pem");
  for (const std::string& identity : identities) {
    for (const char* file : {"cert.pem", "key.pem", "permissions.p7s", "permissions.xml"}) {
      if (fs::exists(fs::path(keystore) / identity / file)) copy(identity + "/" + file);
    }
  }
  for (const auto& entry : fs::recursive_directory_iterator(directory)) {
    fs::permissions(entry.path(), entry.is_directory()
                                      ? fs::perms::owner_all
                                      : fs::perms::owner_read | fs::perms::owner_write);
  }
  fs::permissions(directory, fs::perms::owner_all);
}

}  // namespace dnmpc
