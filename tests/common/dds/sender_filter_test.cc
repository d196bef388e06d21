// The plan readers' content filter decides on the serialised bytes: the sender_id of a plan
// serialised by the generated type support, in either byte order; anything too short or not
// plain CDR is not kept.
#include "common/dds/sender_filter.h"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <vector>

#include "idl/dnmpcPubSubTypes.h"

namespace dnmpc {
namespace {

std::vector<unsigned char> serialisedPlan(std::int32_t origin, std::int32_t sender) {
  dnmpc_idl::TrajectoryPacket packet;
  packet.origin_id(origin);
  packet.sender_id(sender);
  packet.hop_count(origin == sender ? 0 : 1);
  packet.payload(std::vector<float>(40, 1.5F));
  dnmpc_idl::TrajectoryPacketPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&packet)());
  EXPECT_TRUE(type.serialize(&packet, &payload));
  return std::vector<unsigned char>(payload.data, payload.data + payload.length);
}

TEST(SenderFilter, KeepsExactlyThePlansSentByTheListedSenders) {
  const std::vector<std::int32_t> in_neighbours = {2, 3, 17};
  for (std::int32_t sender : {1, 2, 3, 4, 16, 17, 18, -3}) {
    const std::vector<unsigned char> bytes = serialisedPlan(1, sender);
    const bool listed = sender == 2 || sender == 3 || sender == 17;
    EXPECT_EQ(senderIsAmong(bytes.data(), static_cast<std::uint32_t>(bytes.size()), in_neighbours),
              listed)
        << "sender " << sender;
  }
  // The origin does not matter, only who sent the copy.
  const std::vector<unsigned char> relayed = serialisedPlan(9, 3);
  EXPECT_TRUE(
      senderIsAmong(relayed.data(), static_cast<std::uint32_t>(relayed.size()), in_neighbours));
}

TEST(SenderFilter, ReadsBigEndianCdrAndRefusesWhatIsNotAPlan) {
  // Big endian: encapsulation 0x0000, then origin_id and sender_id most significant byte first.
  const std::vector<unsigned char> big = {0x00, 0x00, 0x00, 0x00, 0, 0, 0, 1, 0, 0, 0, 3, 0, 0};
  EXPECT_TRUE(senderIsAmong(big.data(), static_cast<std::uint32_t>(big.size()), {3}));
  EXPECT_FALSE(senderIsAmong(big.data(), static_cast<std::uint32_t>(big.size()), {1}));
  // Too short for sender_id, a parameter-list or XCDR2 encapsulation, no data at all.
  EXPECT_FALSE(senderIsAmong(big.data(), 11, {3}));
  std::vector<unsigned char> parameter_list = big;
  parameter_list[1] = 0x02;
  EXPECT_FALSE(
      senderIsAmong(parameter_list.data(), static_cast<std::uint32_t>(parameter_list.size()), {3}));
  std::vector<unsigned char> xcdr2 = big;
  xcdr2[1] = 0x07;
  EXPECT_FALSE(senderIsAmong(xcdr2.data(), static_cast<std::uint32_t>(xcdr2.size()), {3}));
  EXPECT_FALSE(senderIsAmong(nullptr, 0, {3}));
}

TEST(SenderFilter, TheFactoryRefusesOtherTypesExpressionsAndParameters) {
  auto& factory = senderFilterFactory();
  eprosima::fastdds::dds::IContentFilter* filter = nullptr;
  const char* ids[] = {"2", "x3"};
  eprosima::fastdds::dds::LoanableSequence<const char*> good;
  good.length(1);
  good[0] = ids[0];
  using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
  EXPECT_EQ(factory.create_content_filter(kSenderFilterClass, "dnmpc_idl::ClockTick", nullptr,
                                          kSenderFilterExpression, good, filter),
            ReturnCode::RETCODE_BAD_PARAMETER);
  EXPECT_EQ(factory.create_content_filter(kSenderFilterClass, "dnmpc_idl::TrajectoryPacket",
                                          nullptr, "sender_id = %0", good, filter),
            ReturnCode::RETCODE_BAD_PARAMETER);
  eprosima::fastdds::dds::LoanableSequence<const char*> bad;
  bad.length(1);
  bad[0] = ids[1];
  EXPECT_EQ(factory.create_content_filter(kSenderFilterClass, "dnmpc_idl::TrajectoryPacket",
                                          nullptr, kSenderFilterExpression, bad, filter),
            ReturnCode::RETCODE_BAD_PARAMETER);
  EXPECT_EQ(filter, nullptr);
  ASSERT_EQ(factory.create_content_filter(kSenderFilterClass, "dnmpc_idl::TrajectoryPacket",
                                          nullptr, kSenderFilterExpression, good, filter),
            ReturnCode::RETCODE_OK);
  ASSERT_NE(filter, nullptr);
  EXPECT_EQ(factory.delete_content_filter(kSenderFilterClass, filter), ReturnCode::RETCODE_OK);
}

}  // namespace
}  // namespace dnmpc
