#include "core/runtime/telemetry.hpp"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>

#include "firmware_if/lcm_subscribe.hpp"
#include "pronk_lcm/command_t.hpp"
#include "pronk_lcm/controller_state_t.hpp"
#include "pronk_lcm/safety_event_t.hpp"

namespace pronk::runtime {

std::int64_t wallMicros() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000 + t.tv_nsec / 1000;
}

Telemetry::Telemetry(const std::string& url, const CommandLimits& limits, std::vector<std::string> gaits,
                     int decimation)
    : commands_(limits, std::move(gaits)), decimation_(std::max(1, decimation)) {
  if (url.empty() || url == "none") return;
  lcm_ = std::make_unique<lcm::LCM>(url);
  if (!lcm_->good()) {
    std::fprintf(stderr, "pronk-controller: warning: LCM at %s unavailable; no telemetry, no commands\n", url.c_str());
    lcm_.reset();
    return;
  }
  // The raw bytes: decoding them is the receiver's job (lcm-gen's decoders throw on bad ones).
  lcmio::subscribeRaw<&Telemetry::onCommand>(*lcm_, "PRONK_COMMAND", this);
}

void Telemetry::onCommand(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  commands_.receive(rbuf->data, rbuf->data_size, wallMicros());
}

Telemetry::~Telemetry() {
  stop();
}

void Telemetry::start() {
  if (lcm_ == nullptr || thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] { run(); });
}

void Telemetry::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  // Publish what is left, so a short run's last state and events are not lost.
  if (lcm_ != nullptr) {
    TelemetryItem item;
    while (ring_.pop(item)) publish(item);
  }
}

void Telemetry::run() {
  TelemetryItem item;
  while (!stop_.load(std::memory_order_relaxed)) {
    bool any = false;
    while (ring_.pop(item)) {
      publish(item);
      any = true;
    }
    lcm_->handleTimeout(any ? 0 : 2);
  }
}

void Telemetry::publish(const TelemetryItem& it) {
  const std::int64_t utime = static_cast<std::int64_t>(it.rec.time * 1e6);
  if (it.has_transition) {
    pronk_lcm::safety_event_t e;
    e.utime = utime;
    e.from_mode = modeName(it.transition.from);
    e.to_mode = modeName(it.transition.to);
    e.reason = it.transition.reason;
    e.detail = it.transition.detail;
    lcm_->publish("PRONK_SAFETY", &e);
    // And to the controller's terminal, as it happens: here, never in the loop, which must not
    // wait on a pipe.
    std::printf("pronk-controller: %.3f s: %s -> %s: %s", it.rec.time, e.from_mode.c_str(), e.to_mode.c_str(),
                e.reason.c_str());
    if (e.detail >= 0) std::printf(" (#%d)", e.detail);
    std::printf("\n");
    std::fflush(stdout);
  }
  compute_max_ = std::max(compute_max_, it.compute_us);
  jitter_max_ = std::max(jitter_max_, it.wake_jitter_us);
  if (++count_ % decimation_ != 0 && !it.has_transition) return;
  pronk_lcm::controller_state_t s;
  const TickRecord& r = it.rec;
  s.utime = utime;
  s.mode = modeName(r.mode);
  for (int i = 0; i < 3; ++i) {
    s.position[i] = r.p_WB[i];
    s.velocity[i] = r.v_WB[i];
    s.angular_velocity[i] = r.omega_B[i];
  }
  for (int i = 0; i < 4; ++i) {
    s.quaternion[i] = r.q_WB[i];
    s.contact[i] = r.contact[i];
    s.normal_force[i] = r.normal_force[i];
  }
  for (int k = 0; k < model::kJoints; ++k) {
    s.q[k] = r.q[k];
    s.qd[k] = r.qd[k];
    s.tau_measured[k] = r.tau_measured[k];
    s.tau_command[k] = r.tau_command[k];
  }
  s.wbc_status = static_cast<int8_t>(r.wbc_status);
  s.missed_replies_max = r.missed_max;
  s.estimator_innovation = r.estimator_innovation;
  s.compute_us_max = compute_max_;
  s.wake_jitter_us_max = jitter_max_;
  compute_max_ = jitter_max_ = 0.0;
  s.deadline_misses = it.deadline_misses;
  s.periods = it.periods;
  s.malformed_replies = static_cast<std::int64_t>(it.io.malformed_replies);
  s.unknown_frames = static_cast<std::int64_t>(it.io.unknown_frames);
  s.send_failures = static_cast<std::int64_t>(it.io.send_failures);
  s.foreign_commands = static_cast<std::int64_t>(it.io.foreign_commands);
  s.duplicate_replies = static_cast<std::int64_t>(it.io.duplicate_replies);
  s.conflicting_replies = static_cast<std::int64_t>(it.io.conflicting_replies);
  s.frames_clamped = static_cast<std::int64_t>(it.io.clamped_commands);
  s.frames_clamped_joint = it.io.clamped_joint;
  s.telemetry_dropped = static_cast<std::int64_t>(ring_.dropped());
  s.commands_accepted = static_cast<std::int64_t>(commands_.validator().accepted());
  s.commands_rejected = static_cast<std::int64_t>(commands_.validator().rejectedTotal());
  s.commands_clamped = static_cast<std::int64_t>(commands_.validator().clamped());
  s.commands_undecodable = static_cast<std::int64_t>(commands_.counters().undecodable);
  lcm_->publish("PRONK_STATE", &s);
}

}  // namespace pronk::runtime
