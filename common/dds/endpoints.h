// Typed DDS endpoints for the core message types: DdsWriter<Message> converts with toIdl and
// writes, DdsReader<Message> takes every sample in its listener, converts with fromIdl and
// queues it for the caller. Topic name, IDL type and QoS come from TopicTraits<Message>.
// Both can wait, with a timeout, for matched endpoints and report how many matched.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/conversions.h"
#include "common/dds/dds_error.h"
#include "common/dds/participant.h"
#include "common/dds/topic_traits.h"

namespace dnmpc {

// A count of matched remote endpoints, updated from a listener, awaited from user threads.
class MatchedCount {
 public:
  void set(int count) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      count_ = count;
    }
    changed_.notify_all();
  }
  int get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  // Returns the count once it reaches `expected` or when the timeout passes.
  int waitForAtLeast(int expected, std::chrono::nanoseconds timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, timeout, [&] { return count_ >= expected; });
    return count_;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int count_ = 0;
};

inline eprosima::fastrtps::Duration_t toDdsDuration(std::chrono::nanoseconds duration) {
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(duration);
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(seconds.count()),
                                        static_cast<std::uint32_t>((duration - seconds).count()));
}

// Serialized size of a message as DDS puts it on the wire: the CDR payload including its
// 4-byte encapsulation header (RTPS headers come on top).
template <typename Message>
std::uint32_t serializedSizeBytes(const Message& message) {
  typename TopicTraits<Message>::IdlType idl;
  toIdl(message, &idl);
  typename TopicTraits<Message>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&idl)());
  if (!type.serialize(&idl, &payload)) {
    throw DdsError(std::string("could not serialize a ") + TopicTraits<Message>::kTopicName +
                   " sample");
  }
  return payload.length;
}

template <typename Message>
class DdsWriter {
 public:
  explicit DdsWriter(DdsParticipant& participant)
      : DdsWriter(participant, TopicTraits<Message>::writerQos()) {}

  // On `publisher` (null: the participant's own, in its partition), e.g. one of
  // DdsParticipant::publisherIn.
  DdsWriter(DdsParticipant& participant, const eprosima::fastdds::dds::DataWriterQos& qos,
            eprosima::fastdds::dds::Publisher* publisher = nullptr)
      : participant_(participant),
        publisher_(publisher != nullptr ? publisher : participant.publisher()),
        listener_(&matched_readers_) {
    eprosima::fastdds::dds::Topic* topic =
        participant.topic(TopicTraits<Message>::kTopicName, makeTypeSupport<Message>());
    writer_ = publisher_->create_datawriter(topic, qos, &listener_);
    if (writer_ == nullptr) {
      throw DdsError("Fast DDS refused to create a writer on topic '" +
                     std::string(TopicTraits<Message>::kTopicName) + "' of participant '" +
                     participant.options().name + "' (inconsistent QoS?)");
    }
    participant_.addEndpoint();
  }

  ~DdsWriter() {
    publisher_->delete_datawriter(writer_);
    participant_.removeEndpoint();
  }

  DdsWriter(const DdsWriter&) = delete;
  DdsWriter& operator=(const DdsWriter&) = delete;

  // Converts and writes; false when Fast DDS refused (e.g. a full KEEP_ALL history that
  // stayed full for max_blocking_time). Thread-safe.
  bool write(const Message& message) {
    std::lock_guard<std::mutex> lock(sample_mutex_);
    toIdl(message, &sample_);
    return writer_->write(&sample_);
  }

  int matchedReaderCount() const { return matched_readers_.get(); }
  // Blocks until `expected` readers matched or the timeout passed; returns how many did.
  int waitForMatchedReaders(int expected, std::chrono::nanoseconds timeout) const {
    return matched_readers_.waitForAtLeast(expected, timeout);
  }
  // Reliable topics: true once every matched reader acknowledged everything written.
  bool waitForAcknowledgments(std::chrono::nanoseconds timeout) {
    return writer_->wait_for_acknowledgments(toDdsDuration(timeout)) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  eprosima::fastdds::dds::DataWriter* get() const { return writer_; }

 private:
  class Listener : public eprosima::fastdds::dds::DataWriterListener {
   public:
    explicit Listener(MatchedCount* matched) : matched_(matched) {}
    void on_publication_matched(
        eprosima::fastdds::dds::DataWriter* /*writer*/,
        const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
      matched_->set(status.current_count);
    }

   private:
    MatchedCount* matched_;
  };

  DdsParticipant& participant_;
  eprosima::fastdds::dds::Publisher* publisher_;
  MatchedCount matched_readers_;
  Listener listener_;  // outlives writer_: the destructor deletes writer_ first
  std::mutex sample_mutex_;
  typename TopicTraits<Message>::IdlType sample_;  // reused: write() allocates nothing
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

// A content filter for a reader: DDS-SQL, e.g. expression "sender_id = %0 OR sender_id = %1"
// with parameters {"2", "3"} (field names are the IDL member names), or, with filter_class
// set, a filter class registered on every DdsParticipant (common/dds/sender_filter.h).
struct ContentFilter {
  std::string topic_name;               // unique per participant
  std::string expression;               // DDS-SQL over the IDL fields, or the class's
  std::vector<std::string> parameters;  // values for %0, %1, ... (Fast DDS allows 100)
  std::string filter_class;             // empty: Fast DDS's DDS-SQL filter
};

template <typename Message>
class DdsReader {
 public:
  // Messages beyond this many, not yet taken, are dropped and counted.
  static constexpr std::size_t kMaxQueuedMessages = 4096;

  explicit DdsReader(DdsParticipant& participant,
                     const std::optional<ContentFilter>& filter = std::nullopt)
      : DdsReader(participant, TopicTraits<Message>::readerQos(), filter) {}

  // On `subscriber` (null: the participant's own, in its partition), e.g. one of
  // DdsParticipant::subscriberIn.
  DdsReader(DdsParticipant& participant, const eprosima::fastdds::dds::DataReaderQos& qos,
            const std::optional<ContentFilter>& filter = std::nullopt,
            eprosima::fastdds::dds::Subscriber* subscriber = nullptr)
      : participant_(participant),
        subscriber_(subscriber != nullptr ? subscriber : participant.subscriber()),
        listener_(this) {
    eprosima::fastdds::dds::Topic* topic =
        participant.topic(TopicTraits<Message>::kTopicName, makeTypeSupport<Message>());
    eprosima::fastdds::dds::TopicDescription* description = topic;
    if (filter.has_value()) {
      filtered_topic_ = participant.createContentFilteredTopic(
          filter->topic_name, topic, filter->expression, filter->parameters,
          filter->filter_class);
      description = filtered_topic_;
    }
    reader_ = subscriber_->create_datareader(description, qos, &listener_);
    if (reader_ == nullptr) {
      if (filtered_topic_ != nullptr) participant.deleteContentFilteredTopic(filtered_topic_);
      throw DdsError("Fast DDS refused to create a reader on topic '" +
                     std::string(TopicTraits<Message>::kTopicName) + "' of participant '" +
                     participant.options().name + "' (inconsistent QoS?)");
    }
    participant_.addEndpoint();
  }

  ~DdsReader() {
    subscriber_->delete_datareader(reader_);
    if (filtered_topic_ != nullptr) participant_.deleteContentFilteredTopic(filtered_topic_);
    participant_.removeEndpoint();
  }

  DdsReader(const DdsReader&) = delete;
  DdsReader& operator=(const DdsReader&) = delete;

  // Appends the messages received since the last call, oldest first; never blocks.
  void take(std::vector<Message>* messages) {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    for (std::size_t i = 0; i < queued_count_; ++i) messages->push_back(std::move(queue_[i]));
    queued_count_ = 0;
  }

  // Blocks until a message is queued or the timeout passes; true when one is queued.
  bool waitForMessages(std::chrono::nanoseconds timeout) const {
    std::unique_lock<std::mutex> lock(queue_mutex_);
    return queue_changed_.wait_for(lock, timeout, [&] { return queued_count_ > 0; });
  }

  std::uint64_t droppedCount() const {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    return dropped_count_;
  }

  int matchedWriterCount() const { return matched_writers_.get(); }
  // Blocks until `expected` writers matched or the timeout passed; returns how many did. A
  // filtered reader matches every writer of the topic: the filter acts on samples.
  int waitForMatchedWriters(int expected, std::chrono::nanoseconds timeout) const {
    return matched_writers_.waitForAtLeast(expected, timeout);
  }

  eprosima::fastdds::dds::DataReader* get() const { return reader_; }

 private:
  // Runs on Fast DDS threads: takes and converts under the queue lock, nothing else (no
  // entity is created or deleted here).
  class Listener : public eprosima::fastdds::dds::DataReaderListener {
   public:
    explicit Listener(DdsReader* owner) : owner_(owner) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      owner_->takeAvailable(reader);
    }
    void on_subscription_matched(
        eprosima::fastdds::dds::DataReader* /*reader*/,
        const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
      owner_->matched_writers_.set(status.current_count);
    }

   private:
    DdsReader* owner_;
  };

  void takeAvailable(eprosima::fastdds::dds::DataReader* reader) {
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(&sample_, &info) ==
             eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;  // instance state changes carry no sample
        if (queued_count_ >= kMaxQueuedMessages) {
          ++dropped_count_;
          continue;
        }
        // Slots are reused; take() moves their buffers out to the caller.
        if (queue_.size() == queued_count_) queue_.emplace_back();
        fromIdl(sample_, &queue_[queued_count_++]);
      }
    }
    queue_changed_.notify_all();
  }

  DdsParticipant& participant_;
  eprosima::fastdds::dds::Subscriber* subscriber_;
  MatchedCount matched_writers_;
  Listener listener_;  // outlives reader_: the destructor deletes reader_ first
  mutable std::mutex queue_mutex_;
  mutable std::condition_variable queue_changed_;
  typename TopicTraits<Message>::IdlType sample_;  // taken into under queue_mutex_
  std::vector<Message> queue_;                     // slots [0, queued_count_) are pending
  std::size_t queued_count_ = 0;
  std::uint64_t dropped_count_ = 0;
  eprosima::fastdds::dds::ContentFilteredTopic* filtered_topic_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace dnmpc
