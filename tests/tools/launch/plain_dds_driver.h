// A vehicle driver as a user would write one for a real vehicle: the plain Fast DDS API and
// the types fastddsgen generates from idl/dnmpc.idl, none of the project's DDS code. It writes
// measurements on dnmpc/vehicle_measurement and reads commands on dnmpc/vehicle_command with
// the QoS docs/vehicle-interface.md asks for (reliable, volatile, keep last 2 per vehicle).
// Network safety: UDPv4 on 127.0.0.1 only, unicast initial peers, no multicast locator.
#pragma once

#include <chrono>
#include <vector>

#include "idl/dnmpc.h"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DataWriter;
class DataReader;
}  // namespace eprosima::fastdds::dds

namespace dnmpc::testing {

class PlainDdsDriver {
 public:
  // partition: the vehicle's own, "RUN_PARTITION/vehicle_ID" (docs/vehicle-interface.md).
  PlainDdsDriver(int domain_id, const std::string& partition);
  ~PlainDdsDriver();
  PlainDdsDriver(const PlainDdsDriver&) = delete;
  PlainDdsDriver& operator=(const PlainDdsDriver&) = delete;

  int measurementReaders() const;  // matched
  int commandWriters() const;      // matched
  bool writeMeasurement(const dnmpc_idl::VehicleMeasurement& measurement);
  // Waits up to `timeout` for commands; returns those taken (possibly none).
  std::vector<dnmpc_idl::VehicleCommand> takeCommands(std::chrono::milliseconds timeout);

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::DataWriter* measurement_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* command_reader_ = nullptr;
};

}  // namespace dnmpc::testing
