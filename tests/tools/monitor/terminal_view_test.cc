// The terminal view (tools/monitor/terminal_view.h): the table highlights the pairs inside
// R_min and the closest pair, fits the terminal's height, and the plain lines have no escape
// code at all.
#include "tools/monitor/terminal_view.h"

#include <gtest/gtest.h>

namespace dnmpc::monitor {
namespace {

Snapshot fourAgents() {
  FleetLayout layout;
  layout.scenario_name = "four";
  layout.agent_ids = {1, 2, 3, 4};
  layout.in_neighbours = {{1, {}}, {2, {1}}, {3, {2}}, {4, {3}}};
  layout.safety_radius_m = 5.0;
  layout.sample_time_s = 0.1;
  FleetView view(layout);
  const double xs[] = {0.0, 2.0, 20.0, 26.0};  // 1-2 inside R_min, 3-4 6 m apart
  for (int id = 1; id <= 4; ++id) {
    AgentStepLog log;
    log.agent_id = id;
    log.step = 3;
    log.report.stamp_ns = 300'000'000;
    log.report.state << xs[id - 1], 1.0, 0.0, 0.0, 0.0, 0.0;
    view.add(log, 0.0);
  }
  return view.snapshot(0.0);
}

std::string lineOf(const std::string& text, const std::string& start) {
  std::size_t position = 0;
  while (position < text.size()) {
    const std::size_t end = text.find('\n', position);
    const std::string line = text.substr(position, end - position);
    if (line.find(start) != std::string::npos) return line;
    if (end == std::string::npos) break;
    position = end + 1;
  }
  return "";
}

TEST(TerminalView, PairsInsideRMinAreRedAndNamed) {
  const Snapshot snapshot = fourAgents();
  const std::string table = renderTable(snapshot, {40, 160});
  EXPECT_EQ(table.rfind("\x1b[H\x1b[2J", 0), 0u);  // redrawn in place
  EXPECT_NE(table.find("INSIDE R_min: 1-2 2.00 m"), std::string::npos) << table;
  EXPECT_NE(table.find("closest pair: 1-2 2.00 m"), std::string::npos);
  // Agents 1 and 2 are red, 3 and 4 plain.
  EXPECT_NE(table.find("\x1b[1;31m    1 flying"), std::string::npos) << table;
  EXPECT_NE(table.find("\x1b[1;31m    2 flying"), std::string::npos);
  EXPECT_NE(table.find("\n    3 flying"), std::string::npos);
  // Agent 4's in-neighbour 3 sent nothing accepted yet: its plan age is unknown.
  EXPECT_NE(lineOf(table, "    4 flying").find("3:-"), std::string::npos);
}

TEST(TerminalView, TheTableFitsTheTerminal) {
  const std::string table = renderTable(fourAgents(), {7, 80});  // room for 2 agent rows
  EXPECT_NE(table.find("    2 flying"), std::string::npos);
  EXPECT_EQ(table.find("    3 flying"), std::string::npos);
  EXPECT_NE(table.find("... 2 more agents"), std::string::npos);
}

TEST(TerminalView, PlainLinesHaveNoEscapeCodes) {
  const std::string text = renderPlain(fourAgents());
  EXPECT_EQ(text.find('\x1b'), std::string::npos);
  EXPECT_NE(text.find("agent 3 flying step 3 t 0.30 s x 20.000 m y 0.000 m speed 1.000 m/s"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("nearest 4 at 6.00 m"), std::string::npos);
}

TEST(TerminalView, StatesOfTheAgents) {
  AgentStatus agent;
  EXPECT_EQ(agentState(agent), "waiting");
  agent.heard = true;
  EXPECT_EQ(agentState(agent), "flying");
  agent.fallback = true;
  EXPECT_EQ(agentState(agent), "fallback");
  agent.wall_age_s = kSilentAfterS + 0.1;
  EXPECT_EQ(agentState(agent), "silent");
  agent.finished = true;
  EXPECT_EQ(agentState(agent), "finished");
}

}  // namespace
}  // namespace dnmpc::monitor
