#include "tools/monitor/terminal_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace dnmpc::monitor {
namespace {

constexpr const char* kClear = "\x1b[H\x1b[2J";
constexpr const char* kRed = "\x1b[1;31m";
constexpr const char* kBold = "\x1b[1m";
constexpr const char* kReset = "\x1b[0m";

std::string format(const char* pattern, double value) {
  if (!std::isfinite(value)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

std::string planAges(const AgentStatus& agent) {
  std::string text;
  for (const auto& [origin, age_s] : agent.plan_age_s) {
    text += (text.empty() ? "" : " ") + std::to_string(origin) + ":" + format("%.2f", age_s);
  }
  return text.empty() ? "-" : text;
}

std::string pairText(const PairDistance& pair) {
  return std::to_string(pair.first_id) + "-" + std::to_string(pair.second_id) + " " +
         format("%.2f", pair.distance_m) + " m";
}

std::string summary(const Snapshot& snapshot) {
  int heard = 0;
  for (const AgentStatus& agent : snapshot.agents) heard += agent.heard ? 1 : 0;
  std::string line = "dnmpc-monitor  " + snapshot.scenario_name + "  t " +
                     format("%.1f", snapshot.t_s) + " s  step " + std::to_string(snapshot.step) +
                     "  agents " + std::to_string(heard) + "/" +
                     std::to_string(snapshot.agents.size()) + "  records " +
                     std::to_string(snapshot.records);
  std::uint64_t dropped = 0;
  for (const auto& [reason, count] : snapshot.dropped) dropped += count;
  line += "  dropped " + std::to_string(dropped) + "  missed " +
          std::to_string(snapshot.missed_steps);
  if (snapshot.all_finished) line += "  (run finished)";
  return line;
}

std::string closestText(const Snapshot& snapshot) {
  std::string line = "closest pair: " + (snapshot.closest ? pairText(*snapshot.closest) : "-") +
                     "   R_min " + format("%.2f", snapshot.safety_radius_m) + " m";
  if (snapshot.too_close.empty()) return line + "   no pair inside R_min";
  line += "   INSIDE R_min:";
  for (const PairDistance& pair : snapshot.too_close) line += " " + pairText(pair);
  return line;
}

}  // namespace

std::string agentState(const AgentStatus& agent) {
  if (!agent.heard) return "waiting";
  if (agent.finished) return "finished";
  if (agent.wall_age_s > kSilentAfterS) return "silent";
  return agent.fallback ? "fallback" : "flying";
}

std::string renderTable(const Snapshot& snapshot, const TerminalSize& size) {
  std::set<int> too_close;
  for (const PairDistance& pair : snapshot.too_close) {
    too_close.insert(pair.first_id);
    too_close.insert(pair.second_id);
  }
  std::set<int> closest;
  if (snapshot.closest) closest = {snapshot.closest->first_id, snapshot.closest->second_id};

  std::string screen = kClear;
  screen += summary(snapshot) + "\n";
  const bool alarm = !snapshot.too_close.empty();
  screen += std::string(alarm ? kRed : kBold) + closestText(snapshot) + kReset + "\n\n";
  char line[512];
  std::snprintf(line, sizeof line, "%5s %-8s %6s %7s %7s %6s %5s %5s %-8s %8s  %s\n", "agent",
                "state", "step", "t_s", "m/s", "solve", "fallb", "overr", "nearest", "dist_m",
                "plan age s (from:age)");
  screen += std::string(kBold) + line + kReset;
  // Header lines above, one line below for what was left out.
  const int room = std::max(1, size.rows - 5);
  int shown = 0;
  for (const AgentStatus& agent : snapshot.agents) {
    if (shown == room) break;
    ++shown;
    std::snprintf(line, sizeof line, "%5d %-8s %6s %7s %7s %6s %5llu %5llu %-8s %8s  %s", agent.id,
                  agentState(agent).c_str(),
                  agent.heard ? std::to_string(agent.step).c_str() : "-",
                  agent.heard ? format("%.1f", agent.t_s).c_str() : "-",
                  agent.heard ? format("%.2f", agent.speed_mps).c_str() : "-",
                  agent.heard ? format("%.1f", agent.solve_ms).c_str() : "-",
                  static_cast<unsigned long long>(agent.fallbacks),
                  static_cast<unsigned long long>(agent.overruns),
                  agent.nearest_id >= 0 ? std::to_string(agent.nearest_id).c_str() : "-",
                  format("%.2f", agent.nearest_m).c_str(), planAges(agent).c_str());
    std::string row = line;
    if (static_cast<int>(row.size()) > size.columns) row.resize(std::max(0, size.columns));
    if (too_close.count(agent.id) > 0) {
      row = kRed + row + kReset;
    } else if (closest.count(agent.id) > 0) {
      row = kBold + row + kReset;
    }
    screen += row + "\n";
  }
  const int left_out = static_cast<int>(snapshot.agents.size()) - shown;
  if (left_out > 0) {
    screen += "... " + std::to_string(left_out) + " more agents (a taller terminal shows them)\n";
  }
  return screen;
}

std::string renderPlain(const Snapshot& snapshot) {
  std::string text = summary(snapshot) + "\n" + closestText(snapshot) + "\n";
  for (const AgentStatus& agent : snapshot.agents) {
    if (!agent.heard) continue;
    char line[512];
    std::snprintf(line, sizeof line,
                  "agent %d %s step %llu t %s s x %s m y %s m speed %s m/s solve %s ms "
                  "fallbacks %llu overruns %llu nearest %s at %s m plan ages %s\n",
                  agent.id, agentState(agent).c_str(),
                  static_cast<unsigned long long>(agent.step), format("%.2f", agent.t_s).c_str(),
                  format("%.3f", agent.state(kX)).c_str(), format("%.3f", agent.state(kY)).c_str(),
                  format("%.3f", agent.speed_mps).c_str(), format("%.1f", agent.solve_ms).c_str(),
                  static_cast<unsigned long long>(agent.fallbacks),
                  static_cast<unsigned long long>(agent.overruns),
                  agent.nearest_id >= 0 ? std::to_string(agent.nearest_id).c_str() : "-",
                  format("%.2f", agent.nearest_m).c_str(), planAges(agent).c_str());
    text += line;
  }
  return text;
}

}  // namespace dnmpc::monitor
