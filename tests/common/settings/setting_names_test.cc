#include "common/settings/setting_names.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

namespace dnmpc {
namespace {

// Every name reads back as its value, and no two values share a name or a value.
template <typename Enum>
void expectTableRoundTrips() {
  std::set<std::string> names;
  std::set<int> values;
  for (const SettingName<Enum>& entry : settingNameTable<Enum>()) {
    EXPECT_EQ(settingName(entry.value), entry.name);
    EXPECT_EQ(settingFromName<Enum>(entry.name), entry.value) << entry.name;
    EXPECT_TRUE(names.insert(entry.name).second) << "duplicate name " << entry.name;
    EXPECT_TRUE(values.insert(static_cast<int>(entry.value)).second) << entry.name;
  }
  EXPECT_EQ(settingNames<Enum>().size(), settingNameTable<Enum>().size());
}

TEST(SettingNamesTest, EveryTableRoundTrips) {
  expectTableRoundTrips<AgentRole>();
  expectTableRoundTrips<TerminalMethod>();
  expectTableRoundTrips<CostFrame>();
  expectTableRoundTrips<DelayDistribution>();
  expectTableRoundTrips<CodecKind>();
  expectTableRoundTrips<FilterKind>();
  expectTableRoundTrips<CollisionMode>();
  expectTableRoundTrips<ConstraintForm>();
}

// The spellings scenario files and command lines use (docs/, scenarios/*.yaml).
TEST(SettingNamesTest, NamesAreTheDocumentedSpellings) {
  EXPECT_EQ(settingNameList<AgentRole>(), "leader, follower, independent");
  EXPECT_EQ(settingNameList<CodecKind>(), "nn, chebyshev, raw");
  EXPECT_EQ(settingNameList<ConstraintForm>(), "half_planes, distance");
  EXPECT_EQ(settingName(CodecKind::kNeuralNetwork), "nn");
  EXPECT_EQ(settingName(FilterKind::kForgetting), "forgetting");
}

TEST(SettingNamesTest, UnknownNamesAreRefusedWithTheAcceptedOnes) {
  EXPECT_FALSE(settingFromName<AgentRole>("Leader"));  // case matters
  EXPECT_FALSE(settingFromName<CodecKind>(""));
  try {
    requireSettingName<CollisionMode>("--modes", "sideways");
    ADD_FAILURE() << "accepted sideways";
  } catch (const std::invalid_argument& error) {
    EXPECT_EQ(std::string(error.what()),
              "--modes: unknown value 'sideways'; expected one of potential, constraints");
  }
  EXPECT_EQ(requireSettingName<FilterKind>("collision.filter", "average"), FilterKind::kAverage);
  EXPECT_EQ(settingName(static_cast<TerminalMethod>(7)), "unknown");
}

}  // namespace
}  // namespace dnmpc
