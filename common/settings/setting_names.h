// The names of the scenario's enum settings, as they are written in YAML and on command lines.
// One table per enum (setting_names.cc) serves reading, writing, error messages and the
// command-line choices, so a name is spelt once.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common/settings/scenario_settings.h"

namespace dnmpc {

template <typename Enum>
struct SettingName {
  Enum value;
  const char* name;
};

// Every value of Enum with its name, in the order the documentation lists them.
template <typename Enum>
const std::vector<SettingName<Enum>>& settingNameTable();

template <>
const std::vector<SettingName<AgentRole>>& settingNameTable<AgentRole>();
template <>
const std::vector<SettingName<TerminalMethod>>& settingNameTable<TerminalMethod>();
template <>
const std::vector<SettingName<CostFrame>>& settingNameTable<CostFrame>();
template <>
const std::vector<SettingName<DelayDistribution>>& settingNameTable<DelayDistribution>();
template <>
const std::vector<SettingName<CodecKind>>& settingNameTable<CodecKind>();
template <>
const std::vector<SettingName<FilterKind>>& settingNameTable<FilterKind>();
template <>
const std::vector<SettingName<CollisionMode>>& settingNameTable<CollisionMode>();
template <>
const std::vector<SettingName<ConstraintForm>>& settingNameTable<ConstraintForm>();

// The name of value ("unknown" for a value outside the table, which only a cast can make).
template <typename Enum>
std::string settingName(Enum value) {
  for (const SettingName<Enum>& entry : settingNameTable<Enum>()) {
    if (entry.value == value) return entry.name;
  }
  return "unknown";
}

// The value named name, or nothing.
template <typename Enum>
std::optional<Enum> settingFromName(std::string_view name) {
  for (const SettingName<Enum>& entry : settingNameTable<Enum>()) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

// All names, in table order.
template <typename Enum>
std::vector<std::string> settingNames() {
  std::vector<std::string> names;
  for (const SettingName<Enum>& entry : settingNameTable<Enum>()) names.emplace_back(entry.name);
  return names;
}

// "a, b, c": for error messages.
template <typename Enum>
std::string settingNameList() {
  std::string list;
  for (const SettingName<Enum>& entry : settingNameTable<Enum>()) {
    list += (list.empty() ? "" : ", ") + std::string(entry.name);
  }
  return list;
}

// The value named name; throws std::invalid_argument "<what>: unknown value 'name'; expected
// one of ..." otherwise (what: the option or key the name came from).
template <typename Enum>
Enum requireSettingName(const std::string& what, std::string_view name) {
  const std::optional<Enum> value = settingFromName<Enum>(name);
  if (!value) {
    throw std::invalid_argument(what + ": unknown value '" + std::string(name) +
                                "'; expected one of " + settingNameList<Enum>());
  }
  return *value;
}

}  // namespace dnmpc
