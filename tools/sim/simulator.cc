#include "tools/sim/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>

#include "agent/agent_daemon.h"
#include "agent/daemon_protocol.h"
#include "agent/simulated_vehicles.h"
#include "common/dds/endpoints.h"
#include "common/dds/participant.h"
#include "common/dds/security.h"
#include "common/rundir/run_writer.h"

namespace dnmpc {
namespace {

using SteadyClock = std::chrono::steady_clock;
constexpr std::chrono::milliseconds kPollSlice{100};
constexpr std::chrono::microseconds kArrivalSlice{500};
constexpr std::chrono::seconds kWaitingMessagePeriod{5};

struct Interrupted {};

// One vehicle: its driver's identity (driver_<id>, that vehicle's topics only); several or
// all: the simulator's.
std::string simulatorIdentity(const std::vector<int>& ids) {
  return ids.size() == 1 ? driverIdentity(ids.front()) : std::string(kSimulatorIdentity);
}

SteadyClock::duration seconds(double s) {
  return std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(s));
}

class Simulator {
  struct VehicleEndpoints {
    int vehicle_id = 0;
    std::unique_ptr<DdsWriter<VehicleMeasurement>> measurements;  // in its vehicle partition
    std::unique_ptr<DdsReader<VehicleCommand>> commands;          // in its vehicle partition
  };

 public:
  Simulator(const ScenarioSettings& scenario, const SimulatorOptions& options,
            const std::atomic<bool>& stop_requested)
      : scenario_(scenario),
        options_(options),
        stop_requested_(stop_requested),
        created_(SteadyClock::now()),
        sample_time_ns_(sampleTimeNs(scenario)),
        vehicles_(scenario, options.ids),
        participant_(participantOptions(options)) {
    // Each vehicle's topics in its own partition (participant.h: vehiclePartition), where only
    // its agent meets them: a command read there is that agent's, whatever it says.
    for (int id : vehicles_.ids()) {
      const std::vector<std::string> partition = {vehiclePartition(options.partition, id)};
      VehicleEndpoints endpoints;
      endpoints.vehicle_id = id;
      endpoints.measurements = std::make_unique<DdsWriter<VehicleMeasurement>>(
          participant_, TopicTraits<VehicleMeasurement>::writerQos(),
          participant_.publisherIn(partition));
      endpoints.commands = std::make_unique<DdsReader<VehicleCommand>>(
          participant_, TopicTraits<VehicleCommand>::readerQos(), std::nullopt,
          participant_.subscriberIn(partition));
      endpoints_.push_back(std::move(endpoints));
    }
    if (options.mode == DaemonMode::kLockstep) {
      tick_reader_ = std::make_unique<DdsReader<ClockTick>>(participant_);
    } else if (options.start_at_unix_ns == 0) {
      start_reader_ = std::make_unique<DdsReader<RunStart>>(participant_);
    }
    if (!options.out_dir.empty()) log_ = std::make_unique<SimulatorLogWriter>(options.out_dir);
    vehicles_.setCommandTimeout(std::llround(options.command_timeout_s * 1e9));
  }

  SimulatorSummary run() {
    try {
      waitForAgents();
      if (options_.mode == DaemonMode::kLockstep) {
        runLockstep();
      } else {
        runRealTime();
      }
    } catch (const Interrupted&) {
      say("stopped by a signal");
    }
    if (log_) log_->flush();
    say("done: " + std::to_string(summary_.steps) + " steps of " +
        std::to_string(vehicles_.ids().size()) + " vehicles, " +
        std::to_string(summary_.commands_taken) + " commands taken, " +
        std::to_string(summary_.commands_dropped) + " dropped, " +
        std::to_string(summary_.held_steps) + " vehicle-steps held the previous command, " +
        std::to_string(summary_.command_timeouts) + " command timeouts, " +
        std::to_string(summary_.watchdog_stops) + " watchdog stops");
    return summary_;
  }

 private:
  static ParticipantOptions participantOptions(const SimulatorOptions& options) {
    ParticipantOptions participant = participantOptionsFromEnvironment(
        options.domain_id, simulatorParticipantName(options.partition));
    participant.partition = options.partition;
    participant.keystore = options.keystore;
    participant.insecure = options.insecure;
    participant.identity = simulatorIdentity(options.ids);
    return participant;
  }

  void say(const std::string& message) const {
    if (!options_.quiet) std::fprintf(stderr, "dnmpc-sim: %s\n", message.c_str());
  }

  void checkStop() const {
    if (stop_requested_.load()) throw Interrupted{};
  }

  template <typename Ready, typename Missing>
  void waitUntil(Ready ready, Missing missing) {
    const auto deadline = created_ + seconds(options_.discovery_timeout_s);
    auto last_message = SteadyClock::now();
    while (!ready()) {
      checkStop();
      if (SteadyClock::now() > deadline) {
        throw DaemonError(3, "dnmpc-sim: after " + std::to_string(options_.discovery_timeout_s) +
                                 " s " + missing() + " (same --domain and --partition?)");
      }
      if (SteadyClock::now() - last_message > kWaitingMessagePeriod) {
        say("still waiting: " + missing());
        last_message = SteadyClock::now();
      }
    }
  }

  // Every simulated vehicle's agent reads its measurements and writes its commands, and in
  // lockstep the clock's tick writer is matched.
  void waitForAgents() {
    const int vehicles = static_cast<int>(vehicles_.ids().size());
    auto unmatched = [&](std::chrono::nanoseconds wait) {
      std::string ids;
      for (const VehicleEndpoints& endpoints : endpoints_) {
        if (endpoints.measurements->waitForMatchedReaders(1, wait) < 1 ||
            endpoints.commands->waitForMatchedWriters(1, wait) < 1) {
          ids += (ids.empty() ? "" : ", ") + std::to_string(endpoints.vehicle_id);
        }
      }
      return ids;
    };
    waitUntil(
        [&] {
          bool matched = unmatched(kPollSlice / std::max(vehicles, 1)).empty();
          if (tick_reader_) matched = matched && tick_reader_->waitForMatchedWriters(1, kPollSlice) >= 1;
          return matched;
        },
        [&] {
          const std::string ids = unmatched({});
          std::string what;
          if (!ids.empty()) {
            what = "the agents of vehicles " + ids +
                   " have not matched (started with --external-vehicle, in the same "
                   "--partition?)";
          }
          if (tick_reader_ && tick_reader_->waitForMatchedWriters(1, {}) < 1) {
            what += std::string(what.empty() ? "" : "; ") + "no clock (dnmpc-record --clock)";
          }
          return what;
        });
    say("matched the agents of " + std::to_string(vehicles) + " vehicles");
  }

  void publishMeasurements(std::uint64_t step) {
    measurements_.clear();
    vehicles_.measurements(step, &measurements_);
    for (const VehicleMeasurement& measurement : measurements_) {
      if (!endpointsOf(measurement.agent_id).measurements->write(measurement)) {
        say("step " + std::to_string(step) + ": the measurement of vehicle " +
            std::to_string(measurement.agent_id) + " could not be written");
      }
    }
  }

  VehicleEndpoints& endpointsOf(int vehicle_id) {
    for (VehicleEndpoints& endpoints : endpoints_) {
      if (endpoints.vehicle_id == vehicle_id) return endpoints;
    }
    throw std::logic_error("no endpoints of vehicle " + std::to_string(vehicle_id));
  }

  // Takes the commands received, as offset_s into step `step`.
  void takeCommands(std::uint64_t step, double offset_s) {
    for (VehicleEndpoints& endpoints : endpoints_) {
      commands_.clear();
      endpoints.commands->take(&commands_);
      for (const VehicleCommand& command : commands_) {
        // Read in vehicle N's partition: only agent N may write there, so a command naming
        // another vehicle is not that vehicle's agent's.
        const std::string dropped = command.agent_id != endpoints.vehicle_id
                                        ? "another vehicle's partition"
                                        : vehicles_.take(command, step, offset_s);
        if (dropped.empty()) {
          ++summary_.commands_taken;
          continue;
        }
        if (++summary_.commands_dropped <= 5) {
          say("step " + std::to_string(step) + ": dropped a command for vehicle " +
              std::to_string(command.agent_id) + " stamped " + std::to_string(command.stamp_ns) +
              " ns read in vehicle " + std::to_string(endpoints.vehicle_id) + "'s partition: " +
              dropped);
        }
      }
    }
  }

  // Blocks until a command is queued for any vehicle or the timeout passes (the readers are
  // waited on in turn, a slice each).
  bool waitForCommands(std::chrono::microseconds timeout) {
    const auto deadline = SteadyClock::now() + timeout;
    const auto slice = std::max(std::chrono::microseconds(50),
                                kArrivalSlice / static_cast<int>(endpoints_.size()));
    for (std::size_t turn = 0;; ++turn) {
      for (const VehicleEndpoints& endpoints : endpoints_) {
        if (endpoints.commands->waitForMessages({})) return true;
      }
      const auto now = SteadyClock::now();
      if (now >= deadline) return false;
      if (endpoints_[turn % endpoints_.size()].commands->waitForMessages(
              std::min<SteadyClock::duration>(slice, deadline - now))) {
        return true;
      }
    }
  }

  void advance(std::uint64_t step) {
    rows_.clear();
    vehicles_.advance(step, &rows_);
    for (const SimulatedVehicleRow& row : rows_) {
      if (row.command_offset_s < 0.0) ++summary_.held_steps;
      if (log_) log_->write(row);
    }
    watchdog_events_.clear();
    vehicles_.takeWatchdogEvents(&watchdog_events_);
    for (const SimulatedVehicles::WatchdogEvent& event : watchdog_events_) {
      char line[160];
      if (event.engaged) {
        ++summary_.watchdog_stops;
        std::snprintf(line, sizeof line,
                      "vehicle %d: no command for %.3f s at t = %.3f s: zero thrust (watchdog)",
                      event.agent_id, static_cast<double>(event.silent_ns) * 1e-9,
                      static_cast<double>(event.time_ns) * 1e-9);
      } else {
        std::snprintf(line, sizeof line, "vehicle %d: a command again at t = %.3f s (watchdog released)",
                      event.agent_id, static_cast<double>(event.time_ns) * 1e-9);
      }
      say(line);
    }
    ++summary_.steps;
  }

  void runLockstep() {
    publishMeasurements(0);
    const std::string clock_name = recorderParticipantName(options_.partition);
    std::uint64_t next_step = 1;  // the tick that integrates step next_step - 1
    auto clock_last_seen = SteadyClock::now();
    std::vector<ClockTick> ticks;
    while (true) {
      checkStop();
      if (!tick_reader_->waitForMessages(kPollSlice)) {
        if (participant_.waitForParticipants({clock_name}, {}).empty()) {
          clock_last_seen = SteadyClock::now();
        } else if (SteadyClock::now() - clock_last_seen > seconds(options_.clock_timeout_s)) {
          throw DaemonError(3, "dnmpc-sim: the clock (" + clock_name + ") is gone at step " +
                                   std::to_string(next_step));
        }
        continue;
      }
      ticks.clear();
      tick_reader_->take(&ticks);
      for (const ClockTick& tick : ticks) {
        if (tick.step == 0 && !tick.stop) continue;  // step 0's measurements are out
        if (tick.step != next_step || tick.stamp_ns != static_cast<std::int64_t>(tick.step) *
                                                          sample_time_ns_) {
          if (tick.step < next_step && !tick.stop) continue;  // a repeat
          if (++ticks_dropped_ <= 5) {
            say("dropped tick " + std::to_string(tick.step) + " while expecting tick " +
                std::to_string(next_step) + " (another run's clock?)");
          }
          continue;
        }
        awaitCommands(tick);
        advance(tick.step - 1);
        if (tick.stop) return;
        publishMeasurements(tick.step);
        ++next_step;
      }
    }
  }

  // Lockstep tick n: the commands of step n - 1 from every simulated vehicle's agent the tick
  // lists (an agent the clock gave up on is not waited for: its vehicle holds its command).
  void awaitCommands(const ClockTick& tick) {
    const std::uint64_t step = tick.step - 1;
    const auto deadline = SteadyClock::now() + seconds(options_.delivery_timeout_s);
    while (true) {
      takeCommands(step, 0.0);
      std::string missing;
      for (const StepWrites& writes : tick.previous_step) {
        if (vehicles_.simulates(writes.agent_id) && !vehicles_.commanded(writes.agent_id, step)) {
          missing += (missing.empty() ? "" : ", ") + std::to_string(writes.agent_id);
        }
      }
      if (missing.empty()) return;
      if (SteadyClock::now() >= deadline) {
        ++summary_.command_timeouts;
        say("step " + std::to_string(step) + ": no command from agent " + missing +
            " within the delivery timeout; its vehicle holds the last one");
        return;
      }
      checkStop();
      waitForCommands(kArrivalSlice);
    }
  }

  std::int64_t sharedStart_unix_ns() {
    if (options_.start_at_unix_ns != 0) return options_.start_at_unix_ns;
    std::vector<RunStart> starts;
    waitUntil(
        [&] {
          if (start_reader_->waitForMessages(kPollSlice)) start_reader_->take(&starts);
          return !starts.empty();
        },
        [] { return std::string("no start time from the leader (dnmpc/run_start)"); });
    return starts.back().start_unix_ns;
  }

  void runRealTime() {
    const std::uint64_t steps = runStepCount(scenario_, options_.duration_s);
    const std::int64_t start_unix_ns = sharedStart_unix_ns();
    const SteadyClock::time_point start =
        SteadyClock::now() + std::chrono::nanoseconds(start_unix_ns - unixNow_ns());
    const auto period = std::chrono::nanoseconds(sample_time_ns_);
    const double late_s = std::chrono::duration<double>(SteadyClock::now() - start).count();
    if (late_s > 0.0) {
      // Started after the run: its vehicles are where the scenario starts them, at its next step.
      say("the run started " + std::to_string(late_s) + " s ago; simulating from the next step");
    }
    std::uint64_t first =
        late_s > 0.0 ? static_cast<std::uint64_t>(std::ceil(late_s / (period.count() * 1e-9)))
                     : 0;
    for (std::uint64_t n = first; n < steps; ++n) {
      const SteadyClock::time_point tick = start + static_cast<std::int64_t>(n) * period;
      while (SteadyClock::now() < tick) {
        checkStop();
        std::this_thread::sleep_until(std::min(tick, SteadyClock::now() + kPollSlice));
      }
      publishMeasurements(n);
      const SteadyClock::time_point end = tick + period;
      // Commands as they arrive, each at its offset into the period.
      while (true) {
        checkStop();
        const auto now = SteadyClock::now();
        if (now >= end) break;
        if (waitForCommands(
                std::min(std::chrono::duration_cast<std::chrono::microseconds>(end - now),
                         std::chrono::microseconds(kArrivalSlice)))) {
          takeCommands(n, std::chrono::duration<double>(SteadyClock::now() - tick).count());
        }
      }
      advance(n);
    }
  }

  const ScenarioSettings& scenario_;
  SimulatorOptions options_;
  const std::atomic<bool>& stop_requested_;
  SteadyClock::time_point created_;
  std::int64_t sample_time_ns_;
  SimulatedVehicles vehicles_;
  DdsParticipant participant_;  // outlives every endpoint
  std::vector<VehicleEndpoints> endpoints_;
  std::unique_ptr<DdsReader<ClockTick>> tick_reader_;
  std::unique_ptr<DdsReader<RunStart>> start_reader_;
  std::unique_ptr<SimulatorLogWriter> log_;
  std::vector<VehicleMeasurement> measurements_;
  std::vector<VehicleCommand> commands_;
  std::vector<SimulatedVehicleRow> rows_;
  std::vector<SimulatedVehicles::WatchdogEvent> watchdog_events_;
  SimulatorSummary summary_;
  std::uint64_t ticks_dropped_ = 0;
};

}  // namespace

int runSimulator(const ScenarioSettings& scenario, const SimulatorOptions& options,
                 const std::atomic<bool>& stop_requested, SimulatorSummary* summary) {
  if (options.discovery_timeout_s <= 0.0 || options.delivery_timeout_s <= 0.0) {
    throw std::invalid_argument("timeouts must be > 0 s");
  }
  if (!(options.command_timeout_s >= 0.0)) {
    throw std::invalid_argument("command timeout: expected >= 0 s (0: no watchdog), found " +
                                std::to_string(options.command_timeout_s));
  }
  if (options.mode == DaemonMode::kLockstep && options.start_at_unix_ns != 0) {
    throw std::invalid_argument("a start time is for real-time mode; lockstep follows the clock");
  }
  Simulator simulator(scenario, options, stop_requested);
  const SimulatorSummary result = simulator.run();
  if (summary != nullptr) *summary = result;
  return 0;
}

}  // namespace dnmpc
