// dnmpc-driver-example: the template of a vehicle driver (docs/vehicle-interface.md). It joins a
// fleet's domain and partition (with a keystore: as driver_N), writes vehicle N's measurements
// and reads its agent's commands (fleet_link.h: the plain Fast DDS API and the IDL's types),
// and hands them to the robot through VehicleIo (vehicle_io.h: YOUR ROBOT'S I/O GOES HERE; in
// the template a stand-in plant).
//   dnmpc-driver-example --vehicle N [--partition P] [--keystore DIR] [--mode realtime] ...
// Lockstep (simulation benches): the measurement of step 0 once the agent matched, then each
// command for step k is applied and answered with the measurement of step k + 1.
// Real time: step k at the run's start + k T (the leader's dnmpc/run_start): the measurement of
// step k then, each command applied as it arrives and held until the next; the command
// watchdog applies zero thrust when no command came for --command-timeout-s, and says so.
// Exit codes: 0 the agent's run ended (it left), the duration passed or SIGINT/SIGTERM; 1 DDS
// error; 2 bad command line (or a profile without --keystore or --insecure); 3 the agent or the
// run's start not found in time.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "examples/driver/fleet_link.h"
#include "examples/driver/vehicle_io.h"
#include "tools/cli/command_line.h"

namespace {

using dnmpc_driver::FleetLink;
using dnmpc_driver::VehicleIo;
using dnmpc_driver::VehicleStateValues;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
extern "C" void requestStop(int) { g_stop.store(true); }

struct DriverOptions {
  dnmpc_driver::FleetLinkOptions link;
  bool real_time = false;
  double sample_time_s = 0.1;
  std::vector<double> initial_state = {0, 0, 0, 0, 0, 0};
  double duration_s = 0.0;               // real time; 0: until the agent leaves
  std::int64_t start_at_unix_ns = 0;     // real time; 0: the leader's dnmpc/run_start
  double command_timeout_s = 0.5;        // real time watchdog; 0: off
  double discovery_timeout_s = 120.0;
  bool quiet = false;
};

struct Counts {
  std::uint64_t measurements = 0;
  std::uint64_t commands_taken = 0;
  std::uint64_t commands_dropped = 0;
  std::uint64_t watchdog_stops = 0;  // times the watchdog applied zero thrust
};

class Driver {
 public:
  Driver(const DriverOptions& options, VehicleIo* vehicle)
      : options_(options),
        vehicle_(vehicle),
        sample_time_ns_(std::llround(options.sample_time_s * 1e9)),
        link_(options.link) {}

  int run() {
    if (!waitFor([&] { return link_.agentMatched(); },
                 "agent " + std::to_string(options_.link.vehicle_id) +
                     " (dnmpc-agent --id N --external-vehicle, same --domain and --partition)")) {
      return 3;
    }
    say("matched agent " + std::to_string(options_.link.vehicle_id));
    const int code = options_.real_time ? runRealTime() : runLockstep();
    link_.flush(std::chrono::seconds(1));  // the last measurement reaches the agent
    say("done: " + std::to_string(counts_.measurements) + " measurements written, " +
        std::to_string(counts_.commands_taken) + " commands taken, " +
        std::to_string(counts_.commands_dropped) + " dropped, " +
        std::to_string(counts_.watchdog_stops) + " watchdog stops");
    return code;
  }

 private:
  void say(const std::string& message) const {
    if (!options_.quiet) {
      std::fprintf(stderr, "dnmpc-driver-example %d: %s\n", options_.link.vehicle_id,
                   message.c_str());
    }
  }

  template <typename Ready>
  bool waitFor(Ready ready, const std::string& what) {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(options_.discovery_timeout_s));
    while (!ready()) {
      if (g_stop.load()) return false;
      if (Clock::now() > deadline) {
        std::fprintf(stderr, "dnmpc-driver-example: no %s after %g s\n", what.c_str(),
                     options_.discovery_timeout_s);
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  void measure(std::int64_t t_ns) {
    const VehicleStateValues x = vehicle_->readSensors(t_ns);
    dnmpc_idl::VehicleMeasurement measurement;
    measurement.agent_id(options_.link.vehicle_id);
    measurement.stamp_ns(t_ns);
    measurement.state().x_m(x[0]);
    measurement.state().vx_mps(x[1]);
    measurement.state().y_m(x[2]);
    measurement.state().vy_mps(x[3]);
    measurement.state().theta_rad(x[4]);
    measurement.state().omega_radps(x[5]);
    if (link_.writeMeasurement(measurement)) {
      ++counts_.measurements;
    } else {
      say("the measurement of " + std::to_string(t_ns) + " ns could not be written");
    }
  }

  // A command from the network: for this vehicle, finite, and newer than the one in force.
  bool acceptable(const dnmpc_idl::VehicleCommand& command) {
    std::string why;
    if (command.agent_id() != options_.link.vehicle_id) {
      why = "for vehicle " + std::to_string(command.agent_id());
    } else if (!std::isfinite(command.input().right_thrust_n()) ||
               !std::isfinite(command.input().left_thrust_n())) {
      why = "thrust not finite";
    } else if (command.stamp_ns() <= newest_stamp_ns_) {
      why = "not newer than the command in force";
    }
    if (why.empty()) {
      newest_stamp_ns_ = command.stamp_ns();
      ++counts_.commands_taken;
      return true;
    }
    if (++counts_.commands_dropped <= 5) {
      say("dropped a command stamped " + std::to_string(command.stamp_ns()) + " ns: " + why);
    }
    return false;
  }

  int runLockstep() {
    measure(0);
    while (!g_stop.load() && !link_.agentLeft()) {
      for (const auto& command : link_.takeCommands(std::chrono::milliseconds(50))) {
        if (!acceptable(command)) continue;
        vehicle_->applyThrust(command.stamp_ns(), command.input().right_thrust_n(),
                              command.input().left_thrust_n());
        measure(command.stamp_ns() + sample_time_ns_);
      }
    }
    return 0;
  }

  static std::int64_t unixNow_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
  }

  int runRealTime() {
    std::int64_t start_unix_ns = options_.start_at_unix_ns;
    if (start_unix_ns == 0) {
      if (!waitFor([&] { return link_.runStart_unix_ns().has_value(); },
                   "start time from the leader (dnmpc/run_start)")) {
        return g_stop.load() ? 0 : 3;
      }
      start_unix_ns = *link_.runStart_unix_ns();
    }
    const Clock::time_point start =
        Clock::now() + std::chrono::nanoseconds(start_unix_ns - unixNow_ns());
    auto runTime_ns = [&] {
      return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start).count();
    };
    const std::int64_t steps =
        options_.duration_s > 0.0 ? std::llround(options_.duration_s / options_.sample_time_s) : -1;
    const std::int64_t timeout_ns = std::llround(options_.command_timeout_s * 1e9);
    std::int64_t last_command_ns = 0;  // run time of the newest command (or of step 0)
    bool stopped = false;              // the watchdog holds zero thrust
    std::int64_t k = std::max<std::int64_t>(0, (runTime_ns() + sample_time_ns_ - 1) / sample_time_ns_);
    if (k > 0) say("the run started " + std::to_string(runTime_ns() / 1'000'000) + " ms ago");
    last_command_ns = k * sample_time_ns_;
    while (!g_stop.load() && (steps < 0 || k < steps) && !link_.agentLeft()) {
      const std::int64_t tick_ns = k * sample_time_ns_;
      // Until step k: commands as they arrive, and the watchdog.
      while (!g_stop.load()) {
        const std::int64_t now_ns = runTime_ns();
        if (now_ns >= tick_ns) break;
        const auto wait = std::chrono::microseconds(
            std::min<std::int64_t>((tick_ns - now_ns) / 1000 + 1, 2000));
        for (const auto& command : link_.takeCommands(wait)) {
          if (!acceptable(command)) continue;
          const std::int64_t at_ns = std::max<std::int64_t>(runTime_ns(), 0);
          vehicle_->applyThrust(at_ns, command.input().right_thrust_n(),
                                command.input().left_thrust_n());
          last_command_ns = at_ns;
          if (stopped) {
            say("watchdog: a command again at " + seconds(at_ns) + " s; released");
            stopped = false;
          }
        }
        const std::int64_t after_ns = runTime_ns();
        if (timeout_ns > 0 && !stopped && after_ns - last_command_ns > timeout_ns) {
          // The safe action: zero thrust until the next command.
          vehicle_->applyThrust(std::max<std::int64_t>(after_ns, 0), 0.0, 0.0);
          ++counts_.watchdog_stops;
          stopped = true;
          say("watchdog: no command for " + seconds(after_ns - last_command_ns) + " s at " +
              seconds(after_ns) + " s: zero thrust");
        }
      }
      if (g_stop.load()) break;
      measure(tick_ns);
      ++k;
    }
    return 0;
  }

  static std::string seconds(std::int64_t ns) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3f", static_cast<double>(ns) * 1e-9);
    return text;
  }

  DriverOptions options_;
  VehicleIo* vehicle_;
  std::int64_t sample_time_ns_;
  FleetLink link_;
  Counts counts_;
  std::int64_t newest_stamp_ns_ = -1;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dnmpc-driver-example: the template of a vehicle driver (examples/driver/, "
      "docs/vehicle-interface.md): writes vehicle N's measurements on dnmpc/vehicle_measurement "
      "and applies its agent's commands from dnmpc/vehicle_command (plain Fast DDS), with a "
      "stand-in plant where a robot's I/O goes (examples/driver/vehicle_io.h)"};
  DriverOptions options;
  std::string mode = "lockstep";
  app.add_option("--vehicle", options.link.vehicle_id, "the agent id whose vehicle this is")
      ->required()
      ->check(CLI::PositiveNumber);
  app.add_option("--domain", options.link.domain_id, "DDS domain id of the fleet")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--partition", options.link.partition, "DDS partition of the fleet");
  app.add_option("--keystore", options.link.keystore,
                 "DDS Security: authenticate as driver_N of this keystore (dnmpc-keys init)")
      ->check(CLI::ExistingDirectory);
  app.add_flag("--insecure", options.link.insecure,
               "run without --keystore although FASTRTPS_DEFAULT_PROFILES_FILE names a profile "
               "(refused otherwise); a warning says so");
  app.add_option("--mode", mode,
                 "lockstep (answer command k with measurement k + 1) or realtime (measurement k "
                 "at the run's start + k T)")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  app.add_option("--sample-time-s", options.sample_time_s, "T: the scenario's horizon.sample_time_s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--initial-state", options.initial_state,
                 "the stand-in plant's state at step 0: x,vx,y,vy,theta,omega [m, m/s, rad, rad/s]")
      ->delimiter(',')
      ->expected(6);
  app.add_option("--duration-s", options.duration_s,
                 "real time: run this long (default: until the agent leaves)")
      ->check(CLI::PositiveNumber);
  app.add_option("--start-at-unix-ns", options.start_at_unix_ns,
                 "real time: wall time of step 0 (default: the leader's dnmpc/run_start)")
      ->check(CLI::PositiveNumber);
  app.add_option("--command-timeout-s", options.command_timeout_s,
                 "real time: the watchdog applies zero thrust when no command came this long "
                 "(0: off)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--discovery-timeout-s", options.discovery_timeout_s,
                 "give up when the agent (or the run's start) is not found after this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--quiet", options.quiet, "print errors only");
  dnmpc::cli::applyConvention(
      app, "dnmpc-driver-example",
      {"the agent's run ended, the duration passed, or SIGINT/SIGTERM", "DDS error",
       "command line, or a profile (FASTRTPS_DEFAULT_PROFILES_FILE) without --keystore or "
       "--insecure",
       "the agent or the run's start not found in time", ""});
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;
  options.real_time = mode == "realtime";
  options.link.read_run_start = options.real_time && options.start_at_unix_ns == 0;
  std::signal(SIGINT, requestStop);
  std::signal(SIGTERM, requestStop);
  try {
    VehicleStateValues initial{};
    for (std::size_t i = 0; i < initial.size(); ++i) initial[i] = options.initial_state[i];
    // YOUR ROBOT'S I/O: construct your VehicleIo here instead of the stand-in.
    dnmpc_driver::StandInPlant plant(initial, std::llround(options.sample_time_s * 1e9));
    Driver driver(options, &plant);
    return driver.run();
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "dnmpc-driver-example: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "dnmpc-driver-example: %s\n", error.what());
    return 1;
  }
}
