#include "tools/gamepad.hpp"

#include <fcntl.h>
#include <libevdev/libevdev.h>
#include <linux/input.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace pronk::joy {

void Gamepad::setAxisRange(int code, int minimum, int maximum, int flat) {
  if (code < 0 || code >= kAxes || maximum <= minimum) return;
  Axis& a = axes_[static_cast<std::size_t>(code)];
  a.minimum = minimum;
  a.maximum = maximum;
  a.flat = std::max(0, flat);
  a.value = minimum + (maximum - minimum) / 2;
}

double Gamepad::axis(int code) const {
  if (code < 0 || code >= kAxes) return 0.0;
  const Axis& a = axes_[static_cast<std::size_t>(code)];
  if (!a.known) return 0.0;
  const double centre = 0.5 * (a.minimum + a.maximum), half = 0.5 * (a.maximum - a.minimum);
  const double v = std::clamp((a.value - centre) / half, -1.0, 1.0);
  const double dead = std::clamp(a.flat / half, 0.08, 0.5);
  if (std::abs(v) <= dead) return 0.0;
  return std::copysign((std::abs(v) - dead) / (1.0 - dead), v);
}

Action Gamepad::event(int type, int code, int value) {
  if (type == EV_ABS && code >= 0 && code < kAxes) {
    Axis& a = axes_[static_cast<std::size_t>(code)];
    a.known = true;
    a.value = value;
    return Action::kNone;
  }
  if (type != EV_KEY || value == 2) return Action::kNone;  // 2: autorepeat
  const bool pressed = value == 1;
  if (code == BTN_TL) {
    const bool was = dead_man_;
    dead_man_ = pressed;
    return was && !pressed ? Action::kDeadManReleased : Action::kNone;
  }
  if (!pressed) return Action::kNone;
  switch (code) {
    case BTN_EAST:
      return Action::kEStop;
    case BTN_SELECT:
      return Action::kReset;
    case BTN_WEST:
      return Action::kNextGait;
    case BTN_SOUTH:
      return dead_man_ ? Action::kStand : Action::kNeedDeadMan;
    case BTN_NORTH:
      return dead_man_ ? Action::kWalk : Action::kNeedDeadMan;
    default:
      return Action::kNone;
  }
}

Motion Gamepad::motion(const MotionLimits& limits) const {
  if (!dead_man_) return {};
  // Up and left read negative on both layouts; forward, left and counter-clockwise are positive.
  return {-axis(ABS_Y) * limits.v_x, -axis(ABS_X) * limits.v_y, -axis(ABS_RX) * limits.yaw_rate};
}

namespace {

bool looksLikeGamepad(libevdev* d) {
  return libevdev_has_event_code(d, EV_ABS, ABS_X) && libevdev_has_event_code(d, EV_ABS, ABS_Y) &&
         libevdev_has_event_code(d, EV_ABS, ABS_RX) && libevdev_has_event_code(d, EV_KEY, BTN_SOUTH) &&
         libevdev_has_event_code(d, EV_KEY, BTN_EAST) && libevdev_has_event_code(d, EV_KEY, BTN_TL);
}

// Opens `path` as a gamepad: the fd and device, or an error message.
bool openPad(const std::string& path, int& fd, libevdev*& dev, std::string& why) {
  fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    why = path + ": " + std::strerror(errno) +
          (errno == EACCES ? " (input devices belong to root and group 'input': add yourself to it)" : "");
    return false;
  }
  const int r = libevdev_new_from_fd(fd, &dev);
  if (r < 0) {
    why = path + ": not an evdev device: " + std::strerror(-r);
  } else if (!looksLikeGamepad(dev)) {
    why = path + " (" + libevdev_get_name(dev) + "): not a gamepad (needs both sticks, A, B and LB)";
  } else {
    return true;
  }
  if (dev != nullptr) libevdev_free(dev);
  dev = nullptr;
  ::close(fd);
  fd = -1;
  return false;
}

}  // namespace

GamepadDevice::GamepadDevice(const std::string& path) {
  std::string why;
  if (!path.empty()) {
    if (!openPad(path, fd_, dev_, why)) throw std::runtime_error(why);
    path_ = path;
  } else {
    std::vector<std::string> candidates;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/dev/input", ec))
      if (e.path().filename().string().rfind("event", 0) == 0) candidates.push_back(e.path().string());
    std::sort(candidates.begin(), candidates.end());
    std::string reasons;
    for (const std::string& c : candidates) {
      if (openPad(c, fd_, dev_, why)) {
        path_ = c;
        break;
      }
      reasons += "\n  " + why;
    }
    if (fd_ < 0)
      throw std::runtime_error("no gamepad found in /dev/input" + (reasons.empty() ? " (no input devices)" : reasons));
  }
  name_ = libevdev_get_name(dev_);
}

GamepadDevice::~GamepadDevice() {
  if (dev_ != nullptr) libevdev_free(dev_);
  if (fd_ >= 0) ::close(fd_);
}

void GamepadDevice::describe(Gamepad& pad) const {
  for (int code : {ABS_X, ABS_Y, ABS_Z, ABS_RX, ABS_RY, ABS_RZ}) {
    const input_absinfo* a = libevdev_get_abs_info(dev_, static_cast<unsigned>(code));
    if (a == nullptr) continue;
    pad.setAxisRange(code, a->minimum, a->maximum, a->flat);
    pad.event(EV_ABS, code, a->value);  // where the stick is now
  }
}

int GamepadDevice::next(int& type, int& code, int& value) {
  input_event ev{};
  const int r = libevdev_next_event(dev_, syncing_ ? LIBEVDEV_READ_FLAG_SYNC : LIBEVDEV_READ_FLAG_NORMAL, &ev);
  if (r == -EAGAIN) {
    if (!syncing_) return 0;
    syncing_ = false;  // the resync is complete: normal events again
    return next(type, code, value);
  }
  if (r < 0) return -1;  // ENODEV: unplugged
  // Events were dropped by the kernel (a full buffer): libevdev hands out the differences.
  if (r == LIBEVDEV_READ_STATUS_SYNC) syncing_ = true;
  type = ev.type;
  code = ev.code;
  value = ev.value;
  return 1;
}

}  // namespace pronk::joy
