// A small JSON value for the report's files (metrics.json, plot_info.json) and for reading them
// back in tests: null, bool, number, string, array and object with keys kept in insertion
// order. Non-finite numbers are written as null (JSON has no NaN).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dnmpc::report {

class JsonValue {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };

  JsonValue() = default;  // null
  JsonValue(std::nullptr_t) {}
  JsonValue(bool value) : type_(Type::kBool), bool_(value) {}
  JsonValue(double value) : type_(Type::kNumber), number_(value) {}
  JsonValue(int value) : JsonValue(static_cast<double>(value)) {}
  JsonValue(std::int64_t value) : JsonValue(static_cast<double>(value)) {}
  JsonValue(const char* value) : type_(Type::kString), string_(value) {}
  JsonValue(std::string value) : type_(Type::kString), string_(std::move(value)) {}

  static JsonValue array() {
    JsonValue v;
    v.type_ = Type::kArray;
    return v;
  }
  static JsonValue object() {
    JsonValue v;
    v.type_ = Type::kObject;
    return v;
  }
  template <typename T>
  static JsonValue arrayOf(const std::vector<T>& values) {
    JsonValue v = array();
    for (const T& x : values) v.push(JsonValue(x));
    return v;
  }

  Type type() const { return type_; }
  bool isNull() const { return type_ == Type::kNull; }
  bool isNumber() const { return type_ == Type::kNumber; }
  bool isObject() const { return type_ == Type::kObject; }
  bool isArray() const { return type_ == Type::kArray; }
  bool asBool() const;
  double asNumber() const;  // throws std::logic_error for another type
  const std::string& asString() const;

  // Arrays.
  void push(JsonValue value);
  std::size_t size() const;  // elements or members
  const JsonValue& operator[](std::size_t index) const;

  // Objects: set replaces an existing key in place.
  void set(const std::string& key, JsonValue value);
  bool contains(const std::string& key) const;
  const JsonValue& at(const std::string& key) const;  // throws std::out_of_range naming the key
  const std::vector<std::pair<std::string, JsonValue>>& members() const { return members_; }

  // Pretty-printed with two-space indentation; numbers with 12 significant digits.
  std::string dump(int indent = 2) const;

 private:
  void dumpTo(std::string* out, int indent, int depth) const;

  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<JsonValue> elements_;
  std::vector<std::pair<std::string, JsonValue>> members_;
};

// Parses a JSON document; throws std::invalid_argument with "source:line:column: detail".
JsonValue parseJson(const std::string& text, const std::string& source_name = "json");

}  // namespace dnmpc::report
