#include "core/runtime/operator_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pronk::runtime {

const char* rejectionName(Rejection r) {
  switch (r) {
    case Rejection::kNonFinite:
      return "non-finite field";
    case Rejection::kMode:
      return "unknown mode";
    case Rejection::kGait:
      return "unknown gait";
    case Rejection::kStale:
      return "stale";
    case Rejection::kFuture:
      return "from the future";
    case Rejection::kReordered:
      return "older than the last";
    case Rejection::kQueueFull:
      return "the controller's command queue is full";
    case Rejection::kUnscheduled:
      return "names a period (at_utime), but this controller takes commands on receipt (--scheduled-commands, "
             "lockstep only)";
    case Rejection::kTooFarAhead:
      return "names a period too far ahead of the controller's clock";
    case Rejection::kCount:
      break;
  }
  return "?";
}

CommandValidator::CommandValidator(const CommandLimits& limits, std::vector<std::string> gait_names)
    : limits_(limits), gaits_(std::move(gait_names)) {}

std::uint64_t CommandValidator::rejectedTotal() const {
  std::uint64_t n = 0;
  for (std::uint64_t r : rejected_) n += r;
  return n;
}

bool CommandValidator::reject(Rejection r) {
  ++rejected_[static_cast<int>(r)];
  last_rejection_ = r;
  return false;
}

std::string CommandValidator::explainRejection(const pronk_lcm::command_t& m, std::int64_t receipt_us) const {
  char buf[160];
  const double age = (static_cast<double>(receipt_us) - static_cast<double>(m.utime)) * 1e-6;
  switch (last_rejection_) {
    case Rejection::kMode:
      std::snprintf(buf, sizeof buf, "unknown mode %d (0 keep, 1 stand, 2 walk, 3 reset)", m.mode);
      return buf;
    case Rejection::kGait: {
      std::string known;
      for (const std::string& g : gaits_) known += (known.empty() ? "" : ", ") + g;
      return "unknown gait '" + m.gait.substr(0, 40) + "' (known: " + (known.empty() ? "none" : known) + ")";
    }
    case Rejection::kStale:
      std::snprintf(buf, sizeof buf,
                    "stale: received %.3g s after it was sent (limit %.3g s; are the sender's and the controller's "
                    "clocks in step?)",
                    age, limits_.max_age);
      return buf;
    case Rejection::kFuture:
      std::snprintf(buf, sizeof buf, "from the future: sent %.3g s after its receipt (limit %.3g s)", -age,
                    limits_.max_future);
      return buf;
    case Rejection::kReordered:
      return "older than the last from its sender (sequence not increasing)";
    case Rejection::kUnscheduled:
      if (limits_.scheduled) return "names a negative period (at_utime < 0)";
      return rejectionName(last_rejection_);
    default:
      return rejectionName(last_rejection_);
  }
}

std::string CommandValidator::explainClamp(std::uint8_t clamped) const {
  std::string out;
  char buf[80];
  auto add = [&](std::uint8_t bit, const char* text) {
    if (!(clamped & bit)) return;
    out += out.empty() ? "clamped: " : ", ";
    out += text;
  };
  std::snprintf(buf, sizeof buf, "v_x to ±%g m/s", limits_.v_x);
  add(kClampedVx, buf);
  std::snprintf(buf, sizeof buf, "v_y to ±%g m/s", limits_.v_y);
  add(kClampedVy, buf);
  std::snprintf(buf, sizeof buf, "yaw rate to ±%g rad/s", limits_.yaw_rate);
  add(kClampedYawRate, buf);
  std::snprintf(buf, sizeof buf, "height to %g..%g m", limits_.height_min, limits_.height_max);
  add(kClampedHeight, buf);
  return out;
}

CommandValidator::Sender* CommandValidator::findSender(std::int64_t id, std::int64_t receipt_us) {
  const double window_us = (limits_.max_age + limits_.max_future) * 1e6;
  for (Sender& s : senders_) {
    // Everything a sender sent before the window is stale by now: its sequence need not be kept.
    if (s.used && static_cast<double>(receipt_us) - static_cast<double>(s.last_receipt_us) > window_us) s.used = false;
    if (s.used && s.id == id) return &s;
  }
  return nullptr;
}

void CommandValidator::remember(Sender* known, std::int64_t id, std::int64_t sequence, std::int64_t receipt_us) {
  Sender* slot = known;
  if (slot == nullptr) {  // a free entry, else the one heard from longest ago
    slot = &senders_[0];
    for (Sender& s : senders_) {
      if (!s.used) {
        slot = &s;
        break;
      }
      if (s.last_receipt_us < slot->last_receipt_us) slot = &s;
    }
  }
  *slot = Sender{id, sequence, receipt_us, true};
}

bool CommandValidator::validate(const pronk_lcm::command_t& m, std::int64_t receipt_us, OperatorCommand& out,
                                bool& estop_seen) {
  estop_seen = m.estop;
  last_rejection_ = Rejection::kCount;
  last_clamped_ = 0;
  if (!std::isfinite(m.v_x) || !std::isfinite(m.v_y) || !std::isfinite(m.yaw_rate) || !std::isfinite(m.body_height))
    return reject(Rejection::kNonFinite);
  if (m.mode < 0 || m.mode > 3) return reject(Rejection::kMode);
  if (m.at_utime != 0 && (!limits_.scheduled || m.at_utime < 0)) return reject(Rejection::kUnscheduled);
  // In double: the difference of two arbitrary int64 values overflows.
  const double age = (static_cast<double>(receipt_us) - static_cast<double>(m.utime)) * 1e-6;
  if (age > limits_.max_age) return reject(Rejection::kStale);
  if (age < -limits_.max_future) return reject(Rejection::kFuture);
  Sender* sender = findSender(m.sender, receipt_us);
  if (sender != nullptr && m.sequence <= sender->last_sequence) return reject(Rejection::kReordered);
  int gait = -1;
  if (!m.gait.empty()) {
    const auto it = std::find(gaits_.begin(), gaits_.end(), m.gait);
    if (it == gaits_.end()) return reject(Rejection::kGait);
    gait = static_cast<int>(it - gaits_.begin());
  }
  remember(sender, m.sender, m.sequence, receipt_us);
  auto clamp = [&](double v, double lo, double hi, std::uint8_t bit) {
    const double c = std::clamp(v, lo, hi);
    if (c != v) last_clamped_ |= bit;
    return c;
  };
  out.mode = static_cast<CommandMode>(m.mode);
  out.estop = m.estop;
  out.v_x = clamp(m.v_x, -limits_.v_x, limits_.v_x, kClampedVx);
  out.v_y = clamp(m.v_y, -limits_.v_y, limits_.v_y, kClampedVy);
  out.yaw_rate = clamp(m.yaw_rate, -limits_.yaw_rate, limits_.yaw_rate, kClampedYawRate);
  out.body_height =
      m.body_height == 0.0 ? 0.0 : clamp(m.body_height, limits_.height_min, limits_.height_max, kClampedHeight);
  out.gait = gait;
  clamped_ += last_clamped_ != 0 ? 1 : 0;
  ++accepted_;
  return true;
}

CommandReceiver::CommandReceiver(const CommandLimits& limits, std::vector<std::string> gait_names)
    : validator_(limits, std::move(gait_names)) {}

CommandReceipt CommandReceiver::receive(const void* data, std::size_t size, std::int64_t receipt_us) noexcept {
  CommandReceipt receipt;
  inbox_.receive<pronk_lcm::command_t>(data, size, [&](const pronk_lcm::command_t& m) {
    receipt.decoded = true;
    receipt.message = m;
    OperatorCommand c;
    bool estop = false;
    const bool ok = validator_.validate(m, receipt_us, c, estop);
    receipt.rejection = validator_.lastRejection();
    if (!ok && !estop) return;
    ReceivedCommand rc;
    rc.command = ok ? c : OperatorCommand{};
    rc.accepted = ok;
    rc.estop = estop;
    rc.serial = ++serial_;
    rc.sender = m.sender;
    rc.sequence = m.sequence;
    rc.rejection = validator_.lastRejection();
    rc.clamped = validator_.lastClamped();
    rc.at_us = ok ? m.at_utime : 0;  // a rejected message's e-stop is taken at once
    // Full (the loop stopped taking them): dropped and counted by the ring, and answered here.
    receipt.queued = queue_.push(rc);
    if (!receipt.queued) receipt.rejection = Rejection::kQueueFull;
  });
  return receipt;
}

bool CommandSchedule::add(ReceivedCommand c, std::int64_t now_us, bool& estop_now) {
  estop_now = false;
  if (full()) return false;
  if (c.accepted && c.at_us > now_us + max_ahead_us_) {
    c.accepted = false;
    c.rejection = Rejection::kTooFarAhead;
  }
  // An e-stop acts now whenever its command is not taken now: it waits, or others wait before it.
  const bool due = !c.accepted || c.at_us <= now_us;
  estop_now = c.estop && (n_ > 0 || !due);
  slots_[(head_ + n_) % slots_.size()] = c;
  ++n_;
  return true;
}

bool CommandSchedule::takeDue(std::int64_t now_us, ReceivedCommand& out) {
  if (n_ == 0) return false;
  const ReceivedCommand& c = slots_[head_];
  if (c.accepted && c.at_us > now_us) return false;
  out = c;
  head_ = (head_ + 1) % slots_.size();
  --n_;
  return true;
}

}  // namespace pronk::runtime
