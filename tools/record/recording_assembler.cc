#include "tools/record/recording_assembler.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dnmpc {
namespace {

// Same number format as RunWriter.
void put(std::ostream& out, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.12g", value);
  out << buffer;
}

// A day of steps at 10 Hz: more than any real-time agent skips at once.
constexpr std::uint64_t kMaxSkippedPerRecord = 1'000'000;

}  // namespace

RecordingAssembler::RecordingAssembler(std::vector<int> agent_ids, RunWriter* writer,
                                       std::ostream* daemon_csv)
    : agent_ids_(std::move(agent_ids)), writer_(writer), daemon_csv_(daemon_csv) {
  if (daemon_csv_ != nullptr) *daemon_csv_ << kDaemonStepsHeader << '\n';
}

void RecordingAssembler::add(AgentStepLog log) {
  if (std::find(agent_ids_.begin(), agent_ids_.end(), log.agent_id) == agent_ids_.end()) return;
  if (!seen_.insert({log.agent_id, log.step}).second) {
    ++stats_.duplicate_records;
    return;
  }
  if (log.final_record) {
    ++stats_.final_records;
    final_step_[log.agent_id] = log.step;
  } else {
    ++stats_.records;
    ++stats_.records_per_agent[log.agent_id];
    auto& last = stats_.last_step_per_agent[log.agent_id];
    last = std::max(last, log.step);
    stats_.worst_solve_s = std::max(stats_.worst_solve_s, log.report.solve_time_s);
    // Steps already written need no mark; a record claiming an absurd gap (a bad sender) marks
    // at most kMaxSkippedPerRecord.
    const std::uint64_t gap = std::min({log.skipped_before, log.step, kMaxSkippedPerRecord});
    for (std::uint64_t k = 1; k <= gap && log.step - k >= next_step_; ++k) {
      skipped_.insert({log.agent_id, log.step - k});
    }
    stats_.skipped_steps += gap;
    if (log.mode == DaemonMode::kRealTime) {
      ++stats_.real_time_steps;
      if (log.overrun) ++stats_.overrun_steps;
      if (log.deadline_missed) ++stats_.deadline_miss_steps;
      stats_.worst_step_wall_s = std::max(stats_.worst_step_wall_s, log.step_wall_time_s);
      stats_.total_step_wall_s += log.step_wall_time_s;
    }
  }
  if (log.step < next_step_) {
    // Its block is written already: write it now rather than lose it.
    ++stats_.late_records;
    Held late{std::move(log), false};
    if (!late.log.final_record) writeStepRecord(late.log);
    writeDrops(&late);
    return;
  }
  const std::uint64_t step = log.step;
  const int agent_id = log.agent_id;
  held_[step][agent_id] = Held{std::move(log), false};
}

void RecordingAssembler::markGone(int agent_id) { gone_.insert(agent_id); }

void RecordingAssembler::markBack(int agent_id, std::uint64_t from_step) {
  gone_.erase(agent_id);
  back_from_[agent_id] = from_step;
}

bool RecordingAssembler::allFinished() const {
  return std::all_of(agent_ids_.begin(), agent_ids_.end(),
                     [&](int id) { return isGone(id) || hasFinal(id); });
}

bool RecordingAssembler::expected(int agent_id, std::uint64_t step) const {
  if (isGone(agent_id)) return false;
  const auto back = back_from_.find(agent_id);
  if (back != back_from_.end() && step < back->second) return false;
  if (skipped_.count({agent_id, step}) > 0) return false;
  const auto final_step = final_step_.find(agent_id);
  return final_step == final_step_.end() || step < final_step->second;
}

std::uint64_t RecordingAssembler::nextRecordStep(int agent_id, std::uint64_t step) const {
  std::uint64_t next = step + 1;
  while (skipped_.count({agent_id, next}) > 0) ++next;
  return next;
}

bool RecordingAssembler::blockComplete(std::uint64_t step) const {
  const auto block = held_.find(step);
  for (int id : agent_ids_) {
    if (!expected(id, step)) continue;
    // Its step record, and its next record (step or final) that carries the drops.
    if (block == held_.end() || block->second.count(id) == 0) return false;
    const auto next = held_.find(nextRecordStep(id, step));
    if (next == held_.end() || next->second.count(id) == 0) return false;
  }
  return true;
}

void RecordingAssembler::writeStepRecord(const AgentStepLog& log) {
  for (const PacketEvent& event : log.events) writer_->writePacketEvent(event);
  writer_->writeStep(log.report);
  if (log.has_plan) {
    writer_->writePlan(log.agent_id, log.step, log.plan);
    writer_->writeNeighbourPlans(log.agent_id, log.step, log.report.stamp_ns, log.neighbour_plans);
  }
  if (daemon_csv_ == nullptr) return;
  std::ostream& out = *daemon_csv_;
  put(out, static_cast<double>(log.report.stamp_ns) * 1e-9);
  out << ',' << log.agent_id << ',' << log.step << ','
      << (log.mode == DaemonMode::kRealTime ? "realtime" : "lockstep") << ',';
  put(out, log.tick_lateness_s * 1e3);
  out << ',';
  put(out, log.step_wall_time_s * 1e3);
  out << ',' << (log.overrun ? 1 : 0) << ',' << log.overrun_count << ','
      << (log.deadline_missed ? 1 : 0) << ',' << log.delivery_timeout_count << ',';
  for (std::size_t i = 0; i < log.silent_neighbours.size(); ++i) {
    out << (i == 0 ? "" : ";") << log.silent_neighbours[i];
  }
  out << ',';
  put(out, log.command_delay_s * 1e3);
  out << ',';
  put(out, log.measurement_age_s * 1e3);
  out << ',';
  put(out, log.predicted_s * 1e3);
  out << ',' << log.skipped_before << ',';
  // A CPU time that cannot be one (from a sender gone wrong) is left empty: unknown.
  if (std::isfinite(log.process_cpu_s) && log.process_cpu_s >= 0.0) put(out, log.process_cpu_s);
  out << '\n';
}

void RecordingAssembler::writeDrops(Held* held) {
  if (held->drops_written) return;
  for (const PacketEvent& event : held->log.arrival_drops) writer_->writePacketEvent(event);
  held->drops_written = true;
}

void RecordingAssembler::writeBlock(std::uint64_t step) {
  auto block = held_.find(step);
  if (block != held_.end()) {
    // Drops that should have come with the previous block (it was never written whole).
    for (int id : agent_ids_) {
      const auto held = block->second.find(id);
      if (held != block->second.end()) writeDrops(&held->second);
    }
    bool any_step = false;
    for (int id : agent_ids_) {
      const auto held = block->second.find(id);
      if (held == block->second.end() || held->second.log.final_record) continue;
      writeStepRecord(held->second.log);
      any_step = true;
    }
    if (any_step) ++stats_.steps_written;
  }
  const auto next = held_.find(step + 1);
  if (next != held_.end()) {
    for (int id : agent_ids_) {
      const auto held = next->second.find(id);
      if (held != next->second.end()) writeDrops(&held->second);
    }
  }
  if (block != held_.end()) held_.erase(block);
  next_step_ = step + 1;
}

void RecordingAssembler::writeComplete() {
  bool wrote = false;
  while (true) {
    const auto block = held_.find(next_step_);
    if (block == held_.end()) break;
    const bool has_step_record =
        std::any_of(block->second.begin(), block->second.end(),
                    [](const auto& entry) { return !entry.second.log.final_record; });
    if (!has_step_record || !blockComplete(next_step_)) break;
    writeBlock(next_step_);
    wrote = true;
  }
  // Whole steps on disk: a recorder that dies, or a reader of a live run, sees every step
  // written so far.
  if (wrote) {
    writer_->flush();
    if (daemon_csv_ != nullptr) daemon_csv_->flush();
  }
}

void RecordingAssembler::writeAll() {
  while (!held_.empty()) writeBlock(std::max(next_step_, held_.begin()->first));
  writer_->flush();
  if (daemon_csv_ != nullptr) daemon_csv_->flush();
}

}  // namespace dnmpc
