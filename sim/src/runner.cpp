#include "swarm/sim/runner.hpp"

#include "swarm/core/schedule.hpp"

namespace swarm::sim {

Summary RunReference(const Scenario& base, const TickSink& sink, const Progress& progress) {
  // The goals and gains of tick k: the schedule's updates due by k applied (as every process
  // of a distributed run does), so the summary's goal errors are the final goals'.
  LiveScenario live(base);
  SummaryBuilder summary(live.current());
  SwarmState state = InitialState(base);
  const std::int64_t total = base.TickCount();
  const int n = static_cast<int>(base.robots.size());
  std::vector<Command> commands(base.robots.size());
  Lambda2WarmStart lambda2_state;

  for (std::int64_t k = 0; k <= total; ++k) {
    const Scenario& scenario = live.Advance(k);
    const Positions x = PositionsOf(state.poses);
    // As the coordinator computes them: the terms and lambda2 from one factorization.
    const CoordinatorTerms coordinator =
        ComputeCoordinatorTerms(x, scenario.controller, lambda2_state);
    const ConnectivityTerms& terms = coordinator.terms;
    // The coordinator's swarm-wide factor, then each agent's own command scaled by it.
    const StepScale scale = ComputeStepScale(scenario, state.poses, terms);
    const std::vector<Command> raw = RobotCommands(scenario, state.poses, x, terms);
    for (int i = 0; i < n; ++i) commands[i] = ScaleCommand(scenario, i, raw[i], scale.Factor());

    TickRecord record;
    record.tick = k;
    record.t_s = static_cast<double>(k) * scenario.TickPeriod();
    record.poses = state.poses;
    record.log_det_m = terms.log_det_m;
    record.lambda2 = coordinator.lambda2;
    record.beta = terms.beta;
    record.min_pair_distance_m = MinPairDistance(x);
    record.step = scale;

    if (k < total) {
      record.applied = StepWorld(scenario, commands, state);
    } else {
      record.applied = ActuatedCommands(scenario, commands);
    }
    summary.Add(record);
    if (sink) sink(record);
    if (progress && !progress(k, total)) break;
  }
  Summary out = summary.Finish();
  out.updates = UpdateMarks(live);
  return out;
}

Summary SimulateToDirectory(const Scenario& scenario, const std::filesystem::path& out_dir,
                            const Progress& progress) {
  std::filesystem::create_directories(out_dir);
  CsvLogWriter log(out_dir / "log.csv", scenario);
  const Summary summary = RunReference(
      scenario, [&](const TickRecord& r) { log.Write(r); }, progress);
  log.Close();
  WriteSummary(out_dir / "summary.json", summary, scenario);
  return summary;
}

}  // namespace swarm::sim
