// InputStore's wait for a frame: the planner's tick starts on a frame that arrives in its
// window, never on one that was already waiting (planner_main.cc RunLoop, issue 15).
#include "team_io.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace haul::planner {
namespace {

using std::chrono::milliseconds;
using Steady = std::chrono::steady_clock;

msg::MocapFrame Frame(uint64_t number) {
  msg::MocapFrame f;
  f.frame_number = number;
  return f;
}

double MsSince(Steady::time_point t) {
  return std::chrono::duration<double, std::milli>(Steady::now() - t).count();
}

TEST(InputStoreWait, AFrameAlreadyWaitingDoesNotEndTheWaitANewOneDoes) {
  const TeamConfig config;
  const MonotonicClock mono;
  InputStore store(config, mono);
  store.OnMocap(Frame(1));  // waiting before the window opens
  const auto start = Steady::now();
  std::thread camera([&] {
    std::this_thread::sleep_for(milliseconds(60));
    store.OnMocap(Frame(2));
  });
  store.WaitForFrame(start + milliseconds(10), start + milliseconds(5000));
  const double waited_ms = MsSince(start);
  camera.join();
  EXPECT_GE(waited_ms, 59.0) << "the tick ran on the frame that was already waiting";
  EXPECT_LT(waited_ms, 4000.0) << "the new frame did not end the wait";
  EXPECT_EQ(store.Snapshot().mocap.frame.frame_number, 2u);
}

TEST(InputStoreWait, WithNoNewFrameTheWaitEndsAtTheLatestTime) {
  const TeamConfig config;
  const MonotonicClock mono;
  InputStore store(config, mono);
  store.OnMocap(Frame(1));
  const auto start = Steady::now();
  store.WaitForFrame(start + milliseconds(5), start + milliseconds(80));
  EXPECT_GE(MsSince(start), 79.0) << "ended before the stall deadline without a new frame";
  EXPECT_EQ(store.Snapshot().mocap.frame.frame_number, 1u);
}

TEST(InputStoreWait, TheSnapshotCarriesWhenTheFrameArrivedOnBothClocks) {
  const TeamConfig config;
  const MonotonicClock mono;
  const WallClock wall;
  InputStore store(config, mono);
  const int64_t before = wall.NowNs();
  store.OnMocap(Frame(3));
  const MocapInput in = store.Snapshot().mocap;
  EXPECT_TRUE(in.has_frame);
  EXPECT_GE(in.received_wall_ns, before);
  EXPECT_LE(in.received_wall_ns, wall.NowNs());
  EXPECT_GT(in.received_ns, 0);
}

}  // namespace
}  // namespace haul::planner
