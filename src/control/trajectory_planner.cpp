#include "slung/control/trajectory_planner.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace slung::control {

FieldErrors validate(const PlannerSettings& s) {
  FieldChecker c;
  c.nonNegative("replan_period", s.replan_period, "s");
  c.nonNegative("latency", s.latency, "s");
  return c.take();
}

const PlannerSettings& requireValid(const PlannerSettings& s) {
  throwIfInvalid("PlannerSettings", validate(s));
  return s;
}

Planner::Planner(const model::VehicleParams& vehicle, const TrajectoryGeneratorSettings& tg_settings,
                 const PlannerSettings& settings)
    : settings_(requireValid(settings)), generator_(vehicle, tg_settings) {
  for (auto& slot : slots_) slot.traj.reserve(tg_settings.horizon + 1);
  pending_waypoints_.reserve(static_cast<std::size_t>(tg_settings.max_waypoints));
  if (settings_.mode == PlannerMode::Threaded) worker_ = std::thread([this] { workerLoop(); });
}

Planner::~Planner() {
  if (worker_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    worker_.join();
  }
}

bool Planner::setWaypoints(std::span<const Waypoint> waypoints, double t_now) {
  if (auto e = TrajectoryGenerator::checkWaypoints(waypoints, t_now,
                                                   generator_.settings().max_waypoints);
      !e.empty()) {
    error_ = std::move(e);
    return false;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_waypoints_.assign(waypoints.begin(), waypoints.end());
    pending_t_now_ = t_now;
    pending_new_ = true;
  }
  waypoints_dirty_.store(true);
  error_.clear();
  return true;
}

void Planner::copyTrajectory(const ReferenceTrajectory& from, ReferenceTrajectory& to) noexcept {
  // Same capacity everywhere (sized in the constructor): element copies, no allocation.
  const auto n = static_cast<std::size_t>(std::min(from.count, to.capacity()));
  std::copy_n(from.x.begin(), n, to.x.begin());
  std::copy_n(from.u.begin(), n, to.u.begin());
  std::copy_n(from.yaw.begin(), n, to.yaw.begin());
  to.t0 = from.t0;
  to.dt = from.dt;
  to.count = static_cast<int>(n);
}

void Planner::publish() noexcept {
  // Hand the back slot over: it becomes the middle ("ready") slot, flagged fresh.
  const int old = ready_.exchange(back_ | kFresh, std::memory_order_acq_rel);
  back_ = old & ~kFresh;
  published_.fetch_add(1, std::memory_order_relaxed);
}

void Planner::runRequest(const Request& r) noexcept {
  const PlanInfo info = generator_.plan(r.t, r.x);
  last_attempt_.store(static_cast<int>(info.status));
  if (info.ok()) {
    Slot& slot = slots_[back_];
    copyTrajectory(generator_.trajectory(), slot.traj);
    slot.info = info;
    slot.request = r.id;
    if (settings_.mode == PlannerMode::Synchronous) {
      sync_pending_ = true;  // published when the simulated latency has passed
      visible_at_ = r.t + settings_.latency;
    } else {
      publish();
    }
  }
}

void Planner::workerLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || request_pending_; });
    if (stop_) return;
    const Request r = request_;
    const bool new_waypoints = pending_new_;
    request_pending_ = false;
    // The generator reads pending_waypoints_ under the lock only when they are new; the plan
    // itself runs unlocked so that the tick's try_lock succeeds meanwhile.
    if (new_waypoints) {
      generator_.setWaypoints(pending_waypoints_, pending_t_now_);
      pending_new_ = false;
    }
    lock.unlock();
    runRequest(r);  // publishes first (release) ...
    {
      std::lock_guard<std::mutex> idle(idle_mutex_);
      finished_.store(r.id, std::memory_order_release);  // ... then says it is done
    }
    idle_cv_.notify_all();
    lock.lock();
  }
}

const ReferenceTrajectory& Planner::update(double t, const model::State& x_hat) noexcept {
  // 1. Pick up a finished plan.
  if (settings_.mode == PlannerMode::Synchronous && sync_pending_ && t >= visible_at_) {
    sync_pending_ = false;
    publish();
  }
  // Read before the hand-over: a request seen finished here has its plan (if any) already
  // published, so the swap below picks it up in this same tick.
  const std::uint64_t finished = finished_.load(std::memory_order_acquire);
  if (ready_.load(std::memory_order_acquire) & kFresh) {
    const int old = ready_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & ~kFresh;
  }
  const std::uint64_t requested = requested_.load(std::memory_order_relaxed);
  pending_ = settings_.mode == PlannerMode::Synchronous
                 ? sync_pending_
                 : finished < requested && slots_[front_].request < requested;
  // 2. Request a new plan when one is due and none is running.
  const bool dirty = waypoints_dirty_.load();
  const bool receding = settings_.replan_period > 0.0 && have_requested_ &&
                        t - last_request_t_ >= settings_.replan_period;
  const bool idle = !pending_;
  if ((dirty || receding) && idle && std::isfinite(t) && x_hat.allFinite()) {
    if (settings_.mode == PlannerMode::Synchronous) {
      bool new_waypoints = false;
      {
        // Same thread as setWaypoints in a simulation: the lock is free; never blocks.
        std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
        if (lock.owns_lock()) {
          new_waypoints = pending_new_;
          pending_new_ = false;
          if (new_waypoints) generator_.setWaypoints(pending_waypoints_, pending_t_now_);
        }
      }
      if (!dirty || new_waypoints) {
        waypoints_dirty_.store(false);
        last_request_t_ = t;
        have_requested_ = true;
        const std::uint64_t id = requested + 1;
        requested_.store(id, std::memory_order_relaxed);
        runRequest({id, t, x_hat});
        if (sync_pending_ && t >= visible_at_) {  // zero latency: visible in this very tick
          sync_pending_ = false;
          publish();
          const int old = ready_.exchange(front_, std::memory_order_acq_rel);
          front_ = old & ~kFresh;
        }
        pending_ = sync_pending_;
      }
    } else {
      std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
      if (lock.owns_lock()) {  // busy mailbox: try again next tick
        request_.id = requested + 1;
        request_.t = t;
        request_.x = x_hat;
        request_pending_ = true;
        requested_.store(request_.id, std::memory_order_relaxed);
        pending_ = true;  // this tick returns the previous plan
        waypoints_dirty_.store(false);
        last_request_t_ = t;
        have_requested_ = true;
        lock.unlock();
        cv_.notify_one();
      }
    }
  }
  return slots_[front_].traj;
}

void Planner::waitIdle() {
  if (settings_.mode != PlannerMode::Threaded) return;
  const std::uint64_t requested = requested_.load(std::memory_order_relaxed);
  std::unique_lock<std::mutex> lock(idle_mutex_);
  idle_cv_.wait(lock, [&] { return finished_.load(std::memory_order_acquire) >= requested; });
}

}  // namespace slung::control
