#include "tools/record/recorder.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "agent/daemon_protocol.h"
#include "common/dds/endpoints.h"
#include "common/dds/participant.h"
#include "common/dds/security.h"
#include "common/rundir/recorder_summary.h"
#include "common/rundir/run_writer.h"
#include "common/settings/scenario_graph.h"
#include "common/settings/scenario_yaml.h"
#include "tools/record/recording_assembler.h"

namespace dnmpc {
namespace {

using SteadyClock = std::chrono::steady_clock;
constexpr std::chrono::milliseconds kLivenessPeriod{200};
constexpr std::chrono::seconds kWaitingMessagePeriod{5};

double secondsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

// "2.5" rather than std::to_string's "2.500000".
std::string secondsText(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", seconds);
  return text;
}

struct Interrupted {};

ParticipantOptions participantOptions(const RecorderOptions& options) {
  ParticipantOptions participant = participantOptionsFromEnvironment(
      options.domain_id, recorderParticipantName(options.partition));
  participant.partition = options.partition;
  participant.keystore = options.keystore;
  participant.insecure = options.insecure;
  participant.identity = kRecorderIdentity;
  return participant;
}

class Recorder {
 public:
  Recorder(const ScenarioSettings& scenario, const RecorderOptions& options,
           const std::atomic<bool>& stop_requested)
      : scenario_(scenario),
        options_(options),
        stop_requested_(stop_requested),
        started_(SteadyClock::now()),
        steps_(runStepCount(scenario, options.duration_s)),
        sample_time_ns_(sampleTimeNs(scenario)),
        writer_(options.out_dir, options.plan_every_steps),
        daemon_csv_(options.out_dir + "/daemon.csv", std::ios::trunc),
        participant_(participantOptions(options)),
        log_reader_(participant_) {
    if (!daemon_csv_) throw std::runtime_error("cannot write '" + options.out_dir + "/daemon.csv'");
    writer_.writeScenarioYaml(scenarioToYaml(scenario));
    for (const AgentSettings& agent : scenario.agents) ids_.push_back(agent.id);
    if (leaderId(scenario) >= 0) {
      // The mission in force and every live change (dnmpc-mission), as the leader publishes them.
      const std::string path = options.out_dir + "/missions.csv";
      missions_csv_.open(path, std::ios::trunc);
      if (!missions_csv_) throw std::runtime_error("cannot write '" + path + "'");
      missions_csv_ << kMissionsHeader << '\n';
      mission_reader_ = std::make_unique<DdsReader<MissionMessage>>(participant_);
    }
    assembler_ = std::make_unique<RecordingAssembler>(ids_, &writer_, &daemon_csv_);
    if (options.clock) {
      tick_writer_ = std::make_unique<DdsWriter<ClockTick>>(participant_);
      done_reader_ = std::make_unique<DdsReader<StepDone>>(participant_);
    } else {
      // Real time: the run's start and, for an agent given up on, where its vehicle was left.
      start_reader_ = std::make_unique<DdsReader<RunStart>>(participant_);
      resume_writer_ = std::make_unique<DdsWriter<ResumePoint>>(participant_);
    }
  }

  int run() {
    int exit_code = 0;
    try {
      exit_code = options_.clock ? runClock() : runListener();
    } catch (const Interrupted&) {
      note("stopped by a signal; writing what was received");
    }
    takeLogs();
    assembler_->writeAll();
    printProgress(true);
    writeSummary();
    return exit_code;
  }

 private:

  void note(const std::string& message) const {
    if (progress_shown_) std::fprintf(stderr, "\n");
    progress_shown_ = false;
    std::fprintf(stderr, "dnmpc-record: %s\n", message.c_str());
  }

  void checkStop() const {
    if (stop_requested_.load()) throw Interrupted{};
  }

  void takeLogs() {
    if (mission_reader_) {
      missions_.clear();
      mission_reader_->take(&missions_);
      for (const MissionMessage& mission : missions_) {
        if (mission.leader_id != leaderId(scenario_) ||
            (missions_written_ > 0 && mission.mission_id <= newest_mission_)) {
          continue;  // a repeat, or not the fleet's leader
        }
        missions_csv_ << missionRow(mission) << '\n' << std::flush;
        if (missions_written_ > 0) {
          note("mission " + std::to_string(mission.mission_id) + " in force from t = " +
               std::to_string(static_cast<double>(mission.effective_ns) * 1e-9) + " s");
        }
        newest_mission_ = mission.mission_id;
        ++missions_written_;
      }
    }
    logs_.clear();
    log_reader_.take(&logs_);
    for (AgentStepLog& log : logs_) {
      if (!log.final_record) {
        const int id = log.agent_id;
        // Real time: the first record of an agent given up on, from after its last one, is
        // its restarted process (--rejoin): it is recorded again from this step on.
        if (!options_.clock && resume_published_.count(id) > 0 && assembler_->isGone(id) &&
            log.step >= assembler_->nextStep() &&
            (last_record_.count(id) == 0 || log.step > last_record_[id].step)) {
          assembler_->markBack(id, log.step);
          resume_published_.erase(id);
          // Its participant is discovered (its data arrived): known from now on, so that the
          // next liveness check does not take it for yet another restart.
          for (const DiscoveredParticipant& p : participant_.discoveredParticipants()) {
            if (p.name == agentParticipantName(id, options_.partition)) {
              guids_[id].insert(p.guid_prefix);
            }
          }
          rejoined_.push_back(id);
          note("agent " + std::to_string(id) + " rejoined at step " + std::to_string(log.step));
        }
        auto& up_to = logged_up_to_[id];
        up_to = std::max(up_to, log.step + 1);
        auto& last = last_record_[id];
        if (!last.recorded || log.step >= last.step) {
          last.agent_id = id;
          last.recorded = true;
          last.step = log.step;
          last.state = log.report.state;
          last.input = log.report.input;
        }
      }
      assembler_->add(std::move(log));
    }
  }

  // Agents seen in discovery and gone since are no longer waited for.
  void checkLiveness(bool force = false) {
    if (!force && SteadyClock::now() - last_liveness_check_ < kLivenessPeriod) return;
    last_liveness_check_ = SteadyClock::now();
    std::map<std::string, std::set<std::string>> present;  // name -> guid prefixes
    for (const DiscoveredParticipant& p : participant_.discoveredParticipants()) {
      present[p.name].insert(p.guid_prefix);
    }
    for (int id : ids_) {
      const auto here = present.find(agentParticipantName(id, options_.partition));
      if (here != present.end()) {
        seen_.insert(id);
        // A participant of this name not seen before, after an earlier one: the agent's
        // process restarted (the old one's lease may not have expired yet).
        std::set<std::string>& known = guids_[id];
        bool restarted = false;
        for (const std::string& guid : here->second) {
          restarted = restarted || (!known.empty() && known.count(guid) == 0);
        }
        known.insert(here->second.begin(), here->second.end());
        if (restarted && !options_.clock && !assembler_->isGone(id) && !assembler_->hasFinal(id)) {
          giveUp(id, "its process restarted");
        }
      } else if (seen_.count(id) > 0 && !assembler_->isGone(id)) {
        giveUp(id, assembler_->hasFinal(id) ? "" : "its participant left discovery");
      }
    }
  }

  void giveUp(int id, const std::string& why) {
    if (assembler_->isGone(id)) return;
    assembler_->markGone(id);
    if (!why.empty()) {
      lost_.push_back(id);
      note("agent " + std::to_string(id) + " lost (" + why + ") after " +
           std::to_string(logged_up_to_[id]) + " steps; no longer waited for");
      publishResumePoint(id);
    }
  }

  // Real time: the leader's start time (dnmpc/run_start), once it is heard.
  void takeRunStart() {
    if (!start_reader_) return;
    std::vector<RunStart> starts;
    start_reader_->take(&starts);
    if (!starts.empty()) run_start_unix_ns_ = starts.front().start_unix_ns;
  }

  // Real time: where the lost agent's vehicle was left (its last record) and the run's start,
  // for its process restarted with --rejoin.
  void publishResumePoint(int id) {
    if (!resume_writer_) return;
    ResumePoint point = last_record_[id];
    point.agent_id = id;
    takeRunStart();
    point.start_unix_ns = run_start_unix_ns_;
    if (resume_writer_->write(point)) resume_published_.insert(id);
  }

  // Lockstep: an agent that reports ready after the run started restarted; its earlier process
  // is given up and it resumes at tick n from where its vehicle drifted to (resumeState).
  void admitRejoins(std::uint64_t n, ClockTick* tick) {
    for (int id : rejoin_requests_) {
      giveUp(id, "its process restarted");
      State state;
      try {
        state = resumeState(scenario_, last_record_[id], n);
      } catch (const std::invalid_argument& error) {
        // A record stamped beyond this step is not the agent's (a stranger's, without DDS
        // Security): no rejoin rather than a recorder that ends.
        note("agent " + std::to_string(id) + " not admitted again: " + error.what());
        continue;
      }
      assembler_->markBack(id, n);
      done_up_to_[id] = n;
      logged_up_to_[id] = n;
      tick->rejoining.push_back(Rejoin{id, state});
      rejoined_.push_back(id);
      note("agent " + std::to_string(id) + " rejoins at step " + std::to_string(n) +
           (last_record_[id].recorded
                ? " (its vehicle drifted without input since step " +
                      std::to_string(last_record_[id].step) + ")"
                : " (no step of it was recorded: from its initial state)"));
    }
    rejoin_requests_.clear();
  }

  std::vector<int> running() const {
    std::vector<int> ids;
    for (int id : ids_) {
      if (!assembler_->isGone(id)) ids.push_back(id);
    }
    return ids;
  }

  void printProgress(bool last) {
    if (!options_.progress) return;
    const std::uint64_t written = assembler_->stats().steps_written;
    if (!last && (written == 0 || written % 10 != 0)) return;
    if (!last && written == printed_step_) return;
    printed_step_ = written;
    const double t_s = static_cast<double>(written) * scenario_.horizon.sample_time_s;
    const double wall_s = run_started_ ? secondsSince(*run_started_) : 0.0;
    std::fprintf(stderr, "\r  t = %6.1f / %.1f s   %6.1f steps/s   worst solve %6.1f ms", t_s,
                 static_cast<double>(steps_) * scenario_.horizon.sample_time_s,
                 wall_s > 0.0 ? static_cast<double>(written) / wall_s : 0.0,
                 assembler_->stats().worst_solve_s * 1e3);
    progress_shown_ = true;
    if (last) {
      std::fprintf(stderr, "\n");
      progress_shown_ = false;
    }
  }

  // Lockstep clock (daemon_protocol.h).
  int runClock() {
    std::set<int> ready;
    std::vector<StepDone> dones;
    auto take_dones = [&] {
      dones.clear();
      done_reader_->take(&dones);
      for (const StepDone& done : dones) {
        if (done.step == kReadyStep) {
          const bool known = std::find(ids_.begin(), ids_.end(), done.agent_id) != ids_.end();
          if (run_started_ && known) rejoin_requests_.insert(done.agent_id);
          ready.insert(done.agent_id);
        } else {
          auto& up_to = done_up_to_[done.agent_id];
          if (done.step + 1 >= up_to) {
            up_to = done.step + 1;
            writes_[done.agent_id] = StepWrites{done.agent_id, done.packets, done.states};
          }
        }
      }
    };
    const int agents = static_cast<int>(ids_.size());
    auto last_message = SteadyClock::now();
    while (true) {
      checkStop();
      take_dones();
      takeLogs();
      const bool all_ready =
          static_cast<int>(ready.size()) >= agents && tick_writer_->matchedReaderCount() >= agents;
      if (all_ready) break;
      const bool late = secondsSince(started_) > options_.discovery_timeout_s;
      if (late || SteadyClock::now() - last_message > kWaitingMessagePeriod) {
        std::string missing;
        for (int id : ids_) {
          if (ready.count(id) == 0) missing += (missing.empty() ? "" : ", ") + std::to_string(id);
        }
        note((late ? "gave up after " + secondsText(options_.discovery_timeout_s) + " s: "
                   : std::string("waiting: ")) +
             "agents not ready: " + (missing.empty() ? "none" : missing) + "; clock readers " +
             std::to_string(tick_writer_->matchedReaderCount()) + " of " + std::to_string(agents));
        last_message = SteadyClock::now();
        if (late) return 3;
      }
      done_reader_->waitForMessages(std::chrono::milliseconds(20));
    }
    discovery_s_ = secondsSince(started_);
    checkLiveness(true);
    note("all " + std::to_string(agents) + " agents ready after " +
         std::to_string(static_cast<int>(discovery_s_ * 1e3)) + " ms; " + std::to_string(steps_) +
         " steps");
    run_started_ = SteadyClock::now();

    for (std::uint64_t n = 0; n < steps_; ++n) {
      ClockTick tick = tickOf(n, false);
      admitRejoins(n, &tick);
      tick_writer_->write(tick);
      const auto tick_sent = SteadyClock::now();
      while (true) {
        take_dones();
        takeLogs();
        checkLiveness();
        // A restarted agent's earlier process will not finish this step.
        for (int id : rejoin_requests_) giveUp(id, "its process restarted");
        std::vector<int> waiting;
        for (int id : running()) {
          if (done_up_to_[id] <= n || logged_up_to_[id] <= n) waiting.push_back(id);
        }
        if (waiting.empty()) break;
        if (secondsSince(tick_sent) > options_.step_timeout_s) {
          for (int id : waiting) {
            giveUp(id, "step " + std::to_string(n) + " not done " +
                           secondsText(options_.step_timeout_s) + " s after its tick");
          }
          continue;
        }
        checkStop();
        done_reader_->waitForMessages(std::chrono::milliseconds(2));
      }
      assembler_->writeComplete();
      printProgress(false);
      if (running().empty() && rejoin_requests_.empty()) {
        note("every agent is gone; stopping at step " + std::to_string(n));
        break;
      }
    }
    lockstep_wall_s_ = secondsSince(*run_started_);
    tick_writer_->write(tickOf(steps_, true));
    const auto stop_sent = SteadyClock::now();
    while (secondsSince(stop_sent) < options_.final_timeout_s) {
      takeLogs();
      checkLiveness();
      const std::vector<int> left = running();
      if (std::all_of(left.begin(), left.end(), [&](int id) { return assembler_->hasFinal(id); })) {
        break;
      }
      checkStop();
      log_reader_.waitForMessages(std::chrono::milliseconds(20));
    }
    tick_writer_->waitForAcknowledgments(std::chrono::seconds(2));
    return 0;
  }

  // Tick n with what every running agent that finished step n - 1 wrote in it: its receivers
  // wait for exactly that before they take step n in (daemon_protocol.h).
  ClockTick tickOf(std::uint64_t n, bool stop) {
    ClockTick tick{n, static_cast<std::int64_t>(n) * sample_time_ns_, stop, {}, {}};
    if (n == 0) return tick;
    for (int id : running()) {
      if (done_up_to_[id] == n) tick.previous_step.push_back(writes_[id]);
    }
    return tick;
  }

  // No clock (real time, or another clock): record until every agent finished or is gone.
  int runListener() {
    auto last_message = SteadyClock::now();
    bool announced = false;
    while (true) {
      takeLogs();
      if (!run_started_ && assembler_->stats().records > 0) run_started_ = SteadyClock::now();
      assembler_->writeComplete();
      printProgress(false);
      checkLiveness();
      if (!announced && seen_.size() == ids_.size()) {
        discovery_s_ = secondsSince(started_);
        note("all " + std::to_string(ids_.size()) + " agents discovered after " +
             std::to_string(static_cast<int>(discovery_s_ * 1e3)) + " ms");
        announced = true;
      }
      if (secondsSince(started_) > options_.discovery_timeout_s) {
        for (int id : ids_) {
          if (seen_.count(id) == 0) giveUp(id, "never discovered");
        }
      } else if (!announced && SteadyClock::now() - last_message > kWaitingMessagePeriod) {
        std::string missing;
        for (int id : ids_) {
          if (seen_.count(id) == 0) missing += (missing.empty() ? "" : ", ") + std::to_string(id);
        }
        note("waiting: agents not discovered: " + missing);
        last_message = SteadyClock::now();
      }
      if (assembler_->allFinished()) break;
      checkStop();
      log_reader_.waitForMessages(std::chrono::milliseconds(50));
    }
    if (run_started_) lockstep_wall_s_ = secondsSince(*run_started_);
    return 0;
  }

  void writeSummary() {
    takeRunStart();
    const RecordingStats& stats = assembler_->stats();
    std::ostringstream out;
    out.precision(6);
    auto list = [](const std::vector<int>& ids) {
      std::string text = "[";
      for (std::size_t i = 0; i < ids.size(); ++i) text += (i ? ", " : "") + std::to_string(ids[i]);
      return text + "]";
    };
    auto per_agent = [&](const std::map<int, std::uint64_t>& values) {
      std::string text = "{";
      bool first = true;
      for (int id : ids_) {
        const auto value = values.find(id);
        text += (first ? "" : ", ") + std::to_string(id) + ": " +
                std::to_string(value == values.end() ? 0 : value->second);
        first = false;
      }
      return text + "}";
    };
    const double sim_s = static_cast<double>(stats.steps_written) * scenario_.horizon.sample_time_s;
    out << "# dnmpc-record summary (not deterministic: timings)\n"
        << "scenario: " << scenario_.name << "\n"
        << "mode: "
        << (options_.clock              ? "lockstep"
            : stats.real_time_steps > 0 ? "realtime"
                                        : "lockstep")
        << "\n"
        << "agents: " << list(ids_) << "\n"
        << "steps_expected: " << steps_ << "\n"
        << "steps_written: " << stats.steps_written << "\n"
        << "records: " << stats.records << "\n"
        << "records_per_agent: " << per_agent(stats.records_per_agent) << "\n"
        << "final_records: " << stats.final_records << "\n"
        << "late_records: " << stats.late_records << "\n"
        << "duplicate_records: " << stats.duplicate_records << "\n"
        << "agents_lost: " << list(lost_) << "\n"
        << "agents_rejoined: " << list(rejoined_) << "\n"
        << "discovery_s: " << discovery_s_ << "\n"
        << "start_unix_ns: " << run_start_unix_ns_ << "\n"
        << "run_wall_s: " << lockstep_wall_s_ << "\n"
        << "wall_s_per_sim_s: " << (sim_s > 0.0 ? lockstep_wall_s_ / sim_s : 0.0) << "\n"
        << "worst_solve_ms: " << stats.worst_solve_s * 1e3 << "\n"
        << "real_time_steps: " << stats.real_time_steps << "\n"
        << "overrun_steps: " << stats.overrun_steps << "\n"
        << "deadline_miss_steps: " << stats.deadline_miss_steps << "\n"
        << "skipped_steps: " << stats.skipped_steps << "\n"
        << "mean_step_wall_ms: "
        << (stats.real_time_steps > 0
                ? 1e3 * stats.total_step_wall_s / static_cast<double>(stats.real_time_steps)
                : 0.0)
        << "\n"
        << "worst_step_wall_ms: " << stats.worst_step_wall_s * 1e3 << "\n"
        << "overrun_rate: "
        << (stats.real_time_steps > 0 ? static_cast<double>(stats.overrun_steps) /
                                            static_cast<double>(stats.real_time_steps)
                                      : 0.0)
        << "\n";
    const std::string path = options_.out_dir + "/" + kRecorderSummaryFile;
    std::ofstream file(path, std::ios::trunc);
    if (!file) throw std::runtime_error("cannot write '" + path + "'");
    file << out.str();
    std::fputs(out.str().c_str(), stdout);
    std::fflush(stdout);
  }

  const ScenarioSettings& scenario_;
  RecorderOptions options_;
  const std::atomic<bool>& stop_requested_;
  SteadyClock::time_point started_;
  std::uint64_t steps_;
  std::int64_t sample_time_ns_;
  std::vector<int> ids_;
  RunWriter writer_;
  std::ofstream daemon_csv_;
  std::unique_ptr<RecordingAssembler> assembler_;
  // DDS: the participant outlives its endpoints (declared first, destroyed last).
  DdsParticipant participant_;
  DdsReader<AgentStepLog> log_reader_;
  std::unique_ptr<DdsWriter<ClockTick>> tick_writer_;
  std::unique_ptr<DdsReader<StepDone>> done_reader_;
  std::unique_ptr<DdsReader<RunStart>> start_reader_;      // real time
  std::unique_ptr<DdsWriter<ResumePoint>> resume_writer_;  // real time
  std::vector<AgentStepLog> logs_;
  std::ofstream missions_csv_;
  std::unique_ptr<DdsReader<MissionMessage>> mission_reader_;  // with a leader
  std::vector<MissionMessage> missions_;
  std::uint64_t newest_mission_ = 0;
  std::uint64_t missions_written_ = 0;
  std::map<int, ResumePoint> last_record_;     // per agent: its last step record's state
  std::map<int, std::set<std::string>> guids_;  // per agent: participant guid prefixes seen
  std::set<int> rejoin_requests_;              // lockstep: ready again after the run started
  std::set<int> resume_published_;             // real time: given up, resume point written
  std::vector<int> rejoined_;
  std::int64_t run_start_unix_ns_ = 0;
  std::map<int, std::uint64_t> done_up_to_;    // steps finished (StepDone) per agent
  std::map<int, StepWrites> writes_;           // per agent: what it wrote in its last step
  std::map<int, std::uint64_t> logged_up_to_;  // step logs received per agent
  std::set<int> seen_;                         // agents seen in discovery
  std::vector<int> lost_;
  SteadyClock::time_point last_liveness_check_{};
  std::optional<SteadyClock::time_point> run_started_;
  double discovery_s_ = 0.0;
  double lockstep_wall_s_ = 0.0;
  std::uint64_t printed_step_ = ~0ull;
  mutable bool progress_shown_ = false;
};

}  // namespace

int runRecorder(const ScenarioSettings& scenario, const RecorderOptions& options,
                const std::atomic<bool>& stop_requested) {
  // Off loopback without a keystore: refused before the run directory is made.
  checkSecurityOffLoopback(participantOptions(options));
  Recorder recorder(scenario, options, stop_requested);
  return recorder.run();
}

}  // namespace dnmpc
