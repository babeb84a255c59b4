#pragma once
/// @file The world's two clocks, as stepping policies between frame k and frame k+1.
///
/// Lockstep: step only when Command(K, k) of every controlled robot is held, and (with a
/// recorder) only while the recorder has recorded through tick k + 1 - kRecorderWindow, so it
/// can never fall behind the writers' history (kTickWriterDepth) and lose samples. A robot or
/// recorder that does not answer within the lockstep timeout aborts the run, naming it.
/// Real time: step on the wall clock at the scenario's rate; each robot's newest command is
/// applied unless it was received longer than the command timeout ago, or answers a frame more
/// than the command max age behind the world (then zero: the robot stops, and it is logged).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "command_inbox.hpp"
#include "stats.hpp"
#include "swarm/core/scenario.hpp"
#include "swarm/dds/waitset.hpp"
#include "swarm/runtime/ready.hpp"

namespace swarm::simworld {

/// How far ahead of the recorder a lockstep world may publish. Below the writers' history depth
/// (16), so every sample the recorder has not yet taken is still in its writer's history.
inline constexpr std::int64_t kRecorderWindow = 8;

/// What a stepping policy needs from the world.
struct StepContext {
  const Scenario& scenario;
  CommandInbox& inbox;
  dds::WaitSet& waitset;  ///< Wakes on commands, ready samples and stops.
  std::function<bool()> stopping;
  WorldStats& stats;
};

/// One clock. Next() fills the commands of the controlled robots (scripted robots' entries are
/// the world's) for the step from frame k to k + 1.
class Stepper {
 public:
  virtual ~Stepper() = default;
  /// False when the run must end here: a stop, or (lockstep) a failure, see error().
  virtual bool Next(std::int64_t k, std::vector<Command>& commands) = 0;
  /// After the last frame K (not stepped): waits for what the run's record needs.
  virtual void Finish(std::int64_t last_tick) = 0;
  /// Why Next() returned false without a stop ("" otherwise).
  const std::string& error() const { return error_; }

 protected:
  std::string error_;
};

class LockstepStepper : public Stepper {
 public:
  /// `ready` gives the recorder's progress; `recorder` whether to wait for it.
  LockstepStepper(const StepContext& context, runtime::ReadyBoard& ready, bool recorder,
                  double timeout_s);
  bool Next(std::int64_t k, std::vector<Command>& commands) override;
  void Finish(std::int64_t last_tick) override;

 private:
  /// Waits until `done()` or the timeout, taking swarm/ready on every wake-up; false on timeout
  /// or stop.
  bool WaitFor(const std::function<bool()>& done);
  /// Whether the recorder reported every row through `tick` (as of WaitFor's last take).
  bool RecorderThrough(std::int64_t tick) const;

  StepContext c_;
  runtime::ReadyBoard& ready_;
  bool recorder_;
  double timeout_s_;
};

class RealTimeStepper : public Stepper {
 public:
  /// `command_max_age_s` is converted to ticks at the scenario's rate (at least one).
  RealTimeStepper(const StepContext& context, double command_timeout_s, double command_max_age_s);
  bool Next(std::int64_t k, std::vector<Command>& commands) override;
  void Finish(std::int64_t) override {}

 private:
  StepContext c_;
  std::int64_t timeout_ns_;
  std::uint64_t max_age_ticks_;
  std::int64_t next_ns_ = 0;  // monotonic deadline of the current step
  std::vector<bool> fresh_;   // robot currently has a fresh command
};

}  // namespace swarm::simworld
