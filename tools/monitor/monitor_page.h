// The web page (tools/monitor/web/monitor.html), compiled into dnmpc-monitor by
// tools/monitor/embed_page.cmake at build time: the page the monitor serves is always the one
// of its source tree, and nothing is read from disk at run time.
#pragma once

namespace dnmpc::monitor {

extern const char* const kMonitorPage;

}  // namespace dnmpc::monitor
