// An outsider on the domain, written with the plain Fast DDS API and the types fastddsgen
// generates from idl/dnmpc.idl, as anybody with the IDL could: none of the project's DDS code
// (participant, QoS, conversions). It joins a run's partition with stock endpoint QoS (reliable,
// volatile), reads the genuine plans and writes forged plans and clock ticks.
// Network safety: UDPv4 on 127.0.0.1 only, unicast initial peers, no multicast locator.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "idl/dnmpc.h"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Publisher;
class Subscriber;
class Topic;
class DataWriter;
class DataReader;
}  // namespace eprosima::fastdds::dds

namespace dnmpc::testing {

class PlainDdsIntruder {
 public:
  // security_properties: Fast DDS's dds.sec.* participant properties (a certified insider,
  // e.g. with a fleet agent's identity); empty: an outsider without security. An insider
  // whose permissions do not allow clock ticks has no tick writer (tickReaders() 0,
  // writeTick() false).
  PlainDdsIntruder(int domain_id, const std::string& partition,
                   const std::vector<std::pair<std::string, std::string>>& security_properties = {},
                   const std::string& name = "intruder");
  ~PlainDdsIntruder();
  PlainDdsIntruder(const PlainDdsIntruder&) = delete;
  PlainDdsIntruder& operator=(const PlainDdsIntruder&) = delete;

  // Readers matched by the plan writer and the tick writer.
  int planReaders() const;
  int tickReaders() const;
  // Takes what arrived; returns the newest genuine plan sent by its origin (hop 0), if any.
  std::optional<dnmpc_idl::TrajectoryPacket> newestDirectPlan(int origin_id);

  bool writePlan(dnmpc_idl::TrajectoryPacket packet);
  bool writeTick(const dnmpc_idl::ClockTick& tick);
  // A mission request as dnmpc-mission would send it (its writer is transient local, as the
  // leader's reader asks); false without permission (an insider whose role has none).
  bool writeMissionRequest(const dnmpc_idl::MissionRequest& request);
  int missionRequestReaders() const;

  // A reader on every dnmpc topic that never acknowledges: reliable, KEEP_ALL with room for
  // one sample, never taken, so its history is full after the first sample and every later
  // one stays unacknowledged for as long as the intruder lives.
  void addStubbornReaders();
  // Writers the stubborn readers matched, summed over the topics.
  int stubbornMatches() const;

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::Topic* plan_topic_ = nullptr;
  eprosima::fastdds::dds::Topic* tick_topic_ = nullptr;
  eprosima::fastdds::dds::DataWriter* plan_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* tick_writer_ = nullptr;
  eprosima::fastdds::dds::Topic* request_topic_ = nullptr;
  eprosima::fastdds::dds::DataWriter* request_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* plan_reader_ = nullptr;
  std::map<int, dnmpc_idl::TrajectoryPacket> newest_;
  std::vector<eprosima::fastdds::dds::DataReader*> stubborn_readers_;
};

}  // namespace dnmpc::testing
