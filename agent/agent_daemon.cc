#include "agent/agent_daemon.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "agent/agent_core.h"
#include "agent/agent_stepper.h"
#include "agent/daemon_protocol.h"
#include "agent/delay_inbox.h"
#include "agent/delay_model.h"
#include "agent/openssl_plan_signature.h"
#include "common/core/cpu_time.h"
#include "common/dds/dds_trajectory_bus.h"
#include "common/dds/endpoints.h"
#include "common/dds/participant.h"
#include "common/dds/security.h"
#include "common/dds/topic_qos.h"
#include "common/ipopt/ipopt_solver.h"
#include "common/rundir/run_writer.h"
#include "common/settings/scenario_graph.h"

namespace dnmpc {
namespace {

using SteadyClock = std::chrono::steady_clock;
// Waits are cut into slices this long so that a stop request is seen promptly.
constexpr std::chrono::milliseconds kPollSlice{100};
constexpr std::chrono::seconds kWaitingMessagePeriod{5};
constexpr std::chrono::seconds kFinalAcknowledgmentTimeout{5};
// Real time: the clock skew between hosts tolerated when a start's choice is compared with a
// process's creation.
constexpr std::int64_t kClockSkew_ns = 1'000'000'000;
// Lockstep: how long one wait for the previous step's samples lasts before it looks again.
constexpr std::chrono::microseconds kArrivalSlice{500};
// Latency compensation: the weight of the newest step's delay in the expected delay.
constexpr double kDelayAveraging = 0.1;
// Copies of one origin a step writes without waiting for acknowledgements (topic_qos.h).
constexpr int kCopiesPerOriginWithoutWait = kTrajectoryWriterDepthPerOrigin / 2;

double secondsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

std::string joined(const std::vector<std::string>& names) {
  std::string result;
  for (const std::string& name : names) result += (result.empty() ? "" : ", ") + name;
  return result;
}

// "2.5" rather than std::to_string's "2.500000".
std::string secondsText(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", seconds);
  return text;
}

IpoptSettings solverSettings(const ScenarioSettings& scenario, const DaemonOptions& options) {
  IpoptSettings settings;
  settings.extra_options = options.ipopt_options;
  if (options.max_solve_time_s >= 0.0) {
    settings.max_cpu_time_s = options.max_solve_time_s;
  } else if (options.mode == DaemonMode::kRealTime) {
    settings.max_cpu_time_s = 0.5 * scenario.horizon.sample_time_s;
  }
  return settings;
}

// Thrown inside the daemon when a stop was requested during a wait: run() returns 0.
struct Interrupted {};

class Daemon {
 public:
  Daemon(const ScenarioSettings& scenario, const DaemonOptions& options,
         const std::atomic<bool>& stop_requested)
      : scenario_(scenario),
        options_(options),
        stop_requested_(stop_requested),
        created_(SteadyClock::now()),
        created_unix_ns_(unixNow_ns()),
        sample_time_ns_(sampleTimeNs(scenario)),
        sensing_(AgentCore::sensingEnabled(scenario)),
        delays_(scenario.delay),
        core_(scenario, options.agent_id, makeIpoptSolver(solverSettings(scenario, options))),
        inbox_(options.agent_id, delays_),
        watch_(core_.inNeighbours(), scenario.delay.loss_threshold_s),
        control_(&core_, &inbox_, scenario, options.agent_id, options.external_vehicle),
        participant_(participantOptions(options)),
        bus_(participant_, options.agent_id,
             std::vector<std::int32_t>(core_.inNeighbours().begin(), core_.inNeighbours().end()),
             planDelivery(options)),
        log_writer_(participant_, options.mode == DaemonMode::kRealTime
                                      ? realTimeStepLogWriterQos()
                                      : TopicTraits<AgentStepLog>::writerQos()) {
    joined_ = SteadyClock::now();
    for (const AgentSettings& agent : scenario.agents) ids_.push_back(agent.id);
    if (!options.keystore.empty()) {
      // Own plans signed with the own key, every origin's verified (agent/plan_signature.h).
      core_.setPlanSignatures(makeKeystoreSigner(options.keystore, options.agent_id),
                              makeKeystoreVerifier(options.keystore, ids_));
    }
    is_leader_ = core_.settings().role == AgentRole::kLeader;
    has_mission_ = leaderId(scenario) >= 0;
    if (has_mission_) mission_ = missionFromScenario(scenario);
    if (has_mission_ && is_leader_) {
      mission_writer_ = std::make_unique<DdsWriter<MissionMessage>>(participant_);
      // Transient local: followers that join later still get it.
      mission_writer_->write(mission_);
      request_reader_ = std::make_unique<DdsReader<MissionRequest>>(participant_);
    } else if (has_mission_) {
      mission_reader_ = std::make_unique<DdsReader<MissionMessage>>(participant_);
    }
    if (sensing_) {
      // Every agent senses every other one (the core keeps those within the sensing radius).
      state_writer_ = std::make_unique<DdsWriter<VehicleStateSample>>(participant_);
      state_reader_ = std::make_unique<DdsReader<VehicleStateSample>>(participant_);
    }
    if (options.mode == DaemonMode::kLockstep) {
      tick_reader_ = std::make_unique<DdsReader<ClockTick>>(participant_);
      done_writer_ = std::make_unique<DdsWriter<StepDone>>(participant_);
    } else if (options.start_at_unix_ns == 0) {
      if (is_leader_ || !has_mission_) {
        // Without a leader the lowest id chooses the start.
        if (is_leader_ || options.agent_id == *std::min_element(ids_.begin(), ids_.end())) {
          start_writer_ = std::make_unique<DdsWriter<RunStart>>(participant_);
        }
      }
      if (!start_writer_) start_reader_ = std::make_unique<DdsReader<RunStart>>(participant_);
    }
    if (options.rejoin) resume_reader_ = std::make_unique<DdsReader<ResumePoint>>(participant_);
    if (options.external_vehicle) {
      // In the vehicle's own partition: its driver and nobody else's (driver_<id> may only
      // write measurements there, participant.h: vehiclePartition).
      const std::vector<std::string> vehicle = {
          vehiclePartition(options.partition, options.agent_id)};
      measurement_reader_ = std::make_unique<DdsReader<VehicleMeasurement>>(
          participant_, TopicTraits<VehicleMeasurement>::readerQos(), std::nullopt,
          participant_.subscriberIn(vehicle));
      command_writer_ = std::make_unique<DdsWriter<VehicleCommand>>(
          participant_, TopicTraits<VehicleCommand>::writerQos(), participant_.publisherIn(vehicle));
    }
  }

  int run() {
    try {
      waitForPeers();
      checkMission();
      if (options_.mode == DaemonMode::kLockstep) {
        runLockstep();
      } else {
        runRealTime();
      }
    } catch (const Interrupted&) {
      info("stopped by a signal");
    }
    return 0;
  }

 private:
  static ParticipantOptions participantOptions(const DaemonOptions& options) {
    ParticipantOptions participant = participantOptionsFromEnvironment(
        options.domain_id, agentParticipantName(options.agent_id, options.partition));
    participant.partition = options.partition;
    participant.keystore = options.keystore;
    participant.insecure = options.insecure;
    participant.identity = agentIdentity(options.agent_id);
    return participant;
  }

  void say(DaemonLogLevel level, const char* format, va_list arguments) const {
    if (static_cast<int>(options_.log_level) < static_cast<int>(level)) return;
    char line[1024];
    std::vsnprintf(line, sizeof line, format, arguments);
    std::fprintf(stderr, "dnmpc-agent %d: %s\n", options_.agent_id, line);
  }
  [[gnu::format(printf, 2, 3)]] void info(const char* format, ...) const {
    va_list arguments;
    va_start(arguments, format);
    say(DaemonLogLevel::kInfo, format, arguments);
    va_end(arguments);
  }
  [[gnu::format(printf, 2, 3)]] void debug(const char* format, ...) const {
    va_list arguments;
    va_start(arguments, format);
    say(DaemonLogLevel::kDebug, format, arguments);
    va_end(arguments);
  }
  // Warnings are printed unless quiet.
  [[gnu::format(printf, 2, 3)]] void warn(const char* format, ...) const {
    va_list arguments;
    va_start(arguments, format);
    say(DaemonLogLevel::kInfo, format, arguments);
    va_end(arguments);
  }

  void checkStop() const {
    if (stop_requested_.load()) throw Interrupted{};
  }

  SteadyClock::time_point discoveryDeadline() const {
    return created_ + std::chrono::duration_cast<SteadyClock::duration>(
                          std::chrono::duration<double>(options_.discovery_timeout_s));
  }

  // Waits, in slices, until `ready` holds; throws DaemonError(3) with what() of `missing` at
  // the discovery deadline.
  template <typename Ready, typename Missing>
  void waitUntil(Ready ready, Missing missing) {
    auto last_message = SteadyClock::now();
    while (!ready()) {
      checkStop();
      if (SteadyClock::now() > discoveryDeadline()) {
        throw DaemonError(3, "agent " + std::to_string(options_.agent_id) + ": after " +
                                 secondsText(options_.discovery_timeout_s) + " s " + missing() +
                                 " (same --domain and --partition?)");
      }
      if (SteadyClock::now() - last_message > kWaitingMessagePeriod) {
        info("still waiting: %s", missing().c_str());
        last_message = SteadyClock::now();
      }
    }
  }

  // Every peer's participant is discovered and every endpoint this agent writes to or reads
  // from is matched, so that nothing sent from step 0 on is lost (VOLATILE topics).
  // A second daemon with this id would double every packet and step report, but a name is not
  // proof of anything: a stranger taking it must not keep the real agent from starting. So a
  // namesake is reported, once, whenever it is discovered (while waiting for the peers or at
  // any step: discovery may find it after every peer), and the agent goes on (with --keystore,
  // strangers are not discovered at all).
  void reportANamesake() {
    if (namesake_reported_ || !participant_.namesakeDiscovered()) return;
    namesake_reported_ = true;
    const std::string own_name = agentParticipantName(options_.agent_id, options_.partition);
    std::string guid_prefix = "unknown: it has left";
    for (const DiscoveredParticipant& peer : participant_.discoveredParticipants()) {
      if (peer.name == own_name) guid_prefix = peer.guid_prefix;
    }
    warn(
        "another participant is named %s in this domain and partition (guid prefix %s): a "
        "second copy of this agent (start each id once: the recorder would count duplicate "
        "records) or a stranger using the name; going on",
        own_name.c_str(), guid_prefix.c_str());
  }

  void waitForPeers() {
    std::vector<std::string> names;
    for (int id : ids_) {
      if (id != options_.agent_id) names.push_back(agentParticipantName(id, options_.partition));
    }
    const bool lockstep = options_.mode == DaemonMode::kLockstep;
    const bool recorder = lockstep || options_.wait_for_recorder;
    if (recorder) names.push_back(recorderParticipantName(options_.partition));
    std::vector<std::string> missing_names = names;
    waitUntil(
        [&] {
          missing_names = participant_.waitForParticipants(names, kPollSlice);
          reportANamesake();
          return missing_names.empty();
        },
        [&] { return "participants not discovered: " + joined(missing_names); });
    const int readers = trajectoryReaderCount(scenario_, options_.agent_id);
    const int writers = static_cast<int>(ids_.size());
    const int plan_writers = static_cast<int>(core_.inNeighbours().size());
    const bool listens = !core_.inNeighbours().empty();
    waitUntil(
        [&] {
          reportANamesake();
          bool matched = bus_.waitForMatchedReaders(readers, kPollSlice) >= readers;
          if (listens)
            matched =
                matched && bus_.waitForMatchedWriters(plan_writers, kPollSlice) >= plan_writers;
          if (lockstep) {
            matched = matched && done_writer_->waitForMatchedReaders(1, kPollSlice) >= 1 &&
                      tick_reader_->waitForMatchedWriters(1, kPollSlice) >= 1;
          }
          if (recorder) matched = matched && log_writer_.waitForMatchedReaders(1, kPollSlice) >= 1;
          if (measurement_reader_) {
            matched = matched && measurement_reader_->waitForMatchedWriters(1, kPollSlice) >= 1 &&
                      command_writer_->waitForMatchedReaders(1, kPollSlice) >= 1;
          }
          if (sensing_) {
            // Every agent (this one included) writes and reads vehicle states.
            matched = matched &&
                      state_writer_->waitForMatchedReaders(writers, kPollSlice) >= writers &&
                      state_reader_->waitForMatchedWriters(writers, kPollSlice) >= writers;
          }
          return matched;
        },
        [&] {
          std::string what = "trajectory endpoints matched: " +
                             std::to_string(bus_.waitForMatchedReaders(readers, {})) + " of " +
                             std::to_string(readers) + " readers";
          if (listens) {
            what += ", " + std::to_string(bus_.waitForMatchedWriters(plan_writers, {})) +
                    " of " + std::to_string(plan_writers) + " writers";
          }
          if (sensing_) {
            what += "; vehicle state endpoints matched: " +
                    std::to_string(state_writer_->waitForMatchedReaders(writers, {})) + " of " +
                    std::to_string(writers) + " readers, " +
                    std::to_string(state_reader_->waitForMatchedWriters(writers, {})) + " of " +
                    std::to_string(writers) + " writers";
          }
          if (recorder) what += "; the recorder's or clock's endpoints may be unmatched";
          if (measurement_reader_ &&
              (measurement_reader_->waitForMatchedWriters(1, {}) < 1 ||
               command_writer_->waitForMatchedReaders(1, {}) < 1)) {
            what += "; no vehicle on dnmpc/vehicle_measurement and dnmpc/vehicle_command "
                    "(--external-vehicle: start dnmpc-sim, or the vehicle's driver)";
          }
          return what;
        });
    info("discovered %zu peers and matched %.0f ms after joining the domain (%.0f ms after start)",
         names.size(), secondsSince(joined_) * 1e3, secondsSince(created_) * 1e3);
  }

  void checkMission() {
    if (!mission_reader_) return;
    std::vector<MissionMessage> received;
    waitUntil(
        [&] {
          if (mission_reader_->waitForMessages(kPollSlice)) mission_reader_->take(&received);
          return !received.empty();
        },
        [] { return std::string("no mission from the leader"); });
    if (received.back().mission_id > 0) {
      // The fleet changed its mission before this process started (a restart): take it up.
      adoptMission(received.back());
      return;
    }
    const std::string mismatch = missionMismatch(missionFromScenario(scenario_), received.back());
    if (!mismatch.empty()) {
      throw DaemonError(2, "agent " + std::to_string(options_.agent_id) +
                               ": the leader's mission differs from scenario '" + scenario_.name +
                               "': " + mismatch +
                               "; start every agent with the same scenario file");
    }
    debug("mission from leader %d matches the scenario", received.back().leader_id);
  }

  // A live mission change: the leader takes up an operator's request (dnmpc-mission) that
  // passes missionChangeProblem, from its current position, and publishes it; a follower takes
  // up the leader's newer mission. Before the step's solve, so it acts at once.
  void updateMission(std::int64_t now_ns) {
    if (request_reader_) {
      requests_.clear();
      request_reader_->take(&requests_);
      for (const MissionRequest& request : requests_) {
        MissionMessage change = request.mission;
        const std::string problem = missionChangeProblem(mission_, change);
        if (!problem.empty()) {
          warn("mission request %llu refused: %s",
               static_cast<unsigned long long>(change.mission_id), problem.c_str());
          continue;
        }
        // The new path starts where the leader is (unless its first waypoint is there).
        const Vector2 here(control_.state()(kX), control_.state()(kY));
        if ((change.waypoints_m.front() - here).norm() > 1.0) {
          change.waypoints_m.insert(change.waypoints_m.begin(), here);
        }
        change.effective_ns = now_ns;
        try {
          core_.changeMission(change.waypoints_m, offsetsById(change),
                              static_cast<double>(now_ns) * 1e-9);
        } catch (const std::invalid_argument& error) {
          warn("mission request %llu refused: %s",
               static_cast<unsigned long long>(change.mission_id), error.what());
          continue;
        }
        mission_ = change;
        mission_writer_->write(mission_);
        info("mission %llu taken up at t = %.1f s: %zu waypoints from x = %.1f m, y = %.1f m",
             static_cast<unsigned long long>(mission_.mission_id),
             static_cast<double>(now_ns) * 1e-9, mission_.waypoints_m.size(), here(0), here(1));
      }
    } else if (mission_reader_) {
      missions_received_.clear();
      mission_reader_->take(&missions_received_);
      for (const MissionMessage& mission : missions_received_) {
        if (mission.mission_id > mission_.mission_id) adoptMission(mission);
      }
    }
  }

  // A follower takes up the leader's mission (checked as the leader checked it).
  void adoptMission(const MissionMessage& mission) {
    const std::string problem = missionChangeProblem(mission_, mission);
    if (!problem.empty()) {
      warn("the leader's mission %llu ignored: %s",
           static_cast<unsigned long long>(mission.mission_id), problem.c_str());
      return;
    }
    try {
      core_.changeMission(mission.waypoints_m, offsetsById(mission),
                          static_cast<double>(mission.effective_ns) * 1e-9);
    } catch (const std::invalid_argument& error) {
      warn("the leader's mission %llu ignored: %s",
           static_cast<unsigned long long>(mission.mission_id), error.what());
      return;
    }
    mission_ = mission;
    info("mission %llu from the leader, in force since t = %.1f s",
         static_cast<unsigned long long>(mission.mission_id),
         static_cast<double>(mission.effective_ns) * 1e-9);
  }

  // Takes what the bus received into the inbox. Lockstep keeps back packets sent at now_ns or
  // later (a faster agent's next step) and orders the rest as the in-memory bus would.
  void takeIn(std::int64_t now_ns, bool lockstep, std::vector<PacketEvent>* drops) {
    bus_.receive(&staged_);
    arriving_.clear();
    if (lockstep) {
      const auto later = std::stable_partition(
          staged_.begin(), staged_.end(),
          [&](const TrajectoryPacket& packet) { return packet.sent_ns < now_ns; });
      arriving_.assign(std::make_move_iterator(staged_.begin()), std::make_move_iterator(later));
      staged_.erase(staged_.begin(), later);
      // What stays staged for a later step must be genuine: a packet from the far future would
      // be kept for ever. The inbox drops and logs it now.
      const auto bad = std::stable_partition(
          staged_.begin(), staged_.end(),
          [&](const TrajectoryPacket& packet) { return inbox_.stampProblem(packet, now_ns) == nullptr; });
      for (auto it = bad; it != staged_.end(); ++it) inbox_.accept(*it, now_ns);
      staged_.erase(bad, staged_.end());
      sortAsInMemoryBus(ids_, &arriving_);
    } else {
      arriving_.swap(staged_);
      staged_.clear();
    }
    for (const TrajectoryPacket& packet : arriving_) inbox_.accept(packet, now_ns);
    inbox_.takeDropEvents(drops);
  }

  // Hands every vehicle state received so far (with those awaitPreviousStep took) to the
  // core, which drops and counts bad ones.
  void senseArrivedStates(std::int64_t now_ns) {
    takeStates(now_ns);
    for (const VehicleStateSample& sample : sensed_) {
      if (sample.agent_id != options_.agent_id) ++states_from_others_;
    }
    core_.sense(sensed_, now_ns);
    sensed_.clear();
  }

  // Takes the vehicle states received into sensed_ and notes, per agent, the newest stamp not
  // after now_ns: the core consumes the samples each step, but a faster agent's state of this
  // step, taken now, is what awaitPreviousStep waits for at the next tick.
  void takeStates(std::int64_t now_ns) {
    const std::size_t first = sensed_.size();
    state_reader_->take(&sensed_);
    for (std::size_t i = first; i < sensed_.size(); ++i) {
      const VehicleStateSample& sample = sensed_[i];
      if (sample.stamp_ns > now_ns) continue;  // not a step of this run yet: never waited for
      auto [newest, inserted] = newest_state_ns_.emplace(sample.agent_id, sample.stamp_ns);
      if (!inserted) newest->second = std::max(newest->second, sample.stamp_ns);
    }
  }

  // Lockstep, at tick n > 0 (the stop tick included): waits until what the tick says the agents
  // wrote in step n - 1 has arrived: each in-neighbour's packets sent at (n - 1) T and, when
  // sensing, every other agent's state stamped (n - 1) T. Only those: no writer waits for
  // acknowledgements, so a matched reader that never acknowledges (a stranger's) delays no
  // one, and an agent the clock gave up on is not waited for. What has not arrived within the
  // delivery timeout is counted, named in a warning, and the step goes on without it.
  void awaitPreviousStep(const ClockTick& tick, std::int64_t now_ns) {
    if (tick.step == 0) return;
    const std::int64_t previous_ns = now_ns - sample_time_ns_;
    const std::vector<int>& in_neighbours = core_.inNeighbours();
    expected_.clear();
    for (const StepWrites& writes : tick.previous_step) {
      if (writes.agent_id == options_.agent_id) continue;
      const bool hears = std::find(in_neighbours.begin(), in_neighbours.end(), writes.agent_id) !=
                         in_neighbours.end();
      StepWrites expected{writes.agent_id, hears ? writes.packets : 0u,
                          sensing_ ? writes.states : 0u};
      if (expected.packets > 0 || expected.states > 0) expected_.push_back(expected);
    }
    const auto start = SteadyClock::now();
    const auto deadline =
        start + std::chrono::duration_cast<SteadyClock::duration>(
                    std::chrono::duration<double>(options_.delivery_timeout_s));
    while (true) {
      bus_.receive(&staged_);
      if (sensing_) takeStates(now_ns);
      const Shortfall missing = shortfall(previous_ns, nullptr);
      if (!missing.packets && !missing.states) break;
      if (SteadyClock::now() >= deadline) {
        std::string what;
        shortfall(previous_ns, &what);
        ++delivery_timeouts_;
        warn("step %llu: not arrived within %.1f s from step %llu: %s (a writer gone?)",
             static_cast<unsigned long long>(tick.step), options_.delivery_timeout_s,
             static_cast<unsigned long long>(tick.step - 1), what.c_str());
        break;
      }
      checkStop();
      if (missing.packets) {
        bus_.waitForPackets(kArrivalSlice);
      } else {
        state_reader_->waitForMessages(kArrivalSlice);
      }
    }
    debug("step %llu: what step %llu wrote arrived after %.2f ms",
          static_cast<unsigned long long>(tick.step), static_cast<unsigned long long>(tick.step - 1),
          secondsSince(start) * 1e3);
  }

  // Whether packets or states that awaitPreviousStep expects from the step at previous_ns are
  // not staged yet; with `what`, also which ("packets of agent 2: 1 of 2; ...", packets first).
  struct Shortfall {
    bool packets = false;
    bool states = false;
  };
  Shortfall shortfall(std::int64_t previous_ns, std::string* what) const {
    Shortfall missing;
    std::string packets;
    std::string states;
    for (const StepWrites& expected : expected_) {
      const auto got_packets = static_cast<std::uint32_t>(
          std::count_if(staged_.begin(), staged_.end(), [&](const TrajectoryPacket& packet) {
            return packet.sender_id == expected.agent_id && packet.sent_ns == previous_ns;
          }));
      const auto newest = newest_state_ns_.find(expected.agent_id);
      const std::uint32_t got_states =
          newest != newest_state_ns_.end() && newest->second >= previous_ns ? expected.states : 0u;
      missing.packets = missing.packets || got_packets < expected.packets;
      missing.states = missing.states || got_states < expected.states;
      if (what == nullptr) continue;
      if (got_packets < expected.packets) {
        packets += (packets.empty() ? "packets of agent " : ", agent ") +
                   std::to_string(expected.agent_id) + ": " + std::to_string(got_packets) +
                   " of " + std::to_string(expected.packets);
      }
      if (got_states < expected.states) {
        states += (states.empty() ? "vehicle state of agent " : ", ") +
                  std::to_string(expected.agent_id);
      }
    }
    if (what != nullptr) {
      *what = packets.empty() || states.empty() ? packets + states : packets + "; " + states;
    }
    return missing;
  }

  // One control step at simulated time now_ns: sense, release, receive, step, publish. Fills
  // log.
  // wait_for_copies_s bounds the wait for acknowledgements before a third copy of one origin.
  void controlStep(std::uint64_t n, std::int64_t now_ns, double wait_for_copies_s,
                   AgentStepLog* log) {
    reportANamesake();
    AgentStepOutput out;
    // Every state that arrived, before the plans as in agent/closed_loop.cc. The core uses
    // per agent the newest state stamped before now_ns, so states of this step that a faster
    // agent already sent change nothing (nor does the order of arrival).
    if (sensing_) senseArrivedStates(now_ns);
    if (has_mission_) updateMission(now_ns);
    // The state the controller plans from: the vehicle's measurement (--external-vehicle) or
    // the own plant's; with latency compensation predicted to when the command will act.
    std::optional<VehicleMeasurement> measurement;
    if (measurement_reader_) measurement = awaitMeasurement(n, now_ns);
    const PlannedFrom from = control_.plan(
        n, now_ns, measurement ? &*measurement : nullptr,
        options_.compensate_latency ? std::optional<double>(expected_delay_s_) : std::nullopt,
        &out);
    if (options_.added_compute_delay_s > 0.0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(options_.added_compute_delay_s));
    }
    // Real time: the command is ready this long after its tick; until then the vehicle keeps
    // the previous one (in lockstep computing takes no simulated time).
    const double command_delay_s =
        options_.mode == DaemonMode::kRealTime ? secondsSince(tick_) : 0.0;
    if (command_writer_) publishCommand(n, now_ns, from.measured_ns, command_delay_s, out);
    // What the next step's compensation predicts over: the delays of the recent steps (an
    // exponential average over about ten, the first step's cold solve left out).
    ++delays_seen_;
    if (delays_seen_ == 2) {
      expected_delay_s_ = command_delay_s;
    } else if (delays_seen_ > 2) {
      expected_delay_s_ += kDelayAveraging * (command_delay_s - expected_delay_s_);
    }
    states_written_ = 0;
    if (sensing_) {
      if (state_writer_->write(out.own_state)) {
        states_written_ = 1;
      } else {
        ++state_publish_failures_;
        warn("step %llu: the vehicle state could not be written",
             static_cast<unsigned long long>(n));
      }
    }
    watch_.observe(out.events);
    for (const NeighbourWatch::Change& change : watch_.changes(now_ns)) {
      if (change.silent) {
        warn("no packet from agent %d for %.1f s: its plan only ages (agent lost?)",
             change.neighbour_id, change.unheard_s);
      } else {
        info("agent %d heard again", change.neighbour_id);
      }
    }
    // The writer keeps kTrajectoryWriterDepthPerOrigin samples per origin and may be a step
    // ahead of its receivers (topic_qos.h): more than half that many copies of one origin in
    // one step (leader plans relayed at once) wait until the earlier ones are acknowledged.
    // That guards reliable receivers only (lockstep, --plan-delivery reliable, a reliable
    // reader of someone's own): a best-effort one counts as acknowledged once sent to.
    const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(wait_for_copies_s));
    copies_per_origin_.clear();
    const std::uint64_t failures_before = bus_.publishFailureCount();
    for (const TrajectoryPacket& packet : out.outgoing) {
      if (++copies_per_origin_[packet.origin_id] > kCopiesPerOriginWithoutWait &&
          !bus_.waitForDelivery(timeout)) {
        ++delivery_timeouts_;
      }
      bus_.publish(packet);
    }
    packets_written_ = static_cast<std::uint32_t>(
        out.outgoing.size() - (bus_.publishFailureCount() - failures_before));
    if (n == 0) {
      info("own packet: %d floats payload, %u bytes serialised (CDR)", out.report.payload_floats,
           serializedSizeBytes(out.outgoing.back()));
    }
    control_.actuate(n, out.input, command_delay_s);
    log->command_delay_s = command_delay_s;
    log->measurement_age_s = from.measurement_age_s;
    log->predicted_s = from.predicted_s;

    log->agent_id = options_.agent_id;
    log->step = n;
    log->final_record = false;
    log->report = out.report;
    log->events = std::move(out.events);
    log->has_plan = plansLoggedAt(options_.plan_every_steps, n);
    if (log->has_plan) {
      log->plan = out.plan;
      core_.neighbourPlanBeliefs(&log->neighbour_plans);
    }
    log->mode = options_.mode;
    log->delivery_timeout_count = delivery_timeouts_;
    log->silent_neighbours = watch_.silent(now_ns);
  }

  // --external-vehicle: the vehicle's measurement for step n (stamp n T). Lockstep waits for it
  // up to the delivery timeout (dnmpc-sim publishes it once the previous commands arrived);
  // real time up to a quarter step (the first step: the delivery timeout), then plans from the
  // newest older one, counted as stale. Not finite or not stamped on a step: dropped, counted.
  VehicleMeasurement awaitMeasurement(std::uint64_t n, std::int64_t now_ns) {
    const bool lockstep = options_.mode == DaemonMode::kLockstep;
    const double wait_s = lockstep || !measured_ ? options_.delivery_timeout_s
                                                 : 0.25 * scenario_.horizon.sample_time_s;
    const auto deadline = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                                   std::chrono::duration<double>(wait_s));
    while (true) {
      measurements_.clear();
      measurement_reader_->take(&measurements_);
      for (const VehicleMeasurement& m : measurements_) {
        if (m.agent_id != options_.agent_id) continue;  // another vehicle's
        if (!m.state.allFinite() || m.stamp_ns < 0 || m.stamp_ns % sample_time_ns_ != 0) {
          if (++measurement_drops_ <= 5) {
            warn("step %llu: dropped a vehicle measurement stamped %lld ns (not finite, or not "
                 "on a step of T = %g s)",
                 static_cast<unsigned long long>(n), static_cast<long long>(m.stamp_ns),
                 scenario_.horizon.sample_time_s);
          }
          continue;
        }
        if (m.stamp_ns > now_ns) {
          ahead_.push_back(m);  // a step this agent has not reached (clock skew): kept
        } else if (!measured_ || m.stamp_ns >= measured_->stamp_ns) {
          measured_ = m;
        }
      }
      // Measurements that were ahead and are now due.
      for (auto it = ahead_.begin(); it != ahead_.end();) {
        if (it->stamp_ns <= now_ns) {
          if (!measured_ || it->stamp_ns >= measured_->stamp_ns) measured_ = *it;
          it = ahead_.erase(it);
        } else {
          ++it;
        }
      }
      if (ahead_.size() > 8) ahead_.erase(ahead_.begin(), ahead_.end() - 8);
      if (measured_ && measured_->stamp_ns == now_ns) return *measured_;
      if (SteadyClock::now() >= deadline) break;
      checkStop();
      measurement_reader_->waitForMessages(kArrivalSlice);
    }
    if (!measured_) {
      throw DaemonError(3, "agent " + std::to_string(options_.agent_id) +
                               ": no measurement of its vehicle within " + secondsText(wait_s) +
                               " s at step " + std::to_string(n) +
                               " (dnmpc/vehicle_measurement: is dnmpc-sim or the driver running?)");
    }
    ++stale_measurements_;
    if (lockstep || stale_measurements_ <= 5) {
      warn("step %llu: no measurement stamped %.3f s within %.3f s; planning from the one of "
           "%.3f s (%llu stale so far)",
           static_cast<unsigned long long>(n), static_cast<double>(now_ns) * 1e-9, wait_s,
           static_cast<double>(measured_->stamp_ns) * 1e-9,
           static_cast<unsigned long long>(stale_measurements_));
    }
    if (lockstep) ++delivery_timeouts_;
    return *measured_;
  }

  void publishCommand(std::uint64_t n, std::int64_t now_ns, std::int64_t measured_ns,
                      double command_delay_s, const AgentStepOutput& out) {
    VehicleCommand command;
    command.agent_id = options_.agent_id;
    command.stamp_ns = now_ns;
    command.measurement_stamp_ns = measured_ns;
    command.apply_at_ns = now_ns + std::llround(command_delay_s * 1e9);
    command.input = out.input;
    for (const TrajectoryPacket& packet : out.outgoing) {
      if (packet.origin_id == options_.agent_id) command.plan_sequence = packet.sequence;
    }
    if (!command_writer_->write(command)) {
      ++command_failures_;
      warn("step %llu: the vehicle command could not be written",
           static_cast<unsigned long long>(n));
    }
  }

  void publishLog(AgentStepLog& log) {
    log.process_cpu_s = processCpuTime_s();
    if (!log_writer_.write(log)) {
      ++log_failures_;
      warn("step %llu: the step log could not be written (recorder too slow?)",
           static_cast<unsigned long long>(log.step));
    }
  }

  // After the last step: the inbox drops of the last packets, then wait until the recorder
  // acknowledged the log (it may be gone: then the wait just times out).
  void finish(std::uint64_t steps, std::int64_t now_ns, bool lockstep) {
    AgentStepLog log;
    log.agent_id = options_.agent_id;
    log.step = steps;
    log.final_record = true;
    log.mode = options_.mode;
    takeIn(now_ns, lockstep, &log.arrival_drops);
    log.overrun_count = overruns_;
    log.delivery_timeout_count = delivery_timeouts_;
    log.silent_neighbours = watch_.silent(now_ns);
    publishLog(log);
    log_writer_.waitForAcknowledgments(kFinalAcknowledgmentTimeout);
    info("done: %llu steps (%llu skipped), %llu overruns, %llu delivery timeouts, %llu ticks "
         "dropped",
         static_cast<unsigned long long>(steps), static_cast<unsigned long long>(skipped_steps_),
         static_cast<unsigned long long>(overruns_),
         static_cast<unsigned long long>(delivery_timeouts_),
         static_cast<unsigned long long>(ticks_dropped_));
    if (measurement_reader_) {
      info("vehicle: %llu stale measurements, %llu measurements dropped, %llu commands not "
           "written",
           static_cast<unsigned long long>(stale_measurements_),
           static_cast<unsigned long long>(measurement_drops_),
           static_cast<unsigned long long>(command_failures_));
    }
    if (sensing_) {
      // The states of the last step too (in lockstep all of them arrived: the stop tick lists
      // them and awaitPreviousStep waited for them), so that the counts cover the whole run.
      // From others: every sample not stamped with the own id, bad ones included; sensing
      // drops: unknown agents, non-finite
      // states, older than the kept ones (AgentCore::sense); queue drops: more samples than
      // the reader queues untaken.
      senseArrivedStates(now_ns);
      info(
          "vehicle states: %llu from others, %llu sensing drops, %llu queue drops, "
          "%llu not written",
          static_cast<unsigned long long>(states_from_others_),
          static_cast<unsigned long long>(core_.sensingDrops()),
          static_cast<unsigned long long>(state_reader_->droppedCount()),
          static_cast<unsigned long long>(state_publish_failures_));
    }
  }

  void runLockstep() {
    const std::string clock_name = recorderParticipantName(options_.partition);
    done_writer_->write(StepDone{options_.agent_id, kReadyStep});
    info("ready; waiting for the clock's ticks");
    std::uint64_t next_step = 0;  // 0 until a tick was taken
    bool under_way_said = false;  // "the run is under way" printed
    std::vector<ClockTick> ticks;
    auto clock_last_seen = SteadyClock::now();
    std::vector<PacketEvent> drops;
    while (true) {
      checkStop();
      if (!tick_reader_->waitForMessages(kPollSlice)) {
        if (participant_.waitForParticipants({clock_name}, {}).empty()) {
          clock_last_seen = SteadyClock::now();
        } else if (secondsSince(clock_last_seen) > options_.clock_timeout_s) {
          throw DaemonError(3, "agent " + std::to_string(options_.agent_id) + ": the clock (" +
                                   clock_name + ") is gone since " +
                                   secondsText(options_.clock_timeout_s) + " s at step " +
                                   std::to_string(next_step));
        }
        continue;
      }
      ticks.clear();
      tick_reader_->take(&ticks);
      for (const ClockTick& tick : ticks) {
        // A step whose time would not fit in int64 nanoseconds is no step of any run.
        const bool representable =
            tick.step <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max() /
                                                    sample_time_ns_);
        const std::int64_t now_ns =
            representable ? static_cast<std::int64_t>(tick.step) * sample_time_ns_ : 0;
        // Any participant can write a tick: one that is not the next step, or is stamped with
        // another sample time, is dropped and counted (it once ended every agent), with a
        // warning the first times so that a clock running another scenario is still noticed.
        // (The stop tick ends the run whatever its step, as before; DDS Security is what will
        // keep strangers from writing one.)
        if (tick.step < next_step && !tick.stop) continue;  // a repeat
        // A run under way (this agent's earlier process died): the clock admits the restarted
        // process at a tick that lists it, with the state its vehicle drifted to; until then
        // its ticks are not this agent's (dropped below, said once).
        bool rejoins = false;
        if (next_step == 0 && representable && tick.step > 0 && !tick.stop) {
          for (const Rejoin& rejoin : tick.rejoining) {
            if (rejoin.agent_id != options_.agent_id || !rejoin.state.allFinite()) continue;
            // --external-vehicle: replaced by the vehicle's measurement.
            control_.setState(rejoin.state);
            next_step = tick.step;
            rejoins = true;
            info(
                "rejoining the run at step %llu from x = %.2f m, y = %.2f m (the clock's "
                "resume state: the vehicle drifted without input since it was last recorded)",
                static_cast<unsigned long long>(tick.step), control_.state()(0),
                control_.state()(2));
          }
          if (!rejoins && !under_way_said) {
            info("the run is under way (tick %llu): waiting for the clock to admit this agent",
                 static_cast<unsigned long long>(tick.step));
            under_way_said = true;
          }
        }
        const bool out_of_order = tick.step != next_step && !tick.stop;
        if (!representable || out_of_order || tick.stamp_ns != now_ns) {
          ++ticks_dropped_;
          if (ticks_dropped_ <= 5) {
            warn("dropped tick %llu stamped %lld ns while expecting tick %llu at %lld ns (%llu "
                 "dropped; another scenario's clock, or a stranger on the domain?)",
                 static_cast<unsigned long long>(tick.step), static_cast<long long>(tick.stamp_ns),
                 static_cast<unsigned long long>(next_step),
                 static_cast<long long>(static_cast<std::int64_t>(next_step) * sample_time_ns_),
                 static_cast<unsigned long long>(ticks_dropped_));
          }
          continue;
        }
        const auto wall_start = SteadyClock::now();
        // What the others wrote before this agent's readers matched may never arrive.
        if (!rejoins) awaitPreviousStep(tick, now_ns);
        if (tick.stop) {
          finish(tick.step, now_ns, true);
          return;
        }
        AgentStepLog log;
        takeIn(now_ns, true, &log.arrival_drops);
        controlStep(tick.step, now_ns, options_.delivery_timeout_s, &log);
        log.step_wall_time_s = secondsSince(wall_start);
        publishLog(log);
        done_writer_->write(
            StepDone{options_.agent_id, tick.step, packets_written_, states_written_});
        debug("step %llu done in %.1f ms", static_cast<unsigned long long>(tick.step),
              log.step_wall_time_s * 1e3);
        ++next_step;
      }
    }
  }

  std::int64_t sharedStart_unix_ns() {
    if (options_.start_at_unix_ns != 0) return options_.start_at_unix_ns;
    if (start_writer_) {
      RunStart start;
      start.start_unix_ns =
          unixNow_ns() + static_cast<std::int64_t>(std::llround(options_.start_delay_s * 1e9));
      start.leader_id = options_.agent_id;
      start.chosen_unix_ns = unixNow_ns();
      start_writer_->write(start);
      return start.start_unix_ns;
    }
    std::vector<RunStart> starts;
    waitUntil(
        [&] {
          if (start_reader_->waitForMessages(kPollSlice)) start_reader_->take(&starts);
          return !starts.empty();
        },
        [] { return std::string("no start time from the leader (dnmpc/run_start)"); });
    // The leader chooses the start once it has seen every agent's participant: if it chose
    // before this process existed (beyond a second of clock skew between hosts), it waited for
    // an earlier process of this agent, and this one joins a run under way, whose steps it must
    // not replay from the initial state.
    const RunStart& start = starts.back();
    if (start.chosen_unix_ns != 0 && start.chosen_unix_ns < created_unix_ns_ - kClockSkew_ns) {
      const double ago_s = static_cast<double>(unixNow_ns() - start.start_unix_ns) * 1e-9;
      throw DaemonError(3, "agent " + std::to_string(options_.agent_id) + ": the run started " +
                               secondsText(std::round(ago_s * 10.0) / 10.0) +
                               " s ago, before this process existed; to take over a vehicle in "
                               "a run under way, start this agent with --rejoin "
                               "--wait-for-recorder");
    }
    return start.start_unix_ns;
  }

  // Real time, --rejoin: the run's start and the first step this process takes, with the
  // vehicle placed where it drifted by then from the recorder's resume point.
  std::uint64_t resumeFromRecorder(std::uint64_t steps, std::int64_t* start_unix_ns) {
    ResumePoint point;
    bool found = false;
    std::vector<ResumePoint> points;
    waitUntil(
        [&] {
          if (resume_reader_->waitForMessages(kPollSlice)) resume_reader_->take(&points);
          for (const ResumePoint& candidate : points) {
            if (candidate.agent_id == options_.agent_id && candidate.state.allFinite() &&
                candidate.input.allFinite()) {
              point = candidate;
              found = true;
            }
          }
          points.clear();
          return found;
        },
        [] {
          return std::string(
              "no resume point for this agent from the recorder (dnmpc/resume_point; it writes "
              "one once it has given up on this agent's earlier process)");
        });
    *start_unix_ns = point.start_unix_ns != 0 ? point.start_unix_ns : options_.start_at_unix_ns;
    if (*start_unix_ns == 0) {
      throw DaemonError(3, "agent " + std::to_string(options_.agent_id) +
                               ": the recorder does not know the run's start time; pass "
                               "--start-at-unix-ns as the other agents got it");
    }
    const double elapsed_s = static_cast<double>(unixNow_ns() - *start_unix_ns) * 1e-9;
    std::uint64_t first = elapsed_s < 0.0 ? 0
                                          : static_cast<std::uint64_t>(std::floor(
                                                elapsed_s / scenario_.horizon.sample_time_s)) +
                                                1;
    if (point.recorded) first = std::max(first, point.step + 1);
    if (first >= steps) {
      throw DaemonError(3, "agent " + std::to_string(options_.agent_id) + ": the run is over (" +
                               std::to_string(steps) + " steps); nothing to rejoin");
    }
    control_.setState(resumeState(scenario_, point, first));
    const std::string since =
        point.recorded ? "the vehicle drifted without input since step " +
                             std::to_string(point.step) + ", its last recorded"
                       : "no step of it was recorded: drifted from its initial state";
    info("rejoining the run at step %llu from x = %.2f m, y = %.2f m (%s)",
         static_cast<unsigned long long>(first), control_.state()(0), control_.state()(2),
         since.c_str());
    return first;
  }

  void runRealTime() {
    const std::uint64_t steps = runStepCount(scenario_, options_.duration_s);
    std::int64_t start_unix_ns = 0;
    const std::uint64_t first_step =
        options_.rejoin ? resumeFromRecorder(steps, &start_unix_ns) : 0;
    if (!options_.rejoin) start_unix_ns = sharedStart_unix_ns();
    // The wall clock may step; ticks follow the steady clock from the start's offset now.
    const SteadyClock::time_point start =
        SteadyClock::now() + std::chrono::nanoseconds(start_unix_ns - unixNow_ns());
    const auto period = std::chrono::nanoseconds(sample_time_ns_);
    info("real time: %llu steps of %.3f s from %.3f s from now; plans received %s",
         static_cast<unsigned long long>(steps), scenario_.horizon.sample_time_s,
         std::chrono::duration<double>(start - SteadyClock::now()).count(),
         planDelivery(options_) == PlanDelivery::kBestEffort ? "best effort" : "reliably");
    const double relay_wait_s = 0.25 * scenario_.horizon.sample_time_s;
    std::uint64_t skipped_before = 0;
    for (std::uint64_t n = first_step; n < steps;) {
      const SteadyClock::time_point tick = start + static_cast<std::int64_t>(n) * period;
      tick_ = tick;
      while (SteadyClock::now() < tick) {
        checkStop();
        std::this_thread::sleep_until(std::min(tick, SteadyClock::now() + kPollSlice));
      }
      checkStop();
      const auto wall_start = SteadyClock::now();
      const std::int64_t now_ns = static_cast<std::int64_t>(n) * sample_time_ns_;
      AgentStepLog log;
      log.tick_lateness_s = std::chrono::duration<double>(wall_start - tick).count();
      takeIn(now_ns, false, &log.arrival_drops);
      controlStep(n, now_ns, relay_wait_s, &log);
      const auto wall_end = SteadyClock::now();
      log.step_wall_time_s = std::chrono::duration<double>(wall_end - wall_start).count();
      log.overrun = wall_end - wall_start > period;
      log.deadline_missed = wall_end > tick + period;
      if (log.overrun) {
        ++overruns_;
        debug("step %llu overran: ended %.1f ms after its period",
              static_cast<unsigned long long>(n),
              std::chrono::duration<double>(wall_end - tick - period).count() * 1e3);
      }
      log.overrun_count = overruns_;
      log.skipped_before = skipped_before;
      publishLog(log);
      // The next step is n + 1, run late if need be; but a step whose tick is more than a
      // period past is not worth computing any more: go on at the current period's step (the
      // vehicle holds the last command meanwhile; the own plant is stepped through the skipped
      // steps so). The last step is never skipped, so that every gap has a record after it.
      const auto behind = (SteadyClock::now() - start) / period;
      std::uint64_t next = n + 1;
      if (behind > 0 && static_cast<std::uint64_t>(behind) > next && next < steps) {
        next = std::min<std::uint64_t>(static_cast<std::uint64_t>(behind), steps - 1);
      }
      skipped_before = next - n - 1;
      if (skipped_before > 0) {
        skipped_steps_ += skipped_before;
        if (++skip_warnings_ <= 5) {
          warn("step %llu ended %.1f ms after its tick: skipping %llu late step(s) to step %llu",
               static_cast<unsigned long long>(n),
               std::chrono::duration<double>(SteadyClock::now() - tick).count() * 1e3,
               static_cast<unsigned long long>(skipped_before),
               static_cast<unsigned long long>(next));
        }
        for (std::uint64_t k = n + 1; k < next; ++k) control_.coast(k);
      }
      n = next;
    }
    finish(steps, static_cast<std::int64_t>(steps) * sample_time_ns_, false);
  }

  const ScenarioSettings& scenario_;
  DaemonOptions options_;
  const std::atomic<bool>& stop_requested_;
  SteadyClock::time_point created_;
  std::int64_t created_unix_ns_;  // CLOCK_REALTIME at construction
  SteadyClock::time_point joined_;  // participant and first endpoints created
  std::int64_t sample_time_ns_;
  bool sensing_;  // AgentCore::sensingEnabled: vehicle states travel on dnmpc/vehicle_state
  std::vector<int> ids_;
  bool is_leader_ = false;
  bool has_mission_ = false;
  bool namesake_reported_ = false;  // reportANamesake
  DelayModel delays_;
  AgentCore core_;
  DelayInbox inbox_;
  NeighbourWatch watch_;
  // The step shared with the in-process loop, with the own vehicle (--external-vehicle: its
  // newest measurement) and the last command it received.
  AgentStepper control_;
  SteadyClock::time_point tick_{};       // real time: the nominal wall time of this step
  // DDS: the participant outlives every endpoint (declared first, destroyed last).
  DdsParticipant participant_;
  DdsTrajectoryBus bus_;
  DdsWriter<AgentStepLog> log_writer_;
  std::unique_ptr<DdsWriter<MissionMessage>> mission_writer_;
  std::unique_ptr<DdsReader<MissionMessage>> mission_reader_;
  std::unique_ptr<DdsReader<MissionRequest>> request_reader_;  // the leader's
  MissionMessage mission_;  // in force
  std::vector<MissionRequest> requests_;
  std::vector<MissionMessage> missions_received_;
  std::unique_ptr<DdsReader<ClockTick>> tick_reader_;
  std::unique_ptr<DdsWriter<StepDone>> done_writer_;
  std::unique_ptr<DdsWriter<VehicleStateSample>> state_writer_;  // null unless sensing_
  std::unique_ptr<DdsReader<VehicleStateSample>> state_reader_;  // null unless sensing_
  std::unique_ptr<DdsWriter<RunStart>> start_writer_;
  std::unique_ptr<DdsReader<RunStart>> start_reader_;
  std::unique_ptr<DdsReader<ResumePoint>> resume_reader_;  // --rejoin only
  std::unique_ptr<DdsReader<VehicleMeasurement>> measurement_reader_;  // --external-vehicle
  std::unique_ptr<DdsWriter<VehicleCommand>> command_writer_;          // --external-vehicle
  // Scratch reused every step.
  std::vector<TrajectoryPacket> staged_;
  std::vector<TrajectoryPacket> arriving_;
  std::vector<VehicleStateSample> sensed_;
  std::vector<VehicleMeasurement> measurements_;
  std::optional<VehicleMeasurement> measured_;  // newest own measurement not after the step
  std::vector<VehicleMeasurement> ahead_;       // own measurements of steps not reached yet
  double expected_delay_s_ = 0.0;  // recent command delays averaged (compensation)
  std::uint64_t delays_seen_ = 0;
  std::map<int, int> copies_per_origin_;
  std::vector<StepWrites> expected_;   // awaitPreviousStep: from whom, how many
  std::map<int, std::int64_t> newest_state_ns_;  // per agent: newest state stamp taken (takeStates)
  std::uint32_t packets_written_ = 0;  // in the last step (StepDone)
  std::uint32_t states_written_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t delivery_timeouts_ = 0;
  std::uint64_t ticks_dropped_ = 0;  // out of order or mis-stamped (runLockstep)
  std::uint64_t log_failures_ = 0;
  std::uint64_t state_publish_failures_ = 0;
  std::uint64_t states_from_others_ = 0;
  std::uint64_t stale_measurements_ = 0;
  std::uint64_t skipped_steps_ = 0;  // real time: late steps not run
  std::uint64_t skip_warnings_ = 0;
  std::uint64_t measurement_drops_ = 0;
  std::uint64_t command_failures_ = 0;
};

}  // namespace

PlanDelivery planDelivery(const DaemonOptions& options) {
  if (options.plan_delivery) return *options.plan_delivery;
  return options.mode == DaemonMode::kRealTime ? PlanDelivery::kBestEffort
                                               : PlanDelivery::kReliable;
}

int runAgentDaemon(const ScenarioSettings& scenario, const DaemonOptions& options,
                   const std::atomic<bool>& stop_requested) {
  if (options.discovery_timeout_s <= 0.0) {
    throw std::invalid_argument("discovery timeout " + secondsText(options.discovery_timeout_s) +
                                " s; expected > 0");
  }
  if (options.mode == DaemonMode::kLockstep && options.start_at_unix_ns != 0) {
    throw std::invalid_argument("a start time is for real-time mode; lockstep follows the clock");
  }
  if (options.rejoin && options.mode == DaemonMode::kLockstep) {
    throw std::invalid_argument(
        "--rejoin is for real-time mode; in lockstep a restarted agent rejoins by itself at the "
        "clock's next tick");
  }
  if (options.added_compute_delay_s != 0.0 &&
      (options.mode == DaemonMode::kLockstep || !(options.added_compute_delay_s > 0.0))) {
    throw std::invalid_argument(
        "--added-compute-delay-ms is for real-time mode and must be > 0 (lockstep computing "
        "takes no simulated time)");
  }
  if (options.mode == DaemonMode::kLockstep && planDelivery(options) != PlanDelivery::kReliable) {
    throw std::invalid_argument(
        "best-effort plan delivery is for real-time mode: lockstep waits for every plan of a "
        "step, so a lost one would stall it (use --plan-delivery reliable)");
  }
  if (options.rejoin && !options.wait_for_recorder) {
    throw std::invalid_argument(
        "--rejoin needs --wait-for-recorder: the recorder holds where the vehicle was left");
  }
  // Throws std::invalid_argument for an id that is not in the scenario.
  agentById(scenario, options.agent_id);
  Daemon daemon(scenario, options, stop_requested);
  return daemon.run();
}

}  // namespace dnmpc
