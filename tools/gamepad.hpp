// A Linux gamepad as an operator's controls, for `pronkctl joy`.
//
// Layout: the kernel's standard gamepad codes (Documentation/input/gamepad.rst), which the Xbox
// (xpad, xone) and PlayStation (hid-playstation, hid-sony) drivers both report, so one table
// serves both; only the axis ranges differ (xpad ±32767 centred on 0, PlayStation 0..255 centred
// on 128), and they are read from the device.
//
//   left stick        v_x (up: forward), v_y (left: positive)
//   right stick       yaw rate (left: positive, counter-clockwise)
//   LB / L1 (held)    the dead man: no motion, stand or walk unless it is held
//   A / Cross         stand          Y / Triangle   walk
//   X / Square        next gait      B / Circle     e-stop (always, dead man or not)
//   Back / Share      reset
//
// Gamepad is the logic alone (events in, actions and motion out), so it is tested without a
// device; GamepadDevice reads one through libevdev.
#pragma once

#include <array>
#include <optional>
#include <string>

struct libevdev;

namespace pronk::joy {

enum class Action { kNone, kStand, kWalk, kNextGait, kEStop, kReset, kDeadManReleased, kNeedDeadMan };

struct MotionLimits {
  double v_x = 1.0, v_y = 0.4, yaw_rate = 1.0;  // m/s, m/s, rad/s at full deflection
};

struct Motion {
  double v_x = 0.0, v_y = 0.0, yaw_rate = 0.0;
};

class Gamepad {
 public:
  // An axis's range as the device reports it (EVIOCGABS): the centre is the middle of the range;
  // deflections within the dead zone (the device's flat, at least 8 % of the half range) read 0.
  void setAxisRange(int code, int minimum, int maximum, int flat);
  // One evdev event (type, code, value); returns what it asks for. A stand or walk without the
  // dead man held gives kNeedDeadMan; releasing the dead man gives kDeadManReleased.
  Action event(int type, int code, int value);
  bool deadMan() const { return dead_man_; }
  // The motion the sticks ask for, scaled to the limits; zero unless the dead man is held.
  Motion motion(const MotionLimits& limits) const;
  double axis(int code) const;  // −1..1 after the dead zone; 0 for an axis never seen

 private:
  struct Axis {
    bool known = false;
    int minimum = -32768, maximum = 32767, flat = 0, value = 0;
  };
  static constexpr int kAxes = 6;  // ABS_X ABS_Y ABS_Z ABS_RX ABS_RY ABS_RZ
  std::array<Axis, kAxes> axes_{};
  bool dead_man_ = false;
};

// An evdev device that looks like a gamepad (sticks and the face buttons), opened read-only and
// non-blocking.
class GamepadDevice {
 public:
  // path "": the first /dev/input/event* that looks like a gamepad. Throws std::runtime_error
  // saying what was wrong (none found, permission denied, not a gamepad).
  explicit GamepadDevice(const std::string& path);
  ~GamepadDevice();
  GamepadDevice(const GamepadDevice&) = delete;
  GamepadDevice& operator=(const GamepadDevice&) = delete;

  int fd() const { return fd_; }
  const std::string& name() const { return name_; }
  const std::string& path() const { return path_; }
  // The axis ranges into `pad`.
  void describe(Gamepad& pad) const;
  // Every pending event into `pad`, each action passed to `on_action`; false once the device
  // is gone (unplugged).
  template <class OnAction>
  bool drain(Gamepad& pad, OnAction&& on_action);

 private:
  int next(int& type, int& code, int& value);  // 1 event, 0 none pending, −1 gone
  int fd_ = -1;
  libevdev* dev_ = nullptr;
  std::string name_, path_;
  bool syncing_ = false;
};

template <class OnAction>
bool GamepadDevice::drain(Gamepad& pad, OnAction&& on_action) {
  int type = 0, code = 0, value = 0, r = 0;
  while ((r = next(type, code, value)) == 1) {
    const Action a = pad.event(type, code, value);
    if (a != Action::kNone) on_action(a);
  }
  return r == 0;
}

}  // namespace pronk::joy
