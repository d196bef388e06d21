// A content filter for the plan readers that reads one field of the serialised sample instead
// of deserialising it. Fast DDS 2.9's DDS-SQL filter turns every received sample into a
// DynamicData to evaluate "sender_id = %0 OR ...", and building its members throws and catches
// std::invalid_argument per member: with 50 agents every agent evaluated 50 agents' plans per
// step that way, and unwinding was a quarter of the fleet's CPU (perf,
// docs/measurements/2026-12-22-fleet-of-50.md).
// This filter keeps exactly the samples the SQL filter kept (sender_id among the parameters),
// reader-side as before, before the sample enters the reader's history.
#pragma once

#include <cstdint>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>
#include <vector>

namespace dnmpc {

// The filter class registered on every DdsParticipant; its expression must be "sender_id" and
// its parameters the sender ids kept (decimal).
inline constexpr const char* kSenderFilterClass = "DNMPC_SENDER_IN";
inline constexpr const char* kSenderFilterExpression = "sender_id";

// The factory DdsParticipant registers (stateless, lives for the process).
eprosima::fastdds::dds::IContentFilterFactory& senderFilterFactory();

// The decision itself, on a serialised TrajectoryPacket (CDR encapsulation header, then
// origin_id and sender_id as 32-bit integers): true when sender_id is in `sorted_ids`. A
// payload too short for the two fields, or with an encapsulation other than plain CDR, is not
// kept.
bool senderIsAmong(const unsigned char* data, std::uint32_t length,
                   const std::vector<std::int32_t>& sorted_ids);

}  // namespace dnmpc
