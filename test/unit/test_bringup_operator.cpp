// The keyboard dead-man and e-stop, fed through a pipe as a test feeds the tool.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstring>

#include "core/bringup/session.hpp"

namespace pronk::bringup {
namespace {

class Keys : public ::testing::Test {
 protected:
  Keys() {
    EXPECT_EQ(pipe(fds), 0);
  }
  ~Keys() override {
    close(fds[0]);
    if (fds[1] >= 0) close(fds[1]);
  }
  void press(const char* bytes) { ASSERT_EQ(write(fds[1], bytes, strlen(bytes)), static_cast<ssize_t>(strlen(bytes))); }
  int fds[2];
};

constexpr std::int64_t kMs = 1000000;

TEST_F(Keys, AKeyHoldsTheDeadManForItsTime) {
  KeyboardOperator op(fds[0], 0.5);
  op.update(0);
  EXPECT_FALSE(op.held(0));  // nothing pressed yet
  press(" ");
  op.update(1000 * kMs);
  EXPECT_TRUE(op.held(1000 * kMs));
  EXPECT_TRUE(op.held(1500 * kMs));
  EXPECT_FALSE(op.held(1501 * kMs));  // let go: the repeat stopped
  press("a");
  op.update(2000 * kMs);
  EXPECT_TRUE(op.held(2100 * kMs));
  EXPECT_FALSE(op.estop());
}

TEST_F(Keys, EachStopKeyStops) {
  for (const char* key : {"x", "q", "\x1b", "\x03"}) {
    SCOPED_TRACE(static_cast<int>(key[0]));
    int p[2];
    ASSERT_EQ(pipe(p), 0);
    KeyboardOperator op(p[0], 0.5);
    ASSERT_EQ(write(p[1], "  ", 2), 2);
    ASSERT_EQ(write(p[1], key, 1), 1);
    op.update(0);
    EXPECT_TRUE(op.estop());
    EXPECT_FALSE(op.held(0));
    ASSERT_EQ(write(p[1], " ", 1), 1);  // and it stays stopped
    op.update(kMs);
    EXPECT_FALSE(op.held(kMs));
    close(p[0]);
    close(p[1]);
  }
}

TEST_F(Keys, TheDescriptorIsLeftAsItWas) {
  const int before = fcntl(fds[0], F_GETFL);
  {
    KeyboardOperator op(fds[0], 0.5);
    EXPECT_NE(fcntl(fds[0], F_GETFL) & O_NONBLOCK, 0);
  }
  EXPECT_EQ(fcntl(fds[0], F_GETFL), before);
}

TEST_F(Keys, TheEndOfInputStops) {
  KeyboardOperator op(fds[0], 0.5);
  press(" ");
  op.update(0);
  EXPECT_TRUE(op.held(0));
  close(fds[1]);
  fds[1] = -1;
  op.update(kMs);
  EXPECT_TRUE(op.estop());
  EXPECT_FALSE(op.held(kMs));
}

}  // namespace
}  // namespace pronk::bringup
