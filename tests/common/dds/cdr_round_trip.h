// A core message serialised and deserialised through the generated CDR code, as the wire does
// (conversions and step-log tests).
#pragma once

#include <gtest/gtest.h>

#include "common/dds/conversions.h"
#include "common/dds/endpoints.h"

namespace dnmpc::testing {

template <typename Message>
Message throughCdr(const Message& message) {
  typename TopicTraits<Message>::IdlType sent;
  toIdl(message, &sent);
  typename TopicTraits<Message>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sent)());
  EXPECT_TRUE(type.serialize(&sent, &payload));
  typename TopicTraits<Message>::IdlType received;
  EXPECT_TRUE(type.deserialize(&payload, &received));
  Message result;
  fromIdl(received, &result);
  return result;
}

}  // namespace dnmpc::testing
