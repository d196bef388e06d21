#include "tools/bench/recorded_plans.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "common/core/types.h"

namespace dnmpc::bench {

namespace {

constexpr int kColumnCount = 9;
const char* const kColumnNames[kColumnCount] = {
    "stamp_s", "agent", "step", "x_m", "vx_mps", "y_m", "vy_mps", "theta_rad", "omega_radps"};

struct Row {
  double stamp_s = 0.0;
  long agent = 0;
  long step = 0;
  State state = State::Zero();
};

class RowParser {
 public:
  explicit RowParser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(long line, int column, const std::string& what) const {
    std::ostringstream message;
    message << source_ << " line " << line;
    if (column > 0) message << ", column " << column << " (" << kColumnNames[column - 1] << ")";
    message << ": " << what;
    throw std::invalid_argument(message.str());
  }

  Row parse(const std::string& text, long line) const {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream stream(text);
    while (std::getline(stream, field, ',')) fields.push_back(field);
    if (!text.empty() && text.back() == ',') fields.emplace_back();
    if (static_cast<int>(fields.size()) != kColumnCount) {
      fail(line, 0,
           "expected " + std::to_string(kColumnCount) + " comma-separated columns, found " +
               std::to_string(fields.size()));
    }
    Row row;
    row.stamp_s = number(fields[0], line, 1);
    row.agent = integer(fields[1], line, 2);
    row.step = integer(fields[2], line, 3);
    for (int i = 0; i < kStateSize; ++i) row.state(i) = number(fields[3 + i], line, 4 + i);
    return row;
  }

 private:
  double number(const std::string& text, long line, int column) const {
    const char* begin = text.c_str();
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(begin, &end);
    if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
      fail(line, column, "expected a finite number, found \"" + text + "\"");
    }
    return value;
  }

  long integer(const std::string& text, long line, int column) const {
    const char* begin = text.c_str();
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(begin, &end, 10);
    if (end == begin || *end != '\0' || errno == ERANGE) {
      fail(line, column, "expected an integer, found \"" + text + "\"");
    }
    return value;
  }

  std::string source_;
};

}  // namespace

std::vector<PlanSequence> readRecordedPlans(std::istream& csv, double sample_time_s,
                                            const std::string& source_name) {
  if (!std::isfinite(sample_time_s) || !(sample_time_s > 0.0)) {
    throw std::invalid_argument("--sample-time-s must be finite and > 0");
  }
  const RowParser parser(source_name);
  std::string text;
  long line = 0;
  if (!std::getline(csv, text)) parser.fail(1, 0, "empty file, expected the header");
  ++line;
  if (!text.empty() && text.back() == '\r') text.pop_back();
  if (text != kPlansCsvHeader) {
    parser.fail(
        1, 0,
        std::string("expected the header \"") + kPlansCsvHeader + "\", found \"" + text + "\"");
  }

  std::map<long, std::size_t> sequence_of_agent;
  std::vector<PlanSequence> sequences;
  std::vector<State> samples;
  Row first;  // step-0 row of the plan being read
  long first_line = 0;
  long previous_step = -1;
  auto finish_plan = [&](long at_line) {
    if (samples.empty()) return;
    if (samples.size() < 2) {
      parser.fail(at_line, 0,
                  "the plan that starts on line " + std::to_string(first_line) +
                      " has a single sample; expected steps 0..N_p with N_p >= 1");
    }
    PlannedTrajectory plan;
    plan.stamp_ns = std::llround(first.stamp_s * 1e9);
    plan.sample_time_s = sample_time_s;
    plan.states.resize(kStateSize, static_cast<Eigen::Index>(samples.size()));
    for (std::size_t k = 0; k < samples.size(); ++k) {
      plan.states.col(static_cast<Eigen::Index>(k)) = samples[k];
    }
    auto [entry, inserted] = sequence_of_agent.emplace(first.agent, sequences.size());
    if (inserted) {
      PlanSequence sequence;
      sequence.family = "recorded";
      sequence.label = "agent " + std::to_string(first.agent);
      sequences.push_back(std::move(sequence));
    }
    sequences[entry->second].plans.push_back(std::move(plan));
    samples.clear();
  };

  while (std::getline(csv, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty()) continue;
    const Row row = parser.parse(text, line);
    if (row.step == 0) {
      finish_plan(line);
      first = row;
      first_line = line;
    } else {
      if (samples.empty()) {
        parser.fail(line, 3, "expected step 0 to start a plan, found " + std::to_string(row.step));
      }
      if (row.step != previous_step + 1) {
        parser.fail(line, 3,
                    "expected step " + std::to_string(previous_step + 1) +
                        " (rows of one plan are consecutive), found " + std::to_string(row.step));
      }
      if (row.agent != first.agent) {
        parser.fail(line, 2,
                    "expected agent " + std::to_string(first.agent) +
                        " of the plan started on line " + std::to_string(first_line) + ", found " +
                        std::to_string(row.agent));
      }
      if (row.stamp_s != first.stamp_s) {
        parser.fail(line, 1,
                    "expected the stamp of the plan started on line " + std::to_string(first_line) +
                        ", found a different one");
      }
    }
    if (static_cast<long>(samples.size()) > 10000) {
      parser.fail(line, 3, "plan longer than 10000 steps");
    }
    samples.push_back(row.state);
    previous_step = row.step;
  }
  finish_plan(line);
  if (sequences.empty()) parser.fail(line, 0, "no plans after the header");
  return sequences;
}

std::vector<PlanSequence> readRecordedPlansFromRun(const std::string& run_directory,
                                                   double sample_time_s) {
  const std::string path = run_directory + "/plans.csv";
  std::ifstream file(path);
  if (!file) throw std::invalid_argument("cannot open " + path + " (--plans RUN_DIR)");
  return readRecordedPlans(file, sample_time_s, path);
}

}  // namespace dnmpc::bench
