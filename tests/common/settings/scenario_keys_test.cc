// scenarioKeys() (scenario_yaml.h) against the loader and the validation it documents: every key
// the writer emits is listed, every listed key has a meaning, a number's documented range is the
// one validateScenario enforces (a value just outside is refused naming the key, one at the
// bound is not, unless other keys constrain it), and docs/scenario-format.md has a row for every
// key.
#include "common/settings/scenario_keys.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/settings/scenario_yaml.h"

namespace dnmpc {
namespace {

std::string sourcePath(const std::string& relative) {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  return std::string(root != nullptr ? root : ".") + "/" + relative;
}

std::string readFile(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// Every key path of a YAML tree, agents' as agents[].KEY.
void collectPaths(const YAML::Node& node, const std::string& path, std::set<std::string>* paths) {
  if (node.IsMap()) {
    for (auto entry = node.begin(); entry != node.end(); ++entry) {
      const std::string key = entry->first.Scalar();
      const std::string child = path.empty() ? key : path + "." + key;
      paths->insert(child);
      collectPaths(entry->second, child, paths);
    }
  } else if (node.IsSequence() && path == "agents") {
    for (std::size_t k = 0; k < node.size(); ++k) collectPaths(node[k], "agents[]", paths);
  }
}

const ScenarioSettings& paperWeak() {
  static const ScenarioSettings settings =
      loadScenarioFile(sourcePath("scenarios/paper_weak.yaml"));
  return settings;
}

TEST(ScenarioKeysTest, ListsEveryKeyTheWriterWritesAndNothingElse) {
  std::set<std::string> written;
  collectPaths(YAML::Load(scenarioToYaml(paperWeak())), "", &written);
  std::set<std::string> listed;
  for (const ScenarioKey& key : scenarioKeys()) {
    EXPECT_TRUE(listed.insert(key.path).second) << key.path << " listed twice";
    EXPECT_FALSE(key.doc.meaning.empty()) << key.path << " has no meaning";
    EXPECT_FALSE(key.type.empty()) << key.path;
  }
  EXPECT_EQ(listed, written);
  EXPECT_EQ(listed.count("agents[].vehicle.mass_kg"), 1u);
  EXPECT_EQ(listed.count("collision.potential_cost_floor"), 1u);
}

TEST(ScenarioKeysTest, DefaultsAreTheStructDefaults) {
  std::map<std::string, std::string> defaults;
  for (const ScenarioKey& key : scenarioKeys()) defaults[key.path] = key.default_text;
  EXPECT_EQ(defaults["collision.safety_radius_m"], "5");
  EXPECT_EQ(defaults["collision.potential_cost_floor"], "0");
  EXPECT_EQ(defaults["collision.filter"], "spatial");
  EXPECT_EQ(defaults["horizon.prediction_steps"], "50");
  EXPECT_EQ(defaults["agents[].vehicle.mass_kg"], "1");
  EXPECT_EQ(defaults["agents[].formation_offset_m"], "[0, 0]");
  EXPECT_EQ(defaults["name"], "\"unnamed\"");
  EXPECT_EQ(defaults["collision"], "");  // a mapping: its keys have the defaults
}

// node.at(path) with agents[] as the first agent; the parent mapping and the last key.
YAML::Node parentOf(YAML::Node root, const std::string& path, std::string* leaf) {
  YAML::Node current = root;
  std::stringstream parts(path);
  std::string part;
  std::vector<std::string> names;
  while (std::getline(parts, part, '.')) names.push_back(part);
  *leaf = names.back();
  names.pop_back();
  for (const std::string& name : names) {
    YAML::Node next = name == "agents[]" ? current["agents"][0] : current[name];
    current.reset(next);  // reset, not =: assigning a Node writes into the tree
  }
  return current;
}

std::string numberText(double value, bool integer) {
  if (integer) return std::to_string(static_cast<long long>(value));
  std::ostringstream text;
  text.precision(17);
  text << value;
  return text.str();
}

// The ScenarioError's key path for paper_weak with `path` (its first element for a sequence)
// set to `value`; empty when the scenario loads.
std::string errorPathWith(const ScenarioKey& key, double value) {
  YAML::Node root = YAML::Load(scenarioToYaml(paperWeak()));
  std::string leaf;
  YAML::Node parent = parentOf(root, key.path, &leaf);
  const std::string text = numberText(value, key.is_integer);
  if (key.type.rfind("sequence", 0) == 0) {
    parent[leaf][0] = text;
  } else {
    parent[leaf] = text;
  }
  YAML::Emitter out;
  out << root;
  try {
    parseScenario(out.c_str(), "mutated.yaml");
  } catch (const ScenarioError& error) {
    return error.keyPath();
  }
  return "";
}

// The key path validation names for `key` on the first agent / first element.
bool names(const std::string& error_path, const ScenarioKey& key) {
  std::string path = key.path;
  const std::size_t agents = path.find("agents[]");
  if (agents != std::string::npos) path.replace(agents, 8, "agents[0]");
  return error_path == path || error_path.rfind(path + "[", 0) == 0;
}

TEST(ScenarioKeysTest, DocumentedRangesAreTheOnesValidationEnforces) {
  int checked = 0;
  for (const ScenarioKey& key : scenarioKeys()) {
    if (!key.is_number || key.doc.bound.kind == KeyBound::Kind::kAny) continue;
    const KeyBound& bound = key.doc.bound;
    const double step = key.is_integer ? 1.0 : 0.5;
    std::vector<double> outside, inside;
    switch (bound.kind) {
      case KeyBound::Kind::kAbove:
        outside = {bound.low};
        inside = {bound.low + step};
        break;
      case KeyBound::Kind::kAtLeast:
        outside = {bound.low - step};
        inside = {bound.low};
        break;
      case KeyBound::Kind::kWithin:
        outside = {bound.low - step, bound.high + step};
        inside = {bound.low, bound.high};
        break;
      case KeyBound::Kind::kAboveAtMost:
        outside = {bound.low, bound.high + step};
        inside = {bound.high};
        break;
      case KeyBound::Kind::kAny:
        break;
    }
    for (double value : outside) {
      EXPECT_TRUE(names(errorPathWith(key, value), key))
          << key.path << " = " << value << " is outside " << boundText(bound)
          << " but validation did not refuse it (" << errorPathWith(key, value) << ")";
    }
    // At the bound; a key with further conditions on other keys (also) may fail those there.
    for (double value : key.doc.also.empty() ? inside : std::vector<double>{}) {
      EXPECT_FALSE(names(errorPathWith(key, value), key))
          << key.path << " = " << value << " is within " << boundText(bound)
          << " but validation refused it";
    }
    ++checked;
  }
  EXPECT_GE(checked, 45);
}

// docs/scenario-format.md: a row for every key in its parent's section (the ctest
// scenario_format_doc checks the page byte for byte).
TEST(ScenarioKeysTest, ThePageHasARowForEveryKey) {
  const std::string page = readFile(sourcePath("docs/scenario-format.md"));
  ASSERT_FALSE(page.empty()) << "docs/scenario-format.md is missing";
  for (const ScenarioKey& key : scenarioKeys()) {
    const std::size_t dot = key.path.rfind('.');
    const std::string parent = dot == std::string::npos ? "" : key.path.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? key.path : key.path.substr(dot + 1);
    const std::string heading = parent.empty() ? "\n## Top level\n" : "\n## `" + parent + "`\n";
    const std::size_t section = page.find(heading);
    ASSERT_NE(section, std::string::npos) << heading;
    const std::size_t end = page.find("\n## ", section + heading.size());
    const std::size_t row = page.find("\n| `" + leaf + "` |", section);
    EXPECT_TRUE(row != std::string::npos && row < end)
        << key.path
        << " has no row; regenerate: build/tools/docs/dnmpc-scenario-format > "
           "docs/scenario-format.md";
  }
}

}  // namespace
}  // namespace dnmpc
