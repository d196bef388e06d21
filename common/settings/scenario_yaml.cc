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

#include "common/settings/scenario_keys.h"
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
// One table per settings struct drives reading, writing and the documentation, so every field
// that is read is also written (the round trip), the allowed keys listed in errors are the real
// ones, and every key has its unit, range and meaning (KeyDoc, scenarioKeys()).

template <typename Struct>
struct Field {
  std::string name;
  std::function<void(const Reader&, const YAML::Node&, const std::string&, Struct*)> read;
  std::function<void(YAML::Emitter&, const Struct&)> write;
  // Appends this key (at the given path) and, for a mapping, its keys to the list.
  std::function<void(const std::string&, std::vector<ScenarioKey>*)> list;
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

// ---------------------------------------------------------------------------------------------
// Listing helpers (scenarioKeys): the type of a value as the documentation names it, and the
// keys inside a mapping.

std::string typeOf(const double*) { return "number"; }
std::string typeOf(const int*) { return "integer"; }
std::string typeOf(const std::uint64_t*) { return "integer >= 0"; }
std::string typeOf(const bool*) { return "true or false"; }
std::string typeOf(const std::string*) { return "string"; }
template <int Size>
std::string typeOf(const Eigen::Matrix<double, Size, 1>*) {
  return "sequence of " + std::to_string(Size) + " numbers";
}
std::string typeOf(const std::vector<int>*) { return "sequence of agent ids"; }
std::string typeOf(const std::vector<Vector2>*) { return "sequence of [x, y] points"; }
std::string typeOf(const std::vector<AgentSettings>*) { return "sequence of agents (mappings)"; }
template <typename Struct>
std::string typeOf(const Struct*) {
  if constexpr (std::is_enum_v<Struct>) {
    std::string names;
    for (const std::string& name : settingNames<Struct>()) {
      names += (names.empty() ? "" : ", ") + name;
    }
    return "one of: " + names;
  } else {
    return "mapping";
  }
}

template <typename Value>
constexpr bool isNumber() {
  return std::is_same_v<Value, double> || std::is_same_v<Value, int> ||
         std::is_same_v<Value, std::uint64_t> || std::is_same_v<Value, Vector2> ||
         std::is_same_v<Value, State> ||
         std::is_same_v<Value, Eigen::Matrix<double, kInputSize, 1>>;
}

// A settings struct written as a mapping (its keys are listed after it).
template <typename Value>
constexpr bool isMapping() {
  return std::is_class_v<Value> && !std::is_same_v<Value, std::string> && !isNumber<Value>() &&
         !std::is_same_v<Value, std::vector<int>> && !std::is_same_v<Value, std::vector<Vector2>> &&
         !std::is_same_v<Value, std::vector<AgentSettings>>;
}

template <typename Struct>
void appendKeys(const std::string& path, std::vector<ScenarioKey>* keys);

// A leaf has no keys inside; a mapping has its table's; agents have AgentSettings' at agents[].
template <typename Value>
void appendInnerKeys(const std::string& path, std::vector<ScenarioKey>* keys) {
  if constexpr (std::is_same_v<Value, std::vector<AgentSettings>>) {
    appendKeys<AgentSettings>(path + "[]", keys);
  } else if constexpr (isMapping<Value>()) {
    appendKeys<Value>(path, keys);
  }
}

// The default as YAML text; empty for a mapping (its keys have their defaults).
template <typename Value>
std::string defaultText(const Value& value) {
  if constexpr (isMapping<Value>()) {
    return "";
  } else {
    YAML::Emitter out;
    out << YAML::Flow;
    writeValue(out, value);
    return out.c_str();
  }
}

template <typename Struct, typename Value>
Field<Struct> field(const std::string& name, Value Struct::*member, const KeyDoc& doc) {
  return Field<Struct>{
      name,
      [member](const Reader& reader, const YAML::Node& node, const std::string& path,
               Struct* object) { readValue(reader, node, path, &(object->*member)); },
      [member](YAML::Emitter& out, const Struct& object) { writeValue(out, object.*member); },
      [member, doc](const std::string& path, std::vector<ScenarioKey>* keys) {
        const Struct defaults{};
        ScenarioKey key;
        key.path = path;
        key.type = typeOf(static_cast<const Value*>(nullptr));
        key.default_text = defaultText(defaults.*member);
        key.is_number = isNumber<Value>();
        key.is_integer = std::is_same_v<Value, int> || std::is_same_v<Value, std::uint64_t>;
        key.doc = doc;
        keys->push_back(key);
        appendInnerKeys<Value>(path, keys);
      }};
}

template <typename Struct>
void appendKeys(const std::string& path, std::vector<ScenarioKey>* keys) {
  for (const Field<Struct>& entry : fieldsOf<Struct>()) {
    entry.list(joinPath(path, entry.name), keys);
  }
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
      field("mass_kg", &S::mass_kg, keyDoc("kg", above(0), "mass m")),
      field("yaw_inertia_kgm2", &S::yaw_inertia_kgm2, keyDoc("kg m^2", above(0), "yaw inertia J")),
      field("linear_damping_nspm", &S::linear_damping_nspm,
            keyDoc("N s/m", above(0), "translational drag mu_1")),
      field("yaw_damping_nmsprad", &S::yaw_damping_nmsprad,
            keyDoc("N m s/rad", above(0), "rotational drag mu_2")),
      field("thruster_arm_m", &S::thruster_arm_m,
            keyDoc("m", above(0), "r_v, lateral offset of each thruster from the centre line")),
  };
  return fields;
}

template <>
const std::vector<Field<AgentSettings>>& fieldsOf<AgentSettings>() {
  using S = AgentSettings;
  static const std::vector<Field<S>> fields{
      field("id", &S::id,
            keyDoc("", atLeast(0), "unique agent id (the paper numbers A1..A5)")
                .withAlso("unique among the agents")),
      field("role", &S::role,
            keyDoc("leader: flies mission.waypoints_m; follower: tracks the leader's plan plus "
                   "its formation offset; independent: flies its own waypoints_m")
                .withAlso("exactly one leader when there are followers")),
      field("initial_state", &S::initial_state,
            keyDoc("m, m/s, m, m/s, rad, rad/s", anyValue(),
                   "(x, x_dot, y, y_dot, theta, theta_dot) at t = 0")),
      field("vehicle", &S::vehicle,
            keyDoc("the hovercraft's physical parameters (optional: the defaults below)")),
      field("formation_offset_m", &S::formation_offset_m,
            keyDoc("m", anyValue(),
                   "desired position in the leader's body frame (x forward, y to the left)")
                .withAlso("[0, 0] for the leader")),
      field("in_neighbours", &S::in_neighbours,
            keyDoc("ids of the agents whose planned trajectories this agent receives")
                .withAlso("known ids, not its own, none twice; every follower reachable from the "
                          "leader through them")),
      field("waypoints_m", &S::waypoints_m,
            keyDoc("m", anyValue(), "own path of an independent agent")
                .withAlso("at least 2 points, consecutive ones distinct, for role independent "
                          "only")),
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
      field("waypoints_m", &S::waypoints_m,
            keyDoc("m", anyValue(), "the leader's path, a polyline")
                .withAlso("at least 2 points when there is a leader, consecutive ones distinct")),
      field("cruise_speed_mps", &S::cruise_speed_mps,
            keyDoc("m/s", above(0), "reference speed along the path")
                .withAlso("< constraints.max_speed_mps")),
      field("max_reference_lead_m", &S::max_reference_lead_m,
            keyDoc("m", atLeast(0),
                   "> 0: a waypoint-tracking agent's reference stays at most this far ahead of "
                   "the nearest point of its path and never moves back; 0: the reference runs "
                   "on the clock (the paper)")),
  };
  return fields;
}

template <>
const std::vector<Field<HorizonSettings>>& fieldsOf<HorizonSettings>() {
  using S = HorizonSettings;
  static const std::vector<Field<S>> fields{
      field("sample_time_s", &S::sample_time_s, keyDoc("s", above(0), "sample time T")),
      field("prediction_steps", &S::prediction_steps,
            keyDoc("", atLeast(1), "prediction horizon N_p, in steps")),
      field("control_steps", &S::control_steps,
            keyDoc("", atLeast(1), "control horizon N_c, in steps; later inputs from k_f")
                .withAlso("<= horizon.prediction_steps")),
  };
  return fields;
}

template <>
const std::vector<Field<WeightSettings>>& fieldsOf<WeightSettings>() {
  using S = WeightSettings;
  static const std::vector<Field<S>> fields{
      field("state_weight_diag", &S::state_weight_diag,
            keyDoc("", atLeast(0), "diagonal of Q over (x, x_dot, y, y_dot, theta, theta_dot)")),
      field("input_weight_diag", &S::input_weight_diag,
            keyDoc("", atLeast(0), "diagonal of R over (u_R, u_L)")),
      field("neighbour_weight_scale", &S::neighbour_weight_scale,
            keyDoc("", atLeast(0), "S^ij = scale x Q for follower neighbours")),
      field("leader_neighbour_weight_scale", &S::leader_neighbour_weight_scale,
            keyDoc("", atLeast(0), "S^1j = scale x S^ij for the leader as neighbour")),
      field("terminal_method", &S::terminal_method,
            keyDoc("terminal ingredients: lqr (Lyapunov equation) or lmi (Problem 2)")),
      field("cost_frame", &S::cost_frame,
            keyDoc("frame of Q and S^ij: reference (along and across the reference's heading) "
                   "or world (world x and y, the paper as printed)")),
      field("auxiliary_input_weight_scale", &S::auxiliary_input_weight_scale,
            keyDoc("", atLeast(1),
                   "the auxiliary law k_f and Q_f are designed with R_aux = scale x R")),
  };
  return fields;
}

template <>
const std::vector<Field<ConstraintSettings>>& fieldsOf<ConstraintSettings>() {
  using S = ConstraintSettings;
  static const std::vector<Field<S>> fields{
      field("max_thrust_n", &S::max_thrust_n, keyDoc("N", above(0), "|u_R|, |u_L| <= this")),
      field("max_yaw_rate_radps", &S::max_yaw_rate_radps,
            keyDoc("rad/s", above(0), "|theta_dot| <= this")),
      field("max_speed_mps", &S::max_speed_mps,
            keyDoc("m/s", above(0), "v_max, used by the collision filter design")),
  };
  return fields;
}

template <>
const std::vector<Field<DelaySettings>>& fieldsOf<DelaySettings>() {
  using S = DelaySettings;
  static const std::vector<Field<S>> fields{
      field("distribution", &S::distribution,
            keyDoc("simulated network delay: uniform in [min, max], fixed (= max) or none")),
      field("min_delay_s", &S::min_delay_s, keyDoc("s", atLeast(0), "smallest delay (T)")),
      field("max_delay_s", &S::max_delay_s,
            keyDoc("s", atLeast(0), "largest delay (6T)").withAlso(">= delay.min_delay_s")),
      field("per_hop", &S::per_hop, keyDoc("relayed packets draw one delay per hop")),
      field("loss_threshold_s", &S::loss_threshold_s,
            keyDoc("s", above(0),
                   "a packet older than this on arrival is dropped as lost (the default keeps "
                   "two hops of the largest delay; the paper's R_min / v_max = 0.125 s would "
                   "drop almost all)")),
      field("seed", &S::seed, keyDoc("keys the counter-based delay RNG")),
  };
  return fields;
}

template <>
const std::vector<Field<CodecSettings>>& fieldsOf<CodecSettings>() {
  using S = CodecSettings;
  static const std::vector<Field<S>> fields{
      field("kind", &S::kind,
            keyDoc("trajectory compression: nn (the paper's network), chebyshev or raw")),
      field("nn_hidden_neurons", &S::nn_hidden_neurons,
            keyDoc("", atLeast(1), "H_L; 6 gives the paper's 84 weights and biases")),
      field("nn_max_iterations", &S::nn_max_iterations,
            keyDoc("", atLeast(1), "Levenberg-Marquardt iterations per warm-started fit")),
      field("chebyshev_coefficients", &S::chebyshev_coefficients,
            keyDoc("", atLeast(1), "per state; 6 x 14 = 84 floats, the paper's budget")),
  };
  return fields;
}

template <>
const std::vector<Field<CollisionSettings>>& fieldsOf<CollisionSettings>() {
  using S = CollisionSettings;
  static const std::vector<Field<S>> fields{
      field("enabled", &S::enabled, keyDoc("false: no collision potential (ablation)")),
      field("safety_radius_m", &S::safety_radius_m, keyDoc("m", above(0), "R_min")),
      field("filter", &S::filter,
            keyDoc("the potential's filter weights: spatial (decreasing with distance, "
                   "Corollary 1), average or forgetting (ablations)")),
      field("design_margin", &S::design_margin, keyDoc("", above(1), "b_bar of Corollary 1")),
      field("min_weight_ratio", &S::min_weight_ratio,
            keyDoc("", atLeast(1), "lambda_max / lambda_min used when a_t gives less")),
      field("forgetting_factor", &S::forgetting_factor,
            keyDoc("", aboveAtMost(0, 1), "per step, for filter forgetting")),
      field("potential_cost_floor", &S::potential_cost_floor,
            keyDoc("", atLeast(0),
                   "J_0 in (J + J_0)(1 + Phi); 0 is the paper's J (1 + Phi), which gives no "
                   "repulsion to an agent on its reference")
                .withNote("the paper scenarios (paper_*.yaml) set 1e5 and crossing_potential.yaml "
                          "1e4: with the default 0, followers come inside R_min at the "
                          "formation's corners (closest 4.12 m against R_min 5 m in "
                          "paper_weak)")),
      field("mode", &S::mode,
            keyDoc("how separation is kept: potential (the paper's soft penalty) or "
                   "constraints (separation rows with an exact-penalty slack; potential off)")),
      field("plan_age_margin_mps", &S::plan_age_margin_mps,
            keyDoc("m/s", atLeast(0), "constraints: margin per second of a decoded plan's age")),
      field("plan_age_margin_mps2", &S::plan_age_margin_mps2,
            keyDoc("m/s^2", atLeast(0), "constraints: margin term a^2 / 2 for a plan of age a")),
      field("prediction_margin_mps", &S::prediction_margin_mps,
            keyDoc("m/s", atLeast(0),
                   "constraints: margin per second since the sensed state of an agent without "
                   "a plan")),
      field("max_margin_m", &S::max_margin_m,
            keyDoc("m", atLeast(0), "constraints: cap on the age/prediction part of a margin")),
      field("clearance_m", &S::clearance_m,
            keyDoc("m", atLeast(0), "constraints: a constant added to every margin")
                .withNote("the crossings set 0.5 so that a row the slack must relax still "
                          "leaves room before R_min")),
      field("sensed_plan_correction", &S::sensed_plan_correction,
            keyDoc("constraints: shift a neighbour's plan by where it was off at its newest "
                   "sensed state")
                .withAlso("needs collision.sensing_radius_m > 0")),
      field("sensing_radius_m", &S::sensing_radius_m,
            keyDoc("m", atLeast(0),
                   "agents within this distance are sensed with or without a link; 0: only "
                   "agents with a plan count")),
      field("constraint_form", &S::constraint_form,
            keyDoc("constraints: half_planes (linear rows from the warm start) or distance (the "
                   "exact nonconvex row)")),
      field("activation_distance_m", &S::activation_distance_m,
            keyDoc("m", atLeast(0),
                   "constraints: a neighbour gets rows when the warm start comes within R_min + "
                   "margin + this")),
      field("constraint_penalty", &S::constraint_penalty,
            keyDoc("per m", above(0),
                   "constraints: exact penalty per metre of slack (per neighbour and step)")),
      field("constraint_penalty_ratio", &S::constraint_penalty_ratio,
            keyDoc("", atLeast(1),
                   "constraints: penalty at the first prediction step over the one at the last")),
      field("passing_offset_m", &S::passing_offset_m,
            keyDoc("m", atLeast(0),
                   "constraints, half_planes: normals taken this far to the right of the "
                   "relative velocity (pass on the right)")),
  };
  return fields;
}

template <>
const std::vector<Field<SimulationSettings>>& fieldsOf<SimulationSettings>() {
  using S = SimulationSettings;
  static const std::vector<Field<S>> fields{
      field("substeps", &S::substeps,
            keyDoc("", within(1, 1000), "RK4 steps of the plant per sample time T")),
      field("wind_force_n", &S::wind_force_n,
            keyDoc("N", anyValue(), "constant force on every vehicle, world frame")),
      field("gust_force_n", &S::gust_force_n,
            keyDoc("N", atLeast(0), "std. dev. of each gust force component")),
      field("gust_period_s", &S::gust_period_s,
            keyDoc("s", above(0), "a gust holds this long, then the next is drawn")),
      field("position_noise_m", &S::position_noise_m,
            keyDoc("m", atLeast(0), "std. dev. of the measured x and y")),
      field("velocity_noise_mps", &S::velocity_noise_mps,
            keyDoc("m/s", atLeast(0), "std. dev. of the measured x_dot and y_dot")),
      field("heading_noise_rad", &S::heading_noise_rad,
            keyDoc("rad", atLeast(0), "std. dev. of the measured theta")),
      field("yaw_rate_noise_radps", &S::yaw_rate_noise_radps,
            keyDoc("rad/s", atLeast(0), "std. dev. of the measured theta_dot")),
      field("mass_factor", &S::mass_factor,
            keyDoc("", above(0), "plant mass and yaw inertia = factor x the model's")),
      field("damping_factor", &S::damping_factor,
            keyDoc("", above(0), "plant dampings = factor x the model's")),
      field("thrust_limit_n", &S::thrust_limit_n,
            keyDoc("N", atLeast(0), "> 0: each thruster of the plant saturates here; 0: no limit")),
      field("seed", &S::seed, keyDoc("keys the plant's gusts and noise")),
  };
  return fields;
}

template <>
const std::vector<Field<EstimationSettings>>& fieldsOf<EstimationSettings>() {
  using S = EstimationSettings;
  static const std::vector<Field<S>> fields{
      field("disturbance_gain", &S::disturbance_gain,
            keyDoc("", within(0, 1),
                   "offset-free MPC: gain of the filtered one-step prediction error added to "
                   "the next solve's predictions; 0: off (the paper)")),
  };
  return fields;
}

template <>
const std::vector<Field<ScenarioSettings>>& fieldsOf<ScenarioSettings>() {
  using S = ScenarioSettings;
  static const std::vector<Field<S>> fields{
      field("name", &S::name, keyDoc("names run directories and reports").withAlso("not empty")),
      field("description", &S::description, keyDoc("free text")),
      field("duration_s", &S::duration_s, keyDoc("s", above(0), "simulated time")),
      field("agents", &S::agents, keyDoc("the vehicles").withAlso("at least one")),
      field("mission", &S::mission, keyDoc("the leader's mission")),
      field("horizon", &S::horizon, keyDoc("the NMPC horizons")),
      field("weights", &S::weights, keyDoc("cost weights (section V)")),
      field("constraints", &S::constraints, keyDoc("input and state limits")),
      field("delay", &S::delay,
            keyDoc("simulated network delay (the application's, not the kernel's)")),
      field("codec", &S::codec, keyDoc("trajectory compression of the plans on the wire")),
      field("collision", &S::collision,
            keyDoc("collision avoidance: the potential Phi, or separation constraints")),
      field("simulation", &S::simulation,
            keyDoc("the plant behind each controller; the defaults are the controllers' own "
                   "model exactly")),
      field("estimation", &S::estimation,
            keyDoc("what the controller estimates beyond the measured state")),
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

std::vector<ScenarioKey> scenarioKeys() {
  std::vector<ScenarioKey> keys;
  appendKeys<ScenarioSettings>("", &keys);
  return keys;
}

std::string scenarioToYaml(const ScenarioSettings& settings) {
  YAML::Emitter out;
  out << YAML::Comment("dnmpc scenario, every field explicit (scenarioToYaml)") << YAML::Newline;
  writeValue(out, settings);
  return std::string(out.c_str()) + "\n";
}

}  // namespace dnmpc
