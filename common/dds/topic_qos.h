// Quality of service of every dnmpc topic, chosen here and nowhere else. Every endpoint sets
// its resource limits explicitly: Fast DDS's default max_instances of 10 silently drops keys
// beyond the tenth (FASTDDS-NOTES), which would hide agents 11+ of a formation.
#pragma once

#include <chrono>
#include <cstdint>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace dnmpc {

// Instances (agents) every keyed endpoint has room for: 64 agents with headroom.
inline constexpr std::int32_t kDdsMaxAgents = 128;
// Samples per agent that a reliable, nothing-lost topic may hold unacknowledged.
inline constexpr std::int32_t kDdsReliableDepthPerAgent = 1024;
// Heartbeat period of the reliable topics: a lost sample is repaired within a few ms instead
// of the default 3 s, which would stall lockstep (FASTDDS-NOTES: zero loss at 5 % drop).
inline constexpr std::chrono::milliseconds kDdsHeartbeatPeriod{5};
// Heartbeat period of a real-time agent's step log for the recorder (realTimeStepLogWriterQos),
// which no one waits on in real time: a writer heartbeats every period while a sample is
// unacknowledged, so with 5 ms and a recorder that fell behind (50 agents in real time, both
// cores busy) the recorder got 50 writers' heartbeats every 5 ms, its socket overflowed (half
// of all datagrams dropped), the repairs of what it dropped overflowed it again, and the fleet
// never caught up (50-80 % of steps overran). With 100 ms: 1 100-4 700 datagrams dropped
// instead of about 150 000 in 8 of 9 runs, a fifth of the bytes
// (docs/measurements/2026-12-22-fleet-of-50.md; in the
// ninth 18 000, and the recorder lost agents). With 500 ms a writer heartbeats once per 5 steps
// of T = 0.1 s instead of once per step, and the recorder acknowledges as often: about 16 000
// fewer datagrams in a 50-agent run of 22 s. A lost log is repaired up to 0.5 s later and an
// agent's last one can hold its exit as long (it waits for the acknowledgement). Lockstep keeps 5
// ms: its clock ticks only once every agent's log of the step arrived (agent/daemon_protocol.h), so
// a lost log would stall the fleet.
inline constexpr std::chrono::milliseconds kDdsRealTimeLogHeartbeatPeriod{500};

// Trajectory packets: latest plans per origin. RELIABLE with KEEP_LAST 4 per instance (keyed
// by origin): a newer plan replaces an unacknowledged older one once 4 are newer, so the writer
// never blocks, whoever does not acknowledge, and a recent plan is repaired. Lockstep needs the
// repair (determinism: a plan must not be lost on a busy loopback): its receivers wait for
// each step's packets before the next (agent/daemon_protocol.h), and a writer is at most one
// step ahead of them, so 2 copies of one origin per step are never replaced unreceived (an
// agent waits for acknowledgements before writing a third). A BEST_EFFORT lockstep reader
// would lose plans silently and stall the step; real-time readers are BEST_EFFORT
// (realTimeTrajectoryReaderQos below), the writer RELIABLE for both. VOLATILE: a late joiner
// needs only the next plan.
inline constexpr std::int32_t kTrajectoryWriterDepthPerOrigin = 4;
eprosima::fastdds::dds::DataWriterQos trajectoryWriterQos();
// The reader keeps 4 samples per origin, not 1: relays deliver copies of the same origin
// from several senders at once, and the listener drains the history immediately anyway.
eprosima::fastdds::dds::DataReaderQos trajectoryReaderQos();
// The same reader BEST_EFFORT (PlanDelivery::kBestEffort, real time): it matches the RELIABLE
// writer, which then sends it each plan once, with no heartbeat to answer and no repair. In a
// 50-agent real-time run (2 cores) that took the datagrams from about 180 000 to 115 000 and
// the overruns from 5 s on from 0.6-1.9 % to 0.04-0.2 % (docs/measurements/
// 2026-12-22-fleet-of-50.md).
eprosima::fastdds::dds::DataReaderQos realTimeTrajectoryReaderQos();

// Vehicle states: latest states per vehicle (keyed by agent). RELIABLE with KEEP_LAST 2 per
// instance: a state is repaired while it is among the two newest, which is all a consumer
// uses (AgentCore::sense keeps the newest two, a step the newest stamped before it), and the
// writer never blocks; in lockstep a writer is at most one step ahead of the receivers waiting
// for its state, so no state is ever replaced unreceived there. VOLATILE: a late joiner needs
// only the next state.
eprosima::fastdds::dds::DataWriterQos vehicleStateWriterQos();
eprosima::fastdds::dds::DataReaderQos vehicleStateReaderQos();

// Mission: RELIABLE + TRANSIENT_LOCAL, KEEP_LAST 1: published once, late joiners get it.
eprosima::fastdds::dds::DataWriterQos missionWriterQos();
eprosima::fastdds::dds::DataReaderQos missionReaderQos();

// Resume points (real-time rejoin): RELIABLE + TRANSIENT_LOCAL, KEEP_LAST 1 per agent.
eprosima::fastdds::dds::DataWriterQos resumePointWriterQos();
eprosima::fastdds::dds::DataReaderQos resumePointReaderQos();

// Lockstep clock ticks and step-done reports: RELIABLE, KEEP_LAST 1024 per instance, short
// heartbeat; lockstep must not lose a tick or a report (it would wait forever), and the clock
// is never more than one tick ahead of an agent. KEEP_LAST, not KEEP_ALL: a matched reader that
// never acknowledges (a stranger's) would otherwise fill the history and block the writer.
eprosima::fastdds::dds::DataWriterQos lockstepWriterQos();
eprosima::fastdds::dds::DataReaderQos lockstepReaderQos();

// Agent step reports for the recorder: RELIABLE, KEEP_LAST 1024 per agent: nothing is lost
// unless the recorder falls 1024 steps behind, and a matched reader that never acknowledges (a
// stranger's) cannot fill the history and block the agents, as it could with KEEP_ALL.
eprosima::fastdds::dds::DataWriterQos stepReportWriterQos();
// The same with kDdsRealTimeLogHeartbeatPeriod: a real-time agent's step log.
eprosima::fastdds::dds::DataWriterQos realTimeStepLogWriterQos();
eprosima::fastdds::dds::DataReaderQos stepReportReaderQos();

}  // namespace dnmpc
