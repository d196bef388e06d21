#include "tools/monitor/monitor.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>
#include <thread>

#include "common/dds/endpoints.h"
#include "common/dds/participant.h"
#include "tools/keys/keystore.h"
#include "tools/monitor/fleet_view.h"
#include "tools/monitor/run_replay.h"
#include "tools/monitor/snapshot_json.h"
#include "tools/monitor/terminal_view.h"

namespace dnmpc::monitor {
namespace {

using SteadyClock = std::chrono::steady_clock;

double secondsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

// The step logs' reader QoS with BEST_EFFORT delivery: it matches the agents' RELIABLE writers,
// which then send it every record once and expect no acknowledgement (topic_qos.h).
eprosima::fastdds::dds::DataReaderQos monitorLogReaderQos() {
  eprosima::fastdds::dds::DataReaderQos qos = TopicTraits<AgentStepLog>::readerQos();
  qos.reliability().kind = eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS;
  return qos;
}

TerminalSize terminalSize() {
  TerminalSize size;
  winsize window{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &window) == 0 && window.ws_row > 0) {
    size.rows = window.ws_row;
    size.columns = window.ws_col;
  }
  return size;
}

void put(std::FILE* file, double value) { std::fprintf(file, "%.12g", value); }

// One row per agent whose newest step changed since the previous snapshot; the first ten
// columns are those of trajectories.csv, formatted as the run writer does (%.12g), so that a
// snapshot row and the recorded row of the same agent and step are the same text.
class SnapshotsFile {
 public:
  explicit SnapshotsFile(const std::string& path) : file_(std::fopen(path.c_str(), "w")) {
    if (file_ == nullptr) throw std::runtime_error("--snapshots: cannot write '" + path + "'");
    std::fprintf(file_, "%s\n", kSnapshotsHeader);
  }
  ~SnapshotsFile() { std::fclose(file_); }
  SnapshotsFile(const SnapshotsFile&) = delete;
  SnapshotsFile& operator=(const SnapshotsFile&) = delete;

  void write(const Snapshot& snapshot) {
    for (const AgentStatus& agent : snapshot.agents) {
      if (!agent.heard) continue;
      const auto written = written_step_.find(agent.id);
      if (written != written_step_.end() && written->second == agent.step) continue;
      written_step_[agent.id] = agent.step;
      put(file_, static_cast<double>(agent.stamp_ns) * 1e-9);
      std::fprintf(file_, ",%d", agent.id);
      for (int i = 0; i < kStateSize; ++i) {
        std::fputc(',', file_);
        put(file_, agent.state(i));
      }
      for (int i = 0; i < kInputSize; ++i) {
        std::fputc(',', file_);
        put(file_, agent.input(i));
      }
      std::fprintf(file_, ",%llu,", static_cast<unsigned long long>(agent.step));
      put(file_, agent.speed_mps);
      std::fprintf(file_, ",%d,", agent.nearest_id);
      if (agent.nearest_id >= 0) put(file_, agent.nearest_m);
      std::fprintf(file_, ",%llu,%llu\n", static_cast<unsigned long long>(agent.fallbacks),
                   static_cast<unsigned long long>(agent.overruns));
    }
    std::fflush(file_);
  }

 private:
  std::FILE* file_;
  std::map<int, std::uint64_t> written_step_;
};

}  // namespace

int runLiveMonitor(const ScenarioSettings& scenario, const MonitorOptions& options,
                   const std::atomic<bool>& stop_requested) {
  const FleetLayout layout = fleetLayout(scenario);
  FleetView view(layout);
  std::unique_ptr<SnapshotsFile> snapshots;
  if (!options.snapshots_path.empty()) {
    snapshots = std::make_unique<SnapshotsFile>(options.snapshots_path);
  }
  std::unique_ptr<WebServer> web;
  if (options.http) {
    web = std::make_unique<WebServer>(options.http_address, metaJson(layout, PageMode::kLive));
    std::fprintf(stderr, "dnmpc-monitor: page at %s\n", web->url().c_str());
  }
  TerminalMode terminal = options.terminal;
  if (terminal == TerminalMode::kAuto) {
    terminal = isatty(STDOUT_FILENO) ? TerminalMode::kTable : TerminalMode::kPlain;
  }

  ParticipantOptions participant_options = participantOptionsFromEnvironment(
      options.domain_id, std::string(kMonitorParticipantPrefix) + "_" +
                             std::to_string(::getpid()) +
                             (options.partition.empty() ? "" : "@" + options.partition));
  participant_options.partition = options.partition;
  participant_options.keystore = options.keystore;
  participant_options.insecure = options.insecure;
  participant_options.identity = kMonitorIdentity;
  // The participant outlives its reader (declared first, destroyed last).
  DdsParticipant participant(participant_options);
  DdsReader<AgentStepLog> reader(participant, monitorLogReaderQos());
  std::fprintf(stderr, "dnmpc-monitor: watching %zu agents of '%s' (domain %d, partition '%s')\n",
               layout.agent_ids.size(), layout.scenario_name.c_str(), options.domain_id,
               options.partition.c_str());

  const auto started = SteadyClock::now();
  const auto period = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(1.0 / options.refresh_hz));
  auto next_refresh = started;
  std::vector<AgentStepLog> logs;
  std::uint64_t reader_drops = 0;
  std::pair<std::uint64_t, bool> plain_shown{~0ull, false};  // step and all finished
  bool cursor_hidden = false;
  int exit_code = 0;
  // Records are taken in a batch at each refresh (the reader queues up to 4096, 8 s of a fleet
  // of 50 at T = 0.1 s; the slowest refresh is 5 s), so the monitor wakes a few times a second
  // whatever the fleet's size, and every 50 ms to notice a stop.
  while (true) {
    const bool stopping = stop_requested.load();
    if (SteadyClock::now() < next_refresh && !stopping) {
      std::this_thread::sleep_for(std::min<SteadyClock::duration>(
          std::chrono::milliseconds(50), next_refresh - SteadyClock::now()));
      continue;
    }
    next_refresh += period;
    if (next_refresh < SteadyClock::now()) next_refresh = SteadyClock::now() + period;
    logs.clear();
    reader.take(&logs);
    const double now_s = secondsSince(started);
    for (const AgentStepLog& log : logs) view.add(log, now_s);
    const std::uint64_t dropped = reader.droppedCount();
    view.countDrop("queue_full", dropped - reader_drops);
    reader_drops = dropped;

    const Snapshot snapshot = view.snapshot(now_s);
    if (snapshots) snapshots->write(snapshot);
    if (web) web->publish(frameJson(snapshot));
    if (terminal == TerminalMode::kTable) {
      if (!cursor_hidden) std::fputs("\x1b[?25l", stdout);
      cursor_hidden = true;
      std::fputs(renderTable(snapshot, terminalSize()).c_str(), stdout);
      std::fflush(stdout);
    } else if (terminal == TerminalMode::kPlain && snapshot.records > 0 &&
               plain_shown != std::make_pair(snapshot.step, snapshot.all_finished)) {
      plain_shown = {snapshot.step, snapshot.all_finished};
      std::fputs(renderPlain(snapshot).c_str(), stdout);
      std::fflush(stdout);
    }
    if (options.wait_s > 0.0 && snapshot.records == 0 && now_s > options.wait_s) {
      std::fprintf(stderr, "dnmpc-monitor: no step record of any agent in %g s (is the fleet "
                   "running, in domain %d and partition '%s'?)\n",
                   options.wait_s, options.domain_id, options.partition.c_str());
      exit_code = 3;
      break;
    }
    if (stopping || (options.exit_when_finished && snapshot.all_finished)) break;
  }
  if (cursor_hidden) std::fputs("\x1b[?25h\n", stdout);
  const Snapshot last = view.snapshot(secondsSince(started));
  std::string drops;
  for (const auto& [reason, count] : last.dropped) {
    drops += (drops.empty() ? "" : ", ") + reason + " " + std::to_string(count);
  }
  std::fprintf(stderr, "dnmpc-monitor: %llu records taken, dropped: %s; %llu steps missed%s\n",
               static_cast<unsigned long long>(last.records), drops.empty() ? "none" : drops.c_str(),
               static_cast<unsigned long long>(last.missed_steps),
               last.all_finished ? "; the run finished" : "");
  return exit_code;
}

int runReplayServer(const std::string& run_directory, const HttpAddress& address,
                    const std::atomic<bool>& stop_requested) {
  const Replay replay = loadReplay(run_directory);
  WebServer web(address, metaJson(replay.layout, PageMode::kReplay));
  web.setFrames(framesJson(replay.frames), replay.frames.empty() ? "null" : replay.frames.back());
  std::fprintf(stderr, "dnmpc-monitor: replay of %s (%zu steps) at %s\n", run_directory.c_str(),
               replay.frames.size(), web.url().c_str());
  while (!stop_requested.load()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return 0;
}

}  // namespace dnmpc::monitor
