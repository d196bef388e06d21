#include "tools/docs/scenario_format.h"

#include <cctype>
#include <sstream>

namespace dnmpc::docs {
namespace {

std::string parentOf(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

std::string leafOf(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

// A table cell: a pipe would end the cell.
std::string cell(const std::string& text) {
  std::string escaped;
  for (char c : text) escaped += c == '|' ? std::string("\\|") : std::string(1, c);
  return escaped;
}

bool isSection(const ScenarioKey& key) {
  return key.type == "mapping" || key.type.rfind("sequence of agents", 0) == 0;
}

// The path under which a section's keys are listed: agents' keys are under agents[].
std::string sectionPath(const ScenarioKey& key) {
  return key.type == "mapping" ? key.path : key.path + "[]";
}

std::string accepted(const ScenarioKey& key) {
  std::string text = key.is_number ? boundText(key.doc.bound) : "";
  if (key.is_number && text.empty()) {
    text = !key.is_integer              ? "any finite number"
           : key.type == "integer >= 0" ? "0 to 2^64 - 1"
                                        : "any integer";
  }
  if (key.is_number && key.type.rfind("sequence", 0) == 0 && !boundText(key.doc.bound).empty()) {
    text = "each " + text;
  }
  if (!key.doc.also.empty()) text += (text.empty() ? "" : "; ") + key.doc.also;
  return text;
}

void writeTable(std::ostringstream& page, const std::vector<ScenarioKey>& keys,
                const std::string& parent) {
  page << "| key | type | unit | default | accepted | meaning |\n"
       << "|---|---|---|---|---|---|\n";
  for (const ScenarioKey& key : keys) {
    if (parentOf(key.path) != parent) continue;
    std::string meaning = key.doc.meaning;
    if (isSection(key)) meaning += " (section `" + sectionPath(key) + "` below)";
    if (!key.doc.note.empty()) meaning += ". **Note:** " + key.doc.note;
    page << "| `" << leafOf(key.path) << "` | " << cell(key.type) << " | " << cell(key.doc.unit)
         << " | " << (key.default_text.empty() ? "" : "`" + cell(key.default_text) + "`") << " | "
         << cell(accepted(key)) << " | " << cell(meaning) << " |\n";
  }
}

}  // namespace

std::string scenarioFormatMarkdown(const std::vector<ScenarioKey>& keys) {
  std::ostringstream page;
  page << "# Scenario file format\n\n"
       << "<!-- Generated from the scenario loader's field tables "
          "(common/settings/scenario_yaml.cc) by tools/docs; do not edit. Regenerate: "
       << kScenarioFormatCommand << " -->\n\n"
       << "A scenario is one YAML mapping; every program that takes one ([cli.md](cli.md)) loads "
          "it "
          "with the same loader (`common/settings/scenario_yaml.h`) and validates it "
          "(`common/settings/scenario_validation.h`) before anything runs. The tables below list "
          "every key the loader accepts, generated from the loader's own field tables, so a key "
          "the loader reads cannot be missing here (the ctest `scenario_format_doc` fails when "
          "this page is stale; regenerate it with `"
       << kScenarioFormatCommand << "`).\n\n"
       << "- A key is the field name of `common/settings/scenario_settings.h`, with its unit in "
          "the name. A missing key keeps its default; `agents[].vehicle` may be left out "
          "altogether.\n"
       << "- An unknown or duplicate key, a value of the wrong type, a number that is not finite "
          "or one outside its accepted range is an error `file:line: key.path: what was wrong, "
          "what was expected`, and the program exits 2 ([cli.md](cli.md)).\n"
       << "- Enums are written by name; sequences of numbers are YAML sequences "
          "(`initial_state: [0, 3, 0, 0, 0, 0]`, `waypoints_m: [[0, 0], [100, 0]]`); a range "
          "given for a sequence holds for each element.\n"
       << "- The defaults are the paper's section V set-up unless the meaning says otherwise. A "
          "**Note** marks a default that the shipped scenarios (`scenarios/`) do not keep, with "
          "what they use and why.\n"
       << "- An agent's `vehicle` block holds the hovercraft's parameters, the model every "
          "scenario flies today ([vehicle-models.md](vehicle-models.md)).\n"
       << "- `dnmpc-scenario models` lists the registered vehicle models with their "
          "parameters.\n";
  page << "\n## Top level\n\n";
  writeTable(page, keys, "");
  for (const ScenarioKey& key : keys) {
    if (!isSection(key)) continue;
    std::string meaning = key.doc.meaning;
    if (!meaning.empty()) meaning[0] = static_cast<char>(std::toupper(meaning[0]));
    page << "\n## `" << sectionPath(key) << "`\n\n" << meaning << ".\n\n";
    writeTable(page, keys, sectionPath(key));
  }
  return page.str();
}

}  // namespace dnmpc::docs
