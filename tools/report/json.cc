#include "tools/report/json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace dnmpc::report {

bool JsonValue::asBool() const {
  if (type_ != Type::kBool) throw std::logic_error("JSON value is not a bool");
  return bool_;
}

double JsonValue::asNumber() const {
  if (type_ != Type::kNumber) throw std::logic_error("JSON value is not a number");
  return number_;
}

const std::string& JsonValue::asString() const {
  if (type_ != Type::kString) throw std::logic_error("JSON value is not a string");
  return string_;
}

void JsonValue::push(JsonValue value) {
  if (type_ != Type::kArray) throw std::logic_error("JSON push on a value that is not an array");
  elements_.push_back(std::move(value));
}

std::size_t JsonValue::size() const {
  return type_ == Type::kArray ? elements_.size() : members_.size();
}

const JsonValue& JsonValue::operator[](std::size_t index) const {
  if (type_ != Type::kArray || index >= elements_.size()) {
    throw std::out_of_range("JSON array index " + std::to_string(index) + " out of range");
  }
  return elements_[index];
}

void JsonValue::set(const std::string& key, JsonValue value) {
  if (type_ != Type::kObject) throw std::logic_error("JSON set on a value that is not an object");
  for (auto& member : members_) {
    if (member.first == key) {
      member.second = std::move(value);
      return;
    }
  }
  members_.emplace_back(key, std::move(value));
}

bool JsonValue::contains(const std::string& key) const {
  for (const auto& member : members_) {
    if (member.first == key) return true;
  }
  return false;
}

const JsonValue& JsonValue::at(const std::string& key) const {
  for (const auto& member : members_) {
    if (member.first == key) return member.second;
  }
  throw std::out_of_range("JSON object has no key '" + key + "'");
}

namespace {

void appendString(std::string* out, const std::string& text) {
  out->push_back('"');
  for (char ch : text) {
    switch (ch) {
      case '"':
        *out += "\\\"";
        break;
      case '\\':
        *out += "\\\\";
        break;
      case '\n':
        *out += "\\n";
        break;
      case '\t':
        *out += "\\t";
        break;
      case '\r':
        *out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", ch);
          *out += buffer;
        } else {
          out->push_back(ch);
        }
    }
  }
  out->push_back('"');
}

void newline(std::string* out, int indent, int depth) {
  if (indent <= 0) return;
  out->push_back('\n');
  out->append(static_cast<std::size_t>(indent * depth), ' ');
}

}  // namespace

void JsonValue::dumpTo(std::string* out, int indent, int depth) const {
  switch (type_) {
    case Type::kNull:
      *out += "null";
      return;
    case Type::kBool:
      *out += bool_ ? "true" : "false";
      return;
    case Type::kNumber: {
      if (!std::isfinite(number_)) {
        *out += "null";
        return;
      }
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.12g", number_);
      *out += buffer;
      return;
    }
    case Type::kString:
      appendString(out, string_);
      return;
    case Type::kArray: {
      // Arrays of scalars stay on one line: they are coordinates, pairs and short lists.
      bool scalars = true;
      for (const JsonValue& e : elements_) {
        if (e.type_ == Type::kArray || e.type_ == Type::kObject) scalars = false;
      }
      out->push_back('[');
      for (std::size_t k = 0; k < elements_.size(); ++k) {
        if (k > 0) out->push_back(',');
        if (scalars) {
          if (k > 0) out->push_back(' ');
        } else {
          newline(out, indent, depth + 1);
        }
        elements_[k].dumpTo(out, indent, depth + 1);
      }
      if (!scalars && !elements_.empty()) newline(out, indent, depth);
      out->push_back(']');
      return;
    }
    case Type::kObject: {
      out->push_back('{');
      for (std::size_t k = 0; k < members_.size(); ++k) {
        if (k > 0) out->push_back(',');
        newline(out, indent, depth + 1);
        appendString(out, members_[k].first);
        *out += indent > 0 ? ": " : ":";
        members_[k].second.dumpTo(out, indent, depth + 1);
      }
      if (!members_.empty()) newline(out, indent, depth);
      out->push_back('}');
      return;
    }
  }
}

std::string JsonValue::dump(int indent) const {
  std::string out;
  dumpTo(&out, indent, 0);
  out.push_back('\n');
  return out;
}

namespace {

class Parser {
 public:
  Parser(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  JsonValue document() {
    JsonValue value = parseValue();
    skipSpace();
    if (position_ != text_.size()) fail("unexpected text after the JSON value");
    return value;
  }

 private:
  [[noreturn]] void fail(const std::string& detail) const {
    int line = 1, column = 1;
    for (std::size_t k = 0; k < position_ && k < text_.size(); ++k) {
      if (text_[k] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw std::invalid_argument(source_ + ":" + std::to_string(line) + ":" +
                                std::to_string(column) + ": " + detail);
  }

  void skipSpace() {
    while (position_ < text_.size() && (text_[position_] == ' ' || text_[position_] == '\n' ||
                                        text_[position_] == '\t' || text_[position_] == '\r')) {
      ++position_;
    }
  }

  bool consume(const char* word) {
    const std::string w(word);
    if (text_.compare(position_, w.size(), w) == 0) {
      position_ += w.size();
      return true;
    }
    return false;
  }

  JsonValue parseValue() {
    skipSpace();
    if (position_ >= text_.size()) fail("expected a value, found the end of the text");
    const char ch = text_[position_];
    if (ch == '{') return parseObject();
    if (ch == '[') return parseArray();
    if (ch == '"') return JsonValue(parseString());
    if (consume("null")) return JsonValue();
    if (consume("true")) return JsonValue(true);
    if (consume("false")) return JsonValue(false);
    const char* start = text_.c_str() + position_;
    char* end = nullptr;
    const double number = std::strtod(start, &end);
    if (end == start) fail(std::string("expected a value, found '") + ch + "'");
    position_ += static_cast<std::size_t>(end - start);
    return JsonValue(number);
  }

  std::string parseString() {
    ++position_;  // opening quote
    std::string out;
    while (position_ < text_.size() && text_[position_] != '"') {
      char ch = text_[position_++];
      if (ch == '\\') {
        if (position_ >= text_.size()) fail("unterminated escape");
        const char escaped = text_[position_++];
        switch (escaped) {
          case 'n':
            out.push_back('\n');
            break;
          case 't':
            out.push_back('\t');
            break;
          case 'r':
            out.push_back('\r');
            break;
          case 'u': {
            if (position_ + 4 > text_.size()) fail("short \\u escape");
            const long code = std::strtol(text_.substr(position_, 4).c_str(), nullptr, 16);
            position_ += 4;
            out.push_back(code < 0x80 ? static_cast<char>(code) : '?');
            break;
          }
          default:
            out.push_back(escaped);
        }
      } else {
        out.push_back(ch);
      }
    }
    if (position_ >= text_.size()) fail("unterminated string");
    ++position_;  // closing quote
    return out;
  }

  JsonValue parseArray() {
    ++position_;
    JsonValue array = JsonValue::array();
    skipSpace();
    if (position_ < text_.size() && text_[position_] == ']') {
      ++position_;
      return array;
    }
    while (true) {
      array.push(parseValue());
      skipSpace();
      if (position_ < text_.size() && text_[position_] == ',') {
        ++position_;
        continue;
      }
      if (position_ < text_.size() && text_[position_] == ']') {
        ++position_;
        return array;
      }
      fail("expected ',' or ']' in an array");
    }
  }

  JsonValue parseObject() {
    ++position_;
    JsonValue object = JsonValue::object();
    skipSpace();
    if (position_ < text_.size() && text_[position_] == '}') {
      ++position_;
      return object;
    }
    while (true) {
      skipSpace();
      if (position_ >= text_.size() || text_[position_] != '"') fail("expected a key string");
      const std::string key = parseString();
      skipSpace();
      if (position_ >= text_.size() || text_[position_] != ':') fail("expected ':' after a key");
      ++position_;
      object.set(key, parseValue());
      skipSpace();
      if (position_ < text_.size() && text_[position_] == ',') {
        ++position_;
        continue;
      }
      if (position_ < text_.size() && text_[position_] == '}') {
        ++position_;
        return object;
      }
      fail("expected ',' or '}' in an object");
    }
  }

  const std::string& text_;
  const std::string& source_;
  std::size_t position_ = 0;
};

}  // namespace

JsonValue parseJson(const std::string& text, const std::string& source_name) {
  return Parser(text, source_name).document();
}

}  // namespace dnmpc::report
