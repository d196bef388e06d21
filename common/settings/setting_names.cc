#include "common/settings/setting_names.h"

namespace dnmpc {

template <>
const std::vector<SettingName<AgentRole>>& settingNameTable<AgentRole>() {
  static const std::vector<SettingName<AgentRole>> table{{AgentRole::kLeader, "leader"},
                                                         {AgentRole::kFollower, "follower"},
                                                         {AgentRole::kIndependent, "independent"}};
  return table;
}

template <>
const std::vector<SettingName<TerminalMethod>>& settingNameTable<TerminalMethod>() {
  static const std::vector<SettingName<TerminalMethod>> table{{TerminalMethod::kLqr, "lqr"},
                                                              {TerminalMethod::kLmi, "lmi"}};
  return table;
}

template <>
const std::vector<SettingName<CostFrame>>& settingNameTable<CostFrame>() {
  static const std::vector<SettingName<CostFrame>> table{{CostFrame::kReference, "reference"},
                                                         {CostFrame::kWorld, "world"}};
  return table;
}

template <>
const std::vector<SettingName<DelayDistribution>>& settingNameTable<DelayDistribution>() {
  static const std::vector<SettingName<DelayDistribution>> table{
      {DelayDistribution::kUniform, "uniform"},
      {DelayDistribution::kFixed, "fixed"},
      {DelayDistribution::kNone, "none"}};
  return table;
}

template <>
const std::vector<SettingName<CodecKind>>& settingNameTable<CodecKind>() {
  static const std::vector<SettingName<CodecKind>> table{{CodecKind::kNeuralNetwork, "nn"},
                                                         {CodecKind::kChebyshev, "chebyshev"},
                                                         {CodecKind::kRaw, "raw"}};
  return table;
}

template <>
const std::vector<SettingName<FilterKind>>& settingNameTable<FilterKind>() {
  static const std::vector<SettingName<FilterKind>> table{{FilterKind::kSpatial, "spatial"},
                                                          {FilterKind::kAverage, "average"},
                                                          {FilterKind::kForgetting, "forgetting"}};
  return table;
}

template <>
const std::vector<SettingName<CollisionMode>>& settingNameTable<CollisionMode>() {
  static const std::vector<SettingName<CollisionMode>> table{
      {CollisionMode::kPotential, "potential"}, {CollisionMode::kConstraints, "constraints"}};
  return table;
}

template <>
const std::vector<SettingName<ConstraintForm>>& settingNameTable<ConstraintForm>() {
  static const std::vector<SettingName<ConstraintForm>> table{
      {ConstraintForm::kHalfPlanes, "half_planes"}, {ConstraintForm::kDistance, "distance"}};
  return table;
}

}  // namespace dnmpc
