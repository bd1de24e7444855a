#include "core/runtime/telemetry.hpp"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>

#include "firmware_if/lcm_subscribe.hpp"
#include "pronk_lcm/command_ack_t.hpp"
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
  const std::int64_t now = wallMicros();
  const CommandReceipt r = commands_.receive(rbuf->data, rbuf->data_size, now);
  // Queued ones are answered once the loop has run them; an undecodable one names no sender.
  if (r.decoded && !r.queued) publishRejection(r, now);
}

std::string Telemetry::gaitName(int gait) const {
  const std::vector<std::string>& names = commands_.validator().gaitNames();
  return gait >= 0 && gait < static_cast<int>(names.size()) ? names[static_cast<std::size_t>(gait)] : "";
}

void Telemetry::publishRejection(const CommandReceipt& r, std::int64_t receipt_us) {
  pronk_lcm::command_ack_t a{};
  a.sender = r.message.sender;
  a.sequence = r.message.sequence;
  a.outcome = 2;
  a.reason = r.rejection == Rejection::kQueueFull ? rejectionName(r.rejection)
                                                  : commands_.validator().explainRejection(r.message, receipt_us);
  a.mode = modeName(mode_);
  lcm_->publish("PRONK_COMMAND_ACK", &a);
}

void Telemetry::publishAck(const CommandAck& k) {
  pronk_lcm::command_ack_t a{};
  a.utime = static_cast<std::int64_t>(k.time * 1e6);
  a.sender = k.sender;
  a.sequence = k.sequence;
  a.mode = modeName(k.mode);
  a.gait = gaitName(k.gait);
  if (!k.accepted) {  // rejected by the loop, or an e-stop from a message otherwise rejected
    a.outcome = 2;
    a.reason = rejectionName(k.rejection);
    if (k.estop) a.note = "its e-stop was taken";
  } else {
    a.v_x = k.taken.v_x;
    a.v_y = k.taken.v_y;
    a.yaw_rate = k.taken.yaw_rate;
    a.body_height = k.taken.body_height;
    if (k.refusal.reason != nullptr) {
      a.outcome = 3;
      a.reason = k.refusal.reason;
      if (k.refusal.detail >= 0) a.reason += " (#" + std::to_string(k.refusal.detail) + ")";
    } else if (k.clamped != 0) {
      a.outcome = 1;
      a.reason = commands_.validator().explainClamp(k.clamped);
    }
    if (k.walk_pending)
      a.note = "the walk starts once the stand has settled";
    else if (k.asked_motion && k.mode != Mode::kLocomotion)
      a.note = std::string("not walking (") + modeName(k.mode) + "): the motion applies once walking";
  }
  lcm_->publish("PRONK_COMMAND_ACK", &a);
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
    CommandAck ack;
    while (acks_.pop(ack)) publishAck(ack);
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
    CommandAck ack;
    while (acks_.pop(ack)) {
      publishAck(ack);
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
    last_transition_ = e.from_mode + " -> " + e.to_mode + ": " + e.reason;
    if (e.detail >= 0) last_transition_ += " (#" + std::to_string(e.detail) + ")";
    last_transition_time_ = it.rec.time;
  }
  mode_ = it.rec.mode;
  if (it.rec.motion_timed_out != motion_timed_out_) {
    motion_timed_out_ = it.rec.motion_timed_out;
    if (motion_timed_out_) {
      std::printf("pronk-controller: %.3f s: no command for the command timeout: walking on the spot\n", it.rec.time);
      std::fflush(stdout);
    }
  }
  compute_max_ = std::max(compute_max_, it.compute_us);
  jitter_max_ = std::max(jitter_max_, it.wake_jitter_us);
  if (++count_ % decimation_ != 0 && !it.has_transition) return;
  pronk_lcm::controller_state_t s;
  const TickRecord& r = it.rec;
  s.utime = utime;
  s.mode = modeName(r.mode);
  s.last_transition = last_transition_;
  s.last_transition_time = last_transition_time_;
  s.gait = gaitName(r.operator_gait);
  for (int i = 0; i < 3; ++i) s.command[i] = r.command[i];
  s.motion_timed_out = r.motion_timed_out;
  for (int i = 0; i < 3; ++i) {
    s.position[i] = r.p_WB[i];
    s.velocity[i] = r.v_WB[i];
    s.angular_velocity[i] = r.omega_B[i];
  }
  for (int i = 0; i < 4; ++i) {
    s.quaternion[i] = r.q_WB[i];
    s.contact[i] = r.contact[i];
    s.normal_force[i] = r.normal_force[i];
    s.slipping[i] = r.slipping[i];
  }
  s.friction_scale = r.friction_scale;
  s.slips = r.slips;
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
  s.commands_refused = static_cast<std::int64_t>(it.commands_refused);
  lcm_->publish("PRONK_STATE", &s);
}

}  // namespace pronk::runtime
