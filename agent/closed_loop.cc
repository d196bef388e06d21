#include "agent/closed_loop.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include "agent/agent_core.h"
#include "agent/agent_stepper.h"
#include "agent/delay_inbox.h"
#include "common/bus/in_memory_bus.h"
#include "common/rundir/run_writer.h"
#include "common/settings/scenario_yaml.h"

namespace dnmpc {

ClosedLoopResult runClosedLoop(const ScenarioSettings& scenario, const ClosedLoopOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double duration_s = options.duration_s >= 0.0 ? options.duration_s : scenario.duration_s;
  const double sample_time_s = scenario.horizon.sample_time_s;
  const auto steps = static_cast<std::uint64_t>(std::floor(duration_s / sample_time_s + 1e-9));
  const auto sample_time_ns = static_cast<std::int64_t>(std::llround(sample_time_s * 1e9));

  std::optional<RunWriter> writer;
  if (!options.run_directory.empty()) {
    writer.emplace(options.run_directory, options.plan_every_steps);
    writer->writeScenarioYaml(scenarioToYaml(scenario));
  }

  const DelayModel delays(scenario.delay);
  struct Agent {
    std::unique_ptr<AgentCore> core;
    std::unique_ptr<TrajectoryBus> bus;
    std::unique_ptr<DelayInbox> inbox;
    std::unique_ptr<AgentStepper> control;  // with the true vehicle (simulation: section)
  };
  std::vector<Agent> agents;
  std::vector<int> ids;
  for (const AgentSettings& a : scenario.agents) ids.push_back(a.id);
  agents.reserve(scenario.agents.size());
  std::unique_ptr<InMemoryHub> hub;
  for (const AgentSettings& a : scenario.agents) {
    Agent agent;
    agent.core =
        std::make_unique<AgentCore>(scenario, a.id, makeIpoptSolver(options.solver));
    if (!hub) hub = std::make_unique<InMemoryHub>(agent.core->topology());
    agent.bus = hub->endpoint(a.id);
    agent.inbox = std::make_unique<DelayInbox>(a.id, delays);
    agent.control = std::make_unique<AgentStepper>(agent.core.get(), agent.inbox.get(), scenario,
                                                   a.id, /*external_vehicle=*/false);
    agents.push_back(std::move(agent));
  }

  ClosedLoopResult result;
  result.reports.reserve(steps * agents.size());
  ClosedLoopProgress progress;
  progress.steps = steps;
  std::vector<TrajectoryPacket> arrived;
  std::vector<PacketEvent> drops;
  const bool sensing = AgentCore::sensingEnabled(scenario);
  std::vector<VehicleStateSample> sensed;
  std::vector<NeighbourPlanBelief> beliefs;
  for (std::uint64_t n = 0; n < steps; ++n) {
    const std::int64_t now_ns = static_cast<std::int64_t>(n) * sample_time_ns;
    // Every agent steps on what its inbox releases now; what they publish becomes visible
    // only afterwards, so the order of agents within a step never matters.
    for (Agent& agent : agents) {
      AgentStepOutput out;
      agent.control->plan(n, now_ns, nullptr, std::nullopt, &out);
      for (const TrajectoryPacket& packet : out.outgoing) agent.bus->publish(packet);
      for (const PacketEvent& e : out.events) {
        if (e.kind == PacketEventKind::kSent) ++result.packets_sent;
        if (e.kind == PacketEventKind::kAccepted) ++result.packets_accepted;
        if (e.kind == PacketEventKind::kDropped) ++result.packets_dropped;
        if (writer) writer->writePacketEvent(e);
      }
      if (writer) {
        writer->writeStep(out.report);
        writer->writePlan(agent.core->id(), n, out.plan);
        if (writer->logsPlanAt(n)) {
          agent.core->neighbourPlanBeliefs(&beliefs);
          writer->writeNeighbourPlans(agent.core->id(), n, now_ns, beliefs);
        }
      }
      progress.worst_solve_ms = std::max(progress.worst_solve_ms, out.report.solve_time_s * 1e3);
      result.reports.push_back(out.report);
      if (sensing) sensed.push_back(out.own_state);
      agent.control->actuate(n, out.input, 0.0);  // computing takes no simulated time
    }
    // Sensed states of this step reach everybody before the next one (the daemons publish
    // them with their packets; an agent uses only states stamped before its step).
    for (Agent& agent : agents) agent.core->sense(sensed, now_ns);
    sensed.clear();
    for (Agent& agent : agents) {
      arrived.clear();
      agent.bus->receive(&arrived);
      for (const TrajectoryPacket& packet : arrived) agent.inbox->accept(packet, now_ns);
      drops.clear();
      agent.inbox->takeDropEvents(&drops);
      for (const PacketEvent& e : drops) {
        ++result.packets_dropped;
        if (writer) writer->writePacketEvent(e);
      }
    }
    progress.step = n + 1;
    progress.sim_time_s = static_cast<double>(n + 1) * sample_time_s;
    progress.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (options.progress) options.progress(progress);
  }
  if (writer) writer->flush();
  result.steps = steps;
  result.sim_duration_s = static_cast<double>(steps) * sample_time_s;
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace dnmpc
