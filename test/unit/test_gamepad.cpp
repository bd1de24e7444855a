// pronkctl joy's gamepad logic, without a device: the stick normalisation (centre, dead zone,
// full deflection) on both layouts' ranges, the dead man gating motion, stand and walk, and the
// button table. The device path (libevdev on a uinput pad) is test/tools/test_gamepad_uinput.py.
#include <gtest/gtest.h>
#include <linux/input.h>

#include <cmath>

#include "tools/gamepad.hpp"

namespace pronk::joy {
namespace {

struct Layout {
  const char* name;
  int minimum, maximum, flat;
};
// xpad: signed 16-bit centred on 0; hid-playstation: 0..255 centred on 128.
const Layout kLayouts[] = {{"Xbox", -32768, 32767, 128}, {"PlayStation", 0, 255, 0}};

Gamepad padFor(const Layout& l) {
  Gamepad p;
  for (int code : {ABS_X, ABS_Y, ABS_RX, ABS_RY}) p.setAxisRange(code, l.minimum, l.maximum, l.flat);
  return p;
}

TEST(Gamepad, SticksReadCentreDeadZoneAndFullDeflectionOnBothLayouts) {
  for (const Layout& l : kLayouts) {
    Gamepad p = padFor(l);
    const double centre = 0.5 * (l.minimum + l.maximum), half = 0.5 * (l.maximum - l.minimum);
    auto at = [&](double fraction) { return static_cast<int>(std::lround(centre + fraction * half)); };
    p.event(EV_ABS, ABS_X, at(0.0));
    EXPECT_EQ(p.axis(ABS_X), 0.0) << l.name;
    p.event(EV_ABS, ABS_X, at(0.05));
    EXPECT_EQ(p.axis(ABS_X), 0.0) << l.name << ": inside the 8 % dead zone";
    p.event(EV_ABS, ABS_X, l.maximum);
    EXPECT_NEAR(p.axis(ABS_X), 1.0, 1e-9) << l.name;
    p.event(EV_ABS, ABS_X, l.minimum);
    EXPECT_NEAR(p.axis(ABS_X), -1.0, 1e-9) << l.name;
    // Half way between the dead zone's edge and the end reads one half (rescaled, continuous).
    p.event(EV_ABS, ABS_X, at(0.54));
    EXPECT_NEAR(p.axis(ABS_X), 0.5, 0.02) << l.name;
    EXPECT_EQ(p.axis(ABS_RY), 0.0) << "an axis never moved reads 0";
  }
}

TEST(Gamepad, MotionNeedsTheDeadManAndHasTheRightSigns) {
  for (const Layout& l : kLayouts) {
    Gamepad p = padFor(l);
    const MotionLimits lim{1.0, 0.4, 0.8};
    p.event(EV_ABS, ABS_Y, l.minimum);   // left stick up
    p.event(EV_ABS, ABS_X, l.minimum);   // and left
    p.event(EV_ABS, ABS_RX, l.maximum);  // right stick right
    Motion m = p.motion(lim);
    EXPECT_EQ(m.v_x, 0.0) << l.name << ": no dead man, no motion";
    EXPECT_EQ(m.yaw_rate, 0.0);
    EXPECT_EQ(p.event(EV_KEY, BTN_TL, 1), Action::kNone);
    m = p.motion(lim);
    EXPECT_NEAR(m.v_x, 1.0, 1e-9) << l.name << ": up is forward";
    EXPECT_NEAR(m.v_y, 0.4, 1e-9) << l.name << ": left is +y";
    EXPECT_NEAR(m.yaw_rate, -0.8, 1e-9) << l.name << ": right is clockwise";
    EXPECT_EQ(p.event(EV_KEY, BTN_TL, 0), Action::kDeadManReleased);
    EXPECT_EQ(p.motion(lim).v_x, 0.0);
  }
}

TEST(Gamepad, ButtonsMapToActionsAndStandAndWalkNeedTheDeadMan) {
  Gamepad p = padFor(kLayouts[0]);
  EXPECT_EQ(p.event(EV_KEY, BTN_SOUTH, 1), Action::kNeedDeadMan);
  EXPECT_EQ(p.event(EV_KEY, BTN_NORTH, 1), Action::kNeedDeadMan);
  EXPECT_EQ(p.event(EV_KEY, BTN_EAST, 1), Action::kEStop) << "the e-stop never waits for the dead man";
  EXPECT_EQ(p.event(EV_KEY, BTN_SELECT, 1), Action::kReset);
  EXPECT_EQ(p.event(EV_KEY, BTN_WEST, 1), Action::kNextGait);
  p.event(EV_KEY, BTN_TL, 1);
  EXPECT_EQ(p.event(EV_KEY, BTN_SOUTH, 1), Action::kStand);
  EXPECT_EQ(p.event(EV_KEY, BTN_SOUTH, 2), Action::kNone) << "autorepeat is not a press";
  EXPECT_EQ(p.event(EV_KEY, BTN_SOUTH, 0), Action::kNone) << "a release is not a press";
  EXPECT_EQ(p.event(EV_KEY, BTN_NORTH, 1), Action::kWalk);
  EXPECT_EQ(p.event(EV_KEY, BTN_TR, 1), Action::kNone) << "unmapped";
  EXPECT_EQ(p.event(EV_SYN, SYN_REPORT, 0), Action::kNone);
}

}  // namespace
}  // namespace pronk::joy
