// The driver's side of the vehicle interface (docs/vehicle-interface.md), written with the
// plain Fast DDS API and the types fastddsgen generates from idl/dnmpc.idl, and nothing else of
// the project, so that it can be copied into a robot's code base as it is.
//
// One participant on the fleet's domain. Vehicle N's two topics travel in its own partition,
// "<fleet partition>/vehicle_N" ("vehicle_N" when the fleet uses the default partition):
//   dnmpc/vehicle_measurement  written here, read by agent N
//   dnmpc/vehicle_command      written by agent N, read here
// both reliable, volatile, keep last 2. Real time also reads the run's start,
//   dnmpc/run_start            written by the leader, in the fleet's partition: reliable,
//                              transient local, keep last 1
// With a keystore (dnmpc-keys init) the participant authenticates as driver_N, whose signed
// permissions allow exactly these endpoints. Transport: the Fast DDS profile named by
// FASTRTPS_DEFAULT_PROFILES_FILE (dnmpc-profile writes one per host), else UDPv4 on 127.0.0.1
// only with unicast peers, so that nothing leaves the machine by default. With a profile and
// no keystore it refuses to start (std::invalid_argument) unless told it may (insecure), as
// the fleet's programs do off loopback (docs/security.md).
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "idl/dnmpc.h"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DataWriter;
class DataReader;
}  // namespace eprosima::fastdds::dds

namespace dnmpc_driver {

struct FleetLinkOptions {
  int domain_id = 0;
  std::string partition;    // the fleet's (dnmpc-agent --partition); empty: the default
  int vehicle_id = 0;       // the agent whose vehicle this is
  std::string keystore;     // empty: no DDS Security
  // With a profile (a network beyond loopback, as the template assumes) and no keystore the
  // link refuses to start unless this is set, and then warns.
  bool insecure = false;
  bool read_run_start = false;  // real time: read dnmpc/run_start
};

class FleetLink {
 public:
  // Throws std::runtime_error naming what Fast DDS refused (with a keystore, usually a
  // keystore made for another fleet or without driver identities).
  explicit FleetLink(const FleetLinkOptions& options);
  ~FleetLink();
  FleetLink(const FleetLink&) = delete;
  FleetLink& operator=(const FleetLink&) = delete;

  // The vehicle partition this link uses.
  static std::string vehiclePartition(const std::string& partition, int vehicle_id);

  // True once the agent's measurement reader and command writer matched.
  bool agentMatched() const;
  // True once the agent matched and left again (its run is over).
  bool agentLeft();

  bool writeMeasurement(const dnmpc_idl::VehicleMeasurement& measurement);
  // Waits up to `timeout` until the agent acknowledged every measurement (before leaving).
  void flush(std::chrono::milliseconds timeout);
  // Commands received, waiting up to `timeout` for the first; possibly none.
  std::vector<dnmpc_idl::VehicleCommand> takeCommands(std::chrono::microseconds timeout);
  // The run's start (wall time of step 0, ns since the Unix epoch) once the leader sent it.
  std::optional<std::int64_t> runStart_unix_ns();

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::DataWriter* measurement_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* command_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* start_reader_ = nullptr;
  bool matched_once_ = false;
  std::optional<std::int64_t> start_unix_ns_;
};

}  // namespace dnmpc_driver
