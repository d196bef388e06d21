#include "common/settings/scenario_yaml.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <type_traits>

#include "common/settings/scenario_validation.h"
#include "common/settings/setting_names.h"

namespace dnmpc {
namespace {

// ---------------------------------------------------------------------------------------------
// Reading helpers. Each reads one value at a key path and throws a located ScenarioError.

class Reader {
 public:
  explicit Reader(std::string source_name) : source_name_(std::move(source_name)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key_path,
                         const std::string& detail) const {
    throw ScenarioError(source_name_, lineOf(node), key_path, detail);
  }

  static int lineOf(const YAML::Node& node) {
    return node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  }

  const std::string& sourceName() const { return source_name_; }

 private:
  std::string source_name_;
};

std::string joinPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string indexPath(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

// "null", "a sequence", "a mapping" or the quoted scalar text, for "expected X, got Y".
std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

void requireScalar(const Reader& reader, const YAML::Node& node, const std::string& path,
                   const std::string& expected) {
  if (!node.IsScalar()) reader.fail(node, path, "expected " + expected + ", got " + describe(node));
}

void readValue(const Reader& reader, const YAML::Node& node, const std::string& path,
               double* value) {
  requireScalar(reader, node, path, "a number");
  if (!YAML::convert<double>::decode(node, *value)) {
    reader.fail(node, path, "expected a number, got " + describe(node));
  }
  if (!std::isfinite(*value)) {
    reader.fail(node, path, "expected a finite number, got " + describe(node));
  }
}

void readValue(const Reader& reader, const YAML::Node& node, const std::string& path, int* value) {
  requireScalar(reader, node, path, "an integer");
  if (!YAML::convert<int>::decode(node, *value)) {
    reader.fail(node, path, "expected an integer, got " + describe(node));
  }
}

void readValue(const Reader& reader, const YAML::Node& node, const std::string& path,
               std::uint64_t* value) {
  requireScalar(reader, node, path, "an integer >= 0");
  if (!YAML::convert<std::uint64_t>::decode(node, *value)) {
    reader.fail(node, path, "expected an integer >= 0, got " + describe(node));
  }
}

void readValue(const Reader& reader, const YAML::Node& node, const std::string& path, bool* value) {
  requireScalar(reader, node, path, "true or false");
  if (!YAML::convert<bool>::decode(node, *value)) {
    reader.fail(node, path, "expected true or false, got " + describe(node));
  }
}

void readValue(const Reader& reader, const YAML::Node& node, const std::string& path,
               std::string* value) {
  if (!node.IsScalar()) {
    reader.fail(node, path,
                "expected a string, got " + describe(node) +
                    (node.IsNull() ? " (write \"\" for an empty string)" : ""));
  }
  *value = node.Scalar();
}

// An enum setting by its name (setting_names.h).
template <typename Enum>
void readEnum(const Reader& reader, const YAML::Node& node, const std::string& path, Enum* value) {
  std::string name;
  readValue(reader, node, path, &name);
  const std::optional<Enum> parsed = settingFromName<Enum>(name);
  if (!parsed) {
    reader.fail(node, path,
                "unknown value '" + name + "'; expected one of " + settingNameList<Enum>());
  }
  *value = *parsed;
}

template <int Size>
void readValue(const Reader& reader, const YAML::Node& node, const std::string& path,
               Eigen::Matrix<double, Size, 1>* vector) {
  const std::string expected = "a sequence of " + std::to_string(Size) + " numbers";
  if (!node.IsSequence())
    reader.fail(node, path, "expected " + expected + ", got " + describe(node));
  if (node.size() != static_cast<std::size_t>(Size)) {
    reader.fail(node, path, "expected " + expected + ", got " + std::to_string(node.size()));
  }
  for (int k = 0; k < Size; ++k) {
    readValue(reader, node[static_cast<std::size_t>(k)],
              indexPath(path, static_cast<std::size_t>(k)), &(*vector)(k));
  }
}

void readValue(const Reader& reader, const YAML::Node& node, const std::string& path,
               std::vector<int>* values) {
  if (!node.IsSequence()) {
    reader.fail(node, path, "expected a sequence of agent ids, got " + describe(node));
  }
  values->assign(node.size(), 0);
  for (std::size_t k = 0; k < node.size(); ++k) {
    readValue(reader, node[k], indexPath(path, k), &(*values)[k]);
  }
}

void readValue(const Reader& reader, const YAML::Node& node, const std::string& path,
               std::vector<Vector2>* points) {
  if (!node.IsSequence()) {
    reader.fail(node, path, "expected a sequence of [x, y] points, got " + describe(node));
  }
  points->assign(node.size(), Vector2::Zero());
  for (std::size_t k = 0; k < node.size(); ++k) {
    readValue(reader, node[k], indexPath(path, k), &(*points)[k]);
  }
}

// ---------------------------------------------------------------------------------------------
// Writing helpers.

// The shortest decimal text that reads back as exactly the same double.
std::string exactNumberText(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  char text[32];
  int precision = 1;
  for (; precision <= 17; ++precision) {
    std::snprintf(text, sizeof(text), "%.*g", precision, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  // %g writes 80 as 8e+01 at one digit; whole numbers up to 1e17 read better in full.
  const int exponent = value == 0.0 ? 0 : static_cast<int>(std::floor(std::log10(std::abs(value))));
  if (std::strchr(text, 'e') != nullptr && exponent >= precision && exponent < 17) {
    std::snprintf(text, sizeof(text), "%.*g", exponent + 1, value);
  }
  return text;
}

void writeValue(YAML::Emitter& out, double value) { out << exactNumberText(value); }
void writeValue(YAML::Emitter& out, int value) { out << value; }
void writeValue(YAML::Emitter& out, std::uint64_t value) { out << value; }
void writeValue(YAML::Emitter& out, bool value) { out << (value ? "true" : "false"); }
// Always quoted, so that names like "null" or "3" stay strings.
void writeValue(YAML::Emitter& out, const std::string& value) {
  out << YAML::DoubleQuoted << value;
}

template <int Size>
void writeValue(YAML::Emitter& out, const Eigen::Matrix<double, Size, 1>& vector) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int k = 0; k < Size; ++k) writeValue(out, vector(k));
  out << YAML::EndSeq;
}

void writeValue(YAML::Emitter& out, const std::vector<int>& values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int value : values) writeValue(out, value);
  out << YAML::EndSeq;
}

void writeValue(YAML::Emitter& out, const std::vector<Vector2>& points) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const Vector2& point : points) writeValue(out, point);
  out << YAML::EndSeq;
}

// ---------------------------------------------------------------------------------------------
// One table per settings struct drives both reading and writing, so every field that is read
// is also written (the round trip) and the allowed keys listed in errors are the real ones.

template <typename Struct>
struct Field {
  std::string name;
  std::function<void(const Reader&, const YAML::Node&, const std::string&, Struct*)> read;
  std::function<void(YAML::Emitter&, const Struct&)> write;
};

template <typename Struct>
const std::vector<Field<Struct>>& fieldsOf();

template <typename Struct>
void readValue(const Reader& reader, const YAML::Node& node, const std::string& path,
               Struct* value);
template <typename Struct>
void writeValue(YAML::Emitter& out, const Struct& value);

void readValue(const Reader& reader, const YAML::Node& node, const std::string& path,
               std::vector<AgentSettings>* agents);
void writeValue(YAML::Emitter& out, const std::vector<AgentSettings>& agents);

template <typename Struct, typename Value>
Field<Struct> field(const std::string& name, Value Struct::*member) {
  return Field<Struct>{
      name,
      [member](const Reader& reader, const YAML::Node& node, const std::string& path,
               Struct* object) { readValue(reader, node, path, &(object->*member)); },
      [member](YAML::Emitter& out, const Struct& object) { writeValue(out, object.*member); }};
}

template <typename Struct>
std::string allowedKeys() {
  std::string keys;
  for (const Field<Struct>& entry : fieldsOf<Struct>()) {
    keys += (keys.empty() ? "" : ", ") + entry.name;
  }
  return keys;
}

template <typename Struct>
void readStruct(const Reader& reader, const YAML::Node& node, const std::string& path,
                Struct* value) {
  if (!node.IsMap()) {
    reader.fail(
        node, path,
        "expected a mapping with keys " + allowedKeys<Struct>() + ", got " + describe(node));
  }
  const std::vector<Field<Struct>>& fields = fieldsOf<Struct>();
  std::map<std::string, int> first_line_of_key;
  for (auto entry = node.begin(); entry != node.end(); ++entry) {
    // Copies: the iterator's pair is a temporary proxy.
    const YAML::Node key_node = entry->first;
    const YAML::Node value_node = entry->second;
    if (!key_node.IsScalar()) {
      reader.fail(key_node, path, "expected plain keys, got " + describe(key_node) + " as a key");
    }
    const std::string& key = key_node.Scalar();
    const std::string key_path = joinPath(path, key);
    const auto known = std::find_if(fields.begin(), fields.end(),
                                    [&](const Field<Struct>& f) { return f.name == key; });
    if (known == fields.end()) {
      reader.fail(key_node, key_path,
                  "unknown key '" + key + "'; allowed keys: " + allowedKeys<Struct>());
    }
    const auto [previous, inserted] = first_line_of_key.emplace(key, Reader::lineOf(key_node));
    if (!inserted) {
      reader.fail(
          key_node, key_path,
          "duplicate key '" + key + "' (first at line " + std::to_string(previous->second) + ")");
    }
    try {
      known->read(reader, value_node, key_path, value);
    } catch (const ScenarioError& error) {
      // An empty value ("key:") is positioned at the next token: point at its key instead.
      if (!value_node.IsNull() && error.line() > 0) throw;
      throw ScenarioError(error.sourceName(), Reader::lineOf(key_node), error.keyPath(),
                          error.detail());
    }
  }
}

// A settings struct by its field table, an enum by its name.
template <typename Struct>
void readValue(const Reader& reader, const YAML::Node& node, const std::string& path,
               Struct* value) {
  if constexpr (std::is_enum_v<Struct>) {
    readEnum(reader, node, path, value);
  } else {
    readStruct(reader, node, path, value);
  }
}

template <typename Struct>
void writeValue(YAML::Emitter& out, const Struct& value) {
  if constexpr (std::is_enum_v<Struct>) {
    out << settingName(value);
  } else {
    out << YAML::BeginMap;
    for (const Field<Struct>& entry : fieldsOf<Struct>()) {
      out << YAML::Key << entry.name << YAML::Value;
      entry.write(out, value);
    }
    out << YAML::EndMap;
  }
}

// Tables in dependency order: a struct's table comes after the tables of its members.

template <>
const std::vector<Field<VehicleParameters>>& fieldsOf<VehicleParameters>() {
  using S = VehicleParameters;
  static const std::vector<Field<S>> fields{
      field("mass_kg", &S::mass_kg),
      field("yaw_inertia_kgm2", &S::yaw_inertia_kgm2),
      field("linear_damping_nspm", &S::linear_damping_nspm),
      field("yaw_damping_nmsprad", &S::yaw_damping_nmsprad),
      field("thruster_arm_m", &S::thruster_arm_m),
  };
  return fields;
}

template <>
const std::vector<Field<AgentSettings>>& fieldsOf<AgentSettings>() {
  using S = AgentSettings;
  static const std::vector<Field<S>> fields{
      field("id", &S::id),
      field("role", &S::role),
      field("initial_state", &S::initial_state),
      field("vehicle", &S::vehicle),
      field("formation_offset_m", &S::formation_offset_m),
      field("in_neighbours", &S::in_neighbours),
      field("waypoints_m", &S::waypoints_m),
  };
  return fields;
}

void readValue(const Reader& reader, const YAML::Node& node, const std::string& path,
               std::vector<AgentSettings>* agents) {
  if (!node.IsSequence()) {
    reader.fail(node, path, "expected a sequence of agents, got " + describe(node));
  }
  agents->assign(node.size(), AgentSettings{});
  for (std::size_t k = 0; k < node.size(); ++k) {
    readValue(reader, node[k], indexPath(path, k), &(*agents)[k]);
  }
}

void writeValue(YAML::Emitter& out, const std::vector<AgentSettings>& agents) {
  out << YAML::BeginSeq;
  for (const AgentSettings& agent : agents) writeValue(out, agent);
  out << YAML::EndSeq;
}

template <>
const std::vector<Field<MissionSettings>>& fieldsOf<MissionSettings>() {
  using S = MissionSettings;
  static const std::vector<Field<S>> fields{
      field("waypoints_m", &S::waypoints_m),
      field("cruise_speed_mps", &S::cruise_speed_mps),
      field("max_reference_lead_m", &S::max_reference_lead_m),
  };
  return fields;
}

template <>
const std::vector<Field<HorizonSettings>>& fieldsOf<HorizonSettings>() {
  using S = HorizonSettings;
  static const std::vector<Field<S>> fields{
      field("sample_time_s", &S::sample_time_s),
      field("prediction_steps", &S::prediction_steps),
      field("control_steps", &S::control_steps),
  };
  return fields;
}

template <>
const std::vector<Field<WeightSettings>>& fieldsOf<WeightSettings>() {
  using S = WeightSettings;
  static const std::vector<Field<S>> fields{
      field("state_weight_diag", &S::state_weight_diag),
      field("input_weight_diag", &S::input_weight_diag),
      field("neighbour_weight_scale", &S::neighbour_weight_scale),
      field("leader_neighbour_weight_scale", &S::leader_neighbour_weight_scale),
      field("terminal_method", &S::terminal_method),
      field("cost_frame", &S::cost_frame),
      field("auxiliary_input_weight_scale", &S::auxiliary_input_weight_scale),
  };
  return fields;
}

template <>
const std::vector<Field<ConstraintSettings>>& fieldsOf<ConstraintSettings>() {
  using S = ConstraintSettings;
  static const std::vector<Field<S>> fields{
      field("max_thrust_n", &S::max_thrust_n),
      field("max_yaw_rate_radps", &S::max_yaw_rate_radps),
      field("max_speed_mps", &S::max_speed_mps),
  };
  return fields;
}

template <>
const std::vector<Field<DelaySettings>>& fieldsOf<DelaySettings>() {
  using S = DelaySettings;
  static const std::vector<Field<S>> fields{
      field("distribution", &S::distribution),         field("min_delay_s", &S::min_delay_s),
      field("max_delay_s", &S::max_delay_s),           field("per_hop", &S::per_hop),
      field("loss_threshold_s", &S::loss_threshold_s), field("seed", &S::seed),
  };
  return fields;
}

template <>
const std::vector<Field<CodecSettings>>& fieldsOf<CodecSettings>() {
  using S = CodecSettings;
  static const std::vector<Field<S>> fields{
      field("kind", &S::kind),
      field("nn_hidden_neurons", &S::nn_hidden_neurons),
      field("nn_max_iterations", &S::nn_max_iterations),
      field("chebyshev_coefficients", &S::chebyshev_coefficients),
  };
  return fields;
}

template <>
const std::vector<Field<CollisionSettings>>& fieldsOf<CollisionSettings>() {
  using S = CollisionSettings;
  static const std::vector<Field<S>> fields{
      field("enabled", &S::enabled),
      field("safety_radius_m", &S::safety_radius_m),
      field("filter", &S::filter),
      field("design_margin", &S::design_margin),
      field("min_weight_ratio", &S::min_weight_ratio),
      field("forgetting_factor", &S::forgetting_factor),
      field("potential_cost_floor", &S::potential_cost_floor),
      field("mode", &S::mode),
      field("plan_age_margin_mps", &S::plan_age_margin_mps),
      field("plan_age_margin_mps2", &S::plan_age_margin_mps2),
      field("prediction_margin_mps", &S::prediction_margin_mps),
      field("max_margin_m", &S::max_margin_m),
      field("clearance_m", &S::clearance_m),
      field("sensed_plan_correction", &S::sensed_plan_correction),
      field("sensing_radius_m", &S::sensing_radius_m),
      field("constraint_form", &S::constraint_form),
      field("activation_distance_m", &S::activation_distance_m),
      field("constraint_penalty", &S::constraint_penalty),
      field("constraint_penalty_ratio", &S::constraint_penalty_ratio),
      field("passing_offset_m", &S::passing_offset_m),
  };
  return fields;
}

template <>
const std::vector<Field<SimulationSettings>>& fieldsOf<SimulationSettings>() {
  using S = SimulationSettings;
  static const std::vector<Field<S>> fields{
      field("substeps", &S::substeps),
      field("wind_force_n", &S::wind_force_n),
      field("gust_force_n", &S::gust_force_n),
      field("gust_period_s", &S::gust_period_s),
      field("position_noise_m", &S::position_noise_m),
      field("velocity_noise_mps", &S::velocity_noise_mps),
      field("heading_noise_rad", &S::heading_noise_rad),
      field("yaw_rate_noise_radps", &S::yaw_rate_noise_radps),
      field("mass_factor", &S::mass_factor),
      field("damping_factor", &S::damping_factor),
      field("thrust_limit_n", &S::thrust_limit_n),
      field("seed", &S::seed),
  };
  return fields;
}

template <>
const std::vector<Field<EstimationSettings>>& fieldsOf<EstimationSettings>() {
  using S = EstimationSettings;
  static const std::vector<Field<S>> fields{
      field("disturbance_gain", &S::disturbance_gain),
  };
  return fields;
}

template <>
const std::vector<Field<ScenarioSettings>>& fieldsOf<ScenarioSettings>() {
  using S = ScenarioSettings;
  static const std::vector<Field<S>> fields{
      field("name", &S::name),
      field("description", &S::description),
      field("duration_s", &S::duration_s),
      field("agents", &S::agents),
      field("mission", &S::mission),
      field("horizon", &S::horizon),
      field("weights", &S::weights),
      field("constraints", &S::constraints),
      field("delay", &S::delay),
      field("codec", &S::codec),
      field("collision", &S::collision),
      field("simulation", &S::simulation),
      field("estimation", &S::estimation),
  };
  return fields;
}

// ---------------------------------------------------------------------------------------------

// The line of the value a key path such as "agents[2].in_neighbours[0]" names: the line of
// its key, or of the deepest part of the path present in the file (a missing key took its
// default, so the enclosing mapping is the closest place to point at).
int lineOfKeyPath(const YAML::Node& root, const std::string& key_path) {
  YAML::Node current = root;
  int line = Reader::lineOf(root);
  std::size_t position = 0;
  while (position < key_path.size()) {
    if (key_path[position] == '.') ++position;
    if (key_path[position] == '[') {
      const std::size_t close = key_path.find(']', position);
      const std::size_t index = std::stoul(key_path.substr(position + 1, close - position - 1));
      position = close + 1;
      if (!current.IsSequence() || index >= current.size()) break;
      // reset, not =: assigning a Node writes into the tree it refers to.
      const YAML::Node element = static_cast<const YAML::Node&>(current)[index];
      current.reset(element);
      line = Reader::lineOf(current);
      continue;
    }
    const std::size_t end = key_path.find_first_of(".[", position);
    const std::string key = key_path.substr(position, end - position);
    position = end == std::string::npos ? key_path.size() : end;
    if (!current.IsMap()) break;
    bool found = false;
    for (auto entry = current.begin(); entry != current.end(); ++entry) {
      const YAML::Node key_node = entry->first;
      if (key_node.IsScalar() && key_node.Scalar() == key) {
        line = Reader::lineOf(key_node);
        current.reset(entry->second);
        found = true;
        break;
      }
    }
    if (!found) break;
  }
  return line;
}

}  // namespace

ScenarioSettings parseScenario(const std::string& yaml_text, const std::string& source_name) {
  const Reader reader(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw ScenarioError(source_name, error.mark.line >= 0 ? error.mark.line + 1 : 0, "",
                        "YAML syntax error: " + error.msg);
  }
  if (!root.IsMap()) {
    reader.fail(root, "",
                "expected a mapping of scenario keys (" + allowedKeys<ScenarioSettings>() +
                    ") at the top level, got " + describe(root));
  }
  ScenarioSettings settings;
  readValue(reader, root, "", &settings);
  try {
    validateScenario(settings);
  } catch (const ScenarioError& error) {
    throw ScenarioError(source_name, lineOfKeyPath(root, error.keyPath()), error.keyPath(),
                        error.detail());
  }
  return settings;
}

ScenarioSettings loadScenarioFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) {
    throw ScenarioError(path, 0, "",
                        std::string("cannot open the scenario file: ") + std::strerror(errno));
  }
  std::ostringstream text;
  text << file.rdbuf();
  return parseScenario(text.str(), path);
}

std::string scenarioToYaml(const ScenarioSettings& settings) {
  YAML::Emitter out;
  out << YAML::Comment("dnmpc scenario, every field explicit (scenarioToYaml)") << YAML::Newline;
  writeValue(out, settings);
  return std::string(out.c_str()) + "\n";
}

}  // namespace dnmpc
