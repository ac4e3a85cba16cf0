#pragma once
// Runs the trajectory generator beside the 100 Hz control loop (thesis 5.3.2: the generator is a
// non-periodic computation without a hard deadline; the MPC keeps the UAV stable meanwhile).
//
//   Planner planner(vehicle, tg_settings, {PlannerMode::Threaded});
//   planner.setWaypoints(wps, t_now);                   // any non-tick thread; validates at once
//   // every control tick:
//   const ReferenceTrajectory& ref = planner.update(t, x_hat);   // noexcept, never blocks,
//                                                               // never allocates
//   if (!ref.empty()) ref.sample(t, x_ref, u_ff, yaw_ref);       // else: hold / hover
//
// Threaded mode: a worker thread owns the TrajectoryGenerator. The tick posts a plan request
// (t, x̂) through a try-lock mailbox (a busy mailbox just means "try next tick") and picks up
// finished plans through a lock-free triple buffer: the worker writes a back buffer and
// publishes it with one atomic exchange; the tick swaps it in with another. The tick therefore
// never waits for a plan and keeps the previous one until the new one is ready.
// Synchronous mode (the simulator: same seed → same log): update() plans inline, at the same
// simulated time, and the new plan becomes visible `latency` seconds of simulated time later
// (0: at once), which models the planning delay deterministically.
//
// When a plan is requested: after setWaypoints() (new waypoints), and every replan_period
// seconds on a receding basis (0: never), each time from the tick's x̂; never while a plan is
// still being computed. A failed plan leaves the previous one in use (lastAttempt() says why).
//
// What the tick sees is one consistent state, decided inside update() and changed by nothing
// else: busy() is true exactly when the plan update() returned is not yet the answer to the
// latest request (that plan is then the previous one, intact), and false once the answer has
// been swapped in or the attempt has failed. Each request carries a number; the worker
// publishes the plan tagged with it, then the number of the request it finished, so the tick
// tells "answered" from "still running" by the plan it holds, never by a second flag that the
// worker could change between two of the tick's reads.
#include "slung/control/controller.hpp"
#include "slung/control/reference_trajectory.hpp"
#include "slung/control/trajectory_generator.hpp"
#include "slung/model/state.hpp"
#include "slung/model/vehicle_params.hpp"

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

namespace slung::control {

enum class PlannerMode {
  Threaded,     ///< worker thread, lock-free hand-over (deployment)
  Synchronous,  ///< inline, deterministic (simulation, tests)
};

struct PlannerSettings {
  PlannerMode mode = PlannerMode::Threaded;  ///< where plans are computed; default Threaded
  /// Receding re-plan period from the current estimate [s], ≥ 0 (0: plan only on new
  /// waypoints); default 1. On by default: one plan spans only N·T (25 s by default), so a
  /// longer mission flown on a single plan would end up tracking the plan's last knot.
  double replan_period = 1.0;
  /// Synchronous mode: simulated planning delay before a plan becomes visible [s], ≥ 0; default 0.
  double latency = 0.0;
};

/// Every setting outside its range (slung/common/validation.hpp); empty when valid.
FieldErrors validate(const PlannerSettings& s);
/// Throws ValidationError when validate(s) is not empty; returns s.
const PlannerSettings& requireValid(const PlannerSettings& s);

class Planner {
 public:
  /// Builds the generator (allocates) and, in threaded mode, starts the worker. Throws
  /// ValidationError on bad settings.
  Planner(const model::VehicleParams& vehicle, const TrajectoryGeneratorSettings& tg_settings,
          const PlannerSettings& settings = {});
  ~Planner();  ///< stops and joins the worker
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// New waypoints (setup path: allocates; not from the tick). Checked at once with
  /// TrajectoryGenerator::checkWaypoints; false + lastError() when rejected (old ones kept).
  /// The next update() requests a plan from its estimate.
  bool setWaypoints(std::span<const Waypoint> waypoints, double t_now);
  const std::string& lastError() const { return error_; }

  /// Control tick at time t [s] with the current estimate x̂: requests a plan when one is due,
  /// swaps in a finished plan, returns the plan to track (empty until the first is ready).
  /// noexcept, never blocks, allocates nothing. Call from one thread only.
  const ReferenceTrajectory& update(double t, const model::State& x_hat) noexcept;
  /// The plan in use (the tick thread's view).
  const ReferenceTrajectory& current() const noexcept { return slots_[front_].traj; }
  /// Info of the plan in use.
  const PlanInfo& currentInfo() const noexcept { return slots_[front_].info; }
  /// Status of the most recent finished attempt (also failures, which publish nothing).
  PlanStatus lastAttempt() const noexcept { return static_cast<PlanStatus>(last_attempt_.load()); }
  /// Plans finished successfully so far (published, not necessarily swapped in yet).
  std::uint64_t plansPublished() const noexcept { return published_.load(); }
  /// The tick's view as of the last update() (tick thread only): true when a requested plan
  /// had not been swapped in nor had failed, i.e. update() returned the previous plan.
  bool busy() const noexcept { return pending_; }
  /// Blocks until the worker has finished every request posted so far, so that the next
  /// update() swaps in its plan and clears busy() (tools and tests only; never from the tick).
  void waitIdle();

  PlannerMode mode() const { return settings_.mode; }
  const PlannerSettings& settings() const { return settings_; }

 private:
  struct Slot {
    ReferenceTrajectory traj;
    PlanInfo info;
    std::uint64_t request = 0;  // number of the request this plan answers (0: none)
  };
  struct Request {
    std::uint64_t id = 0;
    double t = 0.0;
    model::State x = model::State::Zero();
  };
  static constexpr int kFresh = 4;  // flag bit on ready_: a published slot not yet picked up

  void workerLoop();
  // Runs one request on the generator and publishes the result into the back slot.
  void runRequest(const Request& r) noexcept;
  void publish() noexcept;
  static void copyTrajectory(const ReferenceTrajectory& from, ReferenceTrajectory& to) noexcept;

  PlannerSettings settings_;
  TrajectoryGenerator generator_;
  Slot slots_[3];
  int front_ = 0;             // tick thread only
  int back_ = 1;              // worker (or synchronous update) only
  std::atomic<int> ready_{2}; // index of the middle slot | kFresh

  // Mailbox tick → worker (mutex taken with try_lock by the tick).
  std::mutex mutex_;
  std::condition_variable cv_;
  Request request_;
  bool request_pending_ = false;
  bool stop_ = false;
  std::vector<Waypoint> pending_waypoints_;  // guarded by mutex_
  double pending_t_now_ = 0.0;
  bool pending_new_ = false;                 // guarded by mutex_

  std::atomic<bool> waypoints_dirty_{false};  // set by setWaypoints, cleared by the tick's request
  std::atomic<std::uint64_t> requested_{0};  // requests posted (written by the tick only)
  std::atomic<std::uint64_t> finished_{0};   // last request finished, stored after its publish
  bool pending_ = false;                     // busy(): tick thread only
  std::atomic<int> last_attempt_{static_cast<int>(PlanStatus::NoWaypoints)};
  std::atomic<std::uint64_t> published_{0};
  double last_request_t_ = 0.0;  // tick thread only
  bool have_requested_ = false;  // tick thread only
  double visible_at_ = 0.0;      // synchronous mode: publish time of the pending plan
  bool sync_pending_ = false;    // synchronous mode: a plan is waiting for its latency
  std::mutex idle_mutex_;
  std::condition_variable idle_cv_;
  std::string error_;
  std::thread worker_;
};

}  // namespace slung::control
