// The terminal view of a snapshot (fleet_view.h): a table, one row per agent, redrawn in place
// on a terminal (ANSI escape codes: works over ssh), with the pairs inside R_min in red and the
// closest pair in bold; or plain lines, no escape code, when stdout is not a terminal.
#pragma once

#include <string>

#include "tools/monitor/fleet_view.h"

namespace dnmpc::monitor {

struct TerminalSize {
  int rows = 24;
  int columns = 100;
};

// The whole screen: clears it, then the header, the table (as many agent rows as fit in
// `size.rows`, then a line saying how many were left out) and the closest pair.
std::string renderTable(const Snapshot& snapshot, const TerminalSize& size);

// Plain text: a summary line, then one line per heard agent, every value labelled
// ("agent 3 step 12 t 1.2 s x 10.5 m y -3.25 m ..."), for logs and pipes.
std::string renderPlain(const Snapshot& snapshot);

// "flying", "fallback", "finished", "waiting" (never heard), "silent" (nothing for > 2 s).
std::string agentState(const AgentStatus& agent);
inline constexpr double kSilentAfterS = 2.0;

}  // namespace dnmpc::monitor
