#include "common/dds/sender_filter.h"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <cstring>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <string>

namespace dnmpc {
namespace {

using eprosima::fastdds::dds::IContentFilter;
using eprosima::fastdds::dds::IContentFilterFactory;
using eprosima::fastdds::dds::TopicDataType;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

// CDR encapsulation identifiers (RTPS 2.3, 10.2): plain CDR big and little endian.
constexpr unsigned char kCdrBigEndian = 0x00;
constexpr unsigned char kCdrLittleEndian = 0x01;
constexpr std::uint32_t kEncapsulationBytes = 4;
constexpr std::uint32_t kSenderOffset = kEncapsulationBytes + 4;  // after origin_id

class SenderFilter final : public IContentFilter {
 public:
  explicit SenderFilter(std::vector<std::int32_t> sorted_ids) : ids_(std::move(sorted_ids)) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& /*sample_info*/,
                const GUID_t& /*reader_guid*/) const override {
    return senderIsAmong(payload.data, payload.length, ids_);
  }

 private:
  std::vector<std::int32_t> ids_;
};

class SenderFilterFactory final : public IContentFilterFactory {
 public:
  ReturnCode create_content_filter(const char* filter_class_name, const char* type_name,
                                   const TopicDataType* /*data_type*/,
                                   const char* filter_expression,
                                   const ParameterSeq& filter_parameters,
                                   IContentFilter*& filter_instance) override {
    if (filter_class_name == nullptr || std::strcmp(filter_class_name, kSenderFilterClass) != 0 ||
        type_name == nullptr || std::string(type_name) != "dnmpc_idl::TrajectoryPacket") {
      return ReturnCode::RETCODE_BAD_PARAMETER;
    }
    // Fast DDS calls again with a null expression when only the parameters change.
    if (filter_expression != nullptr &&
        std::strcmp(filter_expression, kSenderFilterExpression) != 0) {
      return ReturnCode::RETCODE_BAD_PARAMETER;
    }
    std::vector<std::int32_t> ids;
    for (eprosima::fastdds::dds::LoanableCollection::size_type i = 0;
         i < filter_parameters.length(); ++i) {
      const char* text = filter_parameters[i];
      if (text == nullptr) return ReturnCode::RETCODE_BAD_PARAMETER;
      std::size_t used = 0;
      long value = 0;
      try {
        value = std::stol(text, &used);
      } catch (const std::exception&) {
        return ReturnCode::RETCODE_BAD_PARAMETER;
      }
      if (text[used] != '\0' || value < INT32_MIN || value > INT32_MAX) {
        return ReturnCode::RETCODE_BAD_PARAMETER;
      }
      ids.push_back(static_cast<std::int32_t>(value));
    }
    std::sort(ids.begin(), ids.end());
    delete_content_filter(filter_class_name, filter_instance);
    filter_instance = new SenderFilter(std::move(ids));
    return ReturnCode::RETCODE_OK;
  }

  ReturnCode delete_content_filter(const char* /*filter_class_name*/,
                                   IContentFilter* filter_instance) override {
    delete static_cast<SenderFilter*>(filter_instance);
    return ReturnCode::RETCODE_OK;
  }
};

}  // namespace

IContentFilterFactory& senderFilterFactory() {
  static SenderFilterFactory factory;
  return factory;
}

bool senderIsAmong(const unsigned char* data, std::uint32_t length,
                   const std::vector<std::int32_t>& sorted_ids) {
  if (data == nullptr || length < kSenderOffset + 4 || data[0] != 0x00 ||
      (data[1] != kCdrBigEndian && data[1] != kCdrLittleEndian)) {
    return false;
  }
  const unsigned char* field = data + kSenderOffset;
  std::uint32_t bits = 0;
  if (data[1] == kCdrLittleEndian) {
    bits = static_cast<std::uint32_t>(field[0]) | static_cast<std::uint32_t>(field[1]) << 8 |
           static_cast<std::uint32_t>(field[2]) << 16 | static_cast<std::uint32_t>(field[3]) << 24;
  } else {
    bits = static_cast<std::uint32_t>(field[3]) | static_cast<std::uint32_t>(field[2]) << 8 |
           static_cast<std::uint32_t>(field[1]) << 16 | static_cast<std::uint32_t>(field[0]) << 24;
  }
  std::int32_t sender = 0;
  std::memcpy(&sender, &bits, sizeof sender);
  return std::binary_search(sorted_ids.begin(), sorted_ids.end(), sender);
}

}  // namespace dnmpc
