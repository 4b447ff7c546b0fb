// Bus semantics shared by every transport: every other node sees every frame, not its own;
// filters as SocketCAN's; names and errors say which bus failed.
#include "haul/can/can_bus.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <linux/futex.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>

#include <chrono>
#include <climits>
#include <cstdlib>
#include <string>
#include <thread>

#include "haul/can/odrive_can_simple.h"

namespace haul::can {
namespace {

CanFrame Frame(uint32_t id, uint8_t first_byte) {
  CanFrame f;
  f.id = id;
  f.len = 1;
  f.data[0] = first_byte;
  return f;
}

std::string ErrorOf(const std::string& spec) {
  try {
    OpenCanBus(spec);
  } catch (const CanError& e) {
    return e.what();
  }
  return "(no error)";
}

// Each unixbus test gets a folder of its own, so parallel runs do not meet.
class UnixBusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/haul-unixbus-test-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    setenv("HAUL_UNIXBUS_DIR", dir_.c_str(), 1);
  }
  void TearDown() override {
    unsetenv("HAUL_UNIXBUS_DIR");
    std::system(("rm -rf " + dir_).c_str());
  }
  std::string dir_;
};

void ExpectBusSemantics(CanBus& a, CanBus& b, CanBus& c) {
  ASSERT_EQ(a.Send(Frame(0x123, 1)), SendResult::kOk);
  CanFrame got;
  ASSERT_EQ(b.Receive(&got, 200), ReceiveResult::kFrame);
  EXPECT_EQ(got, Frame(0x123, 1));
  ASSERT_EQ(c.Receive(&got, 200), ReceiveResult::kFrame);
  EXPECT_EQ(got, Frame(0x123, 1));
  EXPECT_EQ(a.Receive(&got, 0), ReceiveResult::kTimeout) << "a node does not hear itself";
}

TEST(MemoryCanHub, EveryOtherEndpointSeesEveryFrame) {
  MemoryCanHub hub;
  auto a = hub.Connect();
  auto b = hub.Connect();
  auto c = hub.Connect();
  ExpectBusSemantics(*a, *b, *c);
}

TEST(MemoryCanHub, FiltersPassOnlyMatchingIdsAndBackPressureIsReported) {
  MemoryCanHub hub;
  CanBusOptions only_node_1;
  only_node_1.filters = {odrive::NodeFilter(1)};
  auto sender = hub.Connect();
  auto filtered = hub.Connect(only_node_1);
  sender->Send(Frame(0x041, 0));  // node 2 heartbeat
  sender->Send(Frame(0x021, 7));  // node 1 heartbeat
  CanFrame got;
  ASSERT_EQ(filtered->Receive(&got, 0), ReceiveResult::kFrame);
  EXPECT_EQ(got.id, 0x021u);
  EXPECT_EQ(filtered->Receive(&got, 0), ReceiveResult::kTimeout);
  hub.SetBackPressure(true);
  EXPECT_EQ(sender->Send(Frame(0x021, 1)), SendResult::kBackPressure);
  EXPECT_EQ(sender->counters().back_pressure, 1u);
}

TEST_F(UnixBusTest, EveryOtherNodeSeesEveryFrameAsTheLinuxRecord) {
  auto a = OpenCanBus("unixbus:t1");
  auto b = OpenCanBus("unixbus:t1");
  auto c = OpenCanBus("unixbus:t1");
  auto elsewhere = OpenCanBus("unixbus:t2");
  EXPECT_EQ(a->Name(), "unixbus:t1");
  ExpectBusSemantics(*a, *b, *c);
  CanFrame got;
  EXPECT_EQ(elsewhere->Receive(&got, 20), ReceiveResult::kTimeout) << "another bus is apart";
}

TEST_F(UnixBusTest, FiltersApplyAndALateJoinerIsHeard) {
  CanBusOptions only_node_1;
  only_node_1.filters = {odrive::NodeFilter(1)};
  auto sender = OpenCanBus("unixbus:f");
  auto filtered = OpenCanBus("unixbus:f", only_node_1);
  sender->Send(Frame(0x041, 0));
  sender->Send(Frame(0x02D, 5));
  CanFrame got;
  ASSERT_EQ(filtered->Receive(&got, 200), ReceiveResult::kFrame);
  EXPECT_EQ(got, Frame(0x02D, 5));
  auto late = OpenCanBus("unixbus:f");
  sender->Send(Frame(0x7FF, 9));
  ASSERT_EQ(late->Receive(&got, 200), ReceiveResult::kFrame);
  EXPECT_EQ(got, Frame(0x7FF, 9));
}

// A ring file written by hand, as a sender the tests play would: layout version 2 (unix_bus.cc:
// a 40-byte header, `claimed` at byte 16, `commits` at byte 24, 64 waiter slots of 96 bytes,
// then 40-byte slots of five words, `seq` first, all-ones while written).
class RingByHand {
 public:
  static constexpr size_t kHeaderWords = (40 + 64 * 96) / 8;
  static constexpr size_t kSize = kHeaderWords * 8 + kUnixBusCapacity * 40;

  // Maps `path`; problem() says why not (or that the file's size is not the layout's).
  explicit RingByHand(const std::string& path) {
    const int fd = open(path.c_str(), O_RDWR);
    struct stat st;
    if (fd < 0 || fstat(fd, &st) != 0) {
      problem_ = "cannot open " + path;
    } else if (static_cast<size_t>(st.st_size) != kSize) {
      problem_ = "the ring's layout changed: update the test";
    } else {
      void* map = mmap(nullptr, kSize, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
      if (map == MAP_FAILED) problem_ = "cannot map " + path;
      else words_ = static_cast<std::atomic<uint64_t>*>(map);
    }
    if (fd >= 0) close(fd);
  }
  ~RingByHand() {
    if (words_ != nullptr) munmap(words_, kSize);
  }
  const std::string& problem() const { return problem_; }

  // Claims the next sequence, its slot marked as being written; returns the sequence.
  uint64_t ClaimUnwritten() {
    const uint64_t seq = words_[2].fetch_add(1);
    Slot(seq)[0].store(~uint64_t{0});
    return seq;
  }
  std::atomic<uint64_t>* Slot(uint64_t seq) {
    return &words_[kHeaderWords + 5 * (seq % kUnixBusCapacity)];
  }
  // Commits the claimed `seq` with `can_id` from node 0 (no node has that number), as Send
  // does: the slot, then the commit word and a wake-up of its sleepers.
  void Commit(uint64_t seq, uint32_t can_id) {
    std::atomic<uint64_t>* slot = Slot(seq);
    slot[2].store(can_id);
    slot[3].store(1);
    slot[0].store(seq, std::memory_order_release);
    auto* commits = reinterpret_cast<std::atomic<uint32_t>*>(&words_[3]);
    commits->fetch_add(1);
    syscall(SYS_futex, reinterpret_cast<uint32_t*>(commits), FUTEX_WAKE, INT_MAX, nullptr,
            nullptr, 0);
  }

 private:
  std::atomic<uint64_t>* words_ = nullptr;
  std::string problem_;
};

// A sender killed between claiming a slot and committing it (as SIGKILL can do), made by hand
// in the ring file. Readers wait for that slot at most kStuckSlotNs (50 ms), count it lost and
// go on to the frames after it.
TEST_F(UnixBusTest, ASenderKilledMidFrameCostsReadersOneFrameAndFiftyMs) {
  auto sender = OpenCanBus("unixbus:d");
  auto reader = OpenCanBus("unixbus:d");
  RingByHand ring(dir_ + "/d/ring");
  ASSERT_EQ(ring.problem(), "");
  ring.ClaimUnwritten();
  ASSERT_EQ(sender->Send(Frame(0x001, 7)), SendResult::kOk);
  const auto t0 = std::chrono::steady_clock::now();
  CanFrame got;
  ASSERT_EQ(reader->Receive(&got, 1000), ReceiveResult::kFrame);
  const double waited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(got, Frame(0x001, 7));
  EXPECT_GE(waited_s, 0.045);
  EXPECT_LT(waited_s, 0.9);
  EXPECT_EQ(reader->counters().receive_overruns, 1u);
}

// A sender preempted between its claim and its commit, whose frame the reader's filters drop,
// with a wanted frame committed behind it: the reader, blocked at the unfinished slot, must
// wake when that slot commits (its sender wakes no filtered reader), not at the 50 ms stuck-slot
// timeout. The claim and the late commit are made by hand in the ring file, as above.
TEST_F(UnixBusTest, AReaderBlockedBehindAFrameItDropsWakesWhenThatFrameCommits) {
  CanBusOptions only_node_1;
  only_node_1.filters = {{0x020, 0x7E0}};
  auto sender = OpenCanBus("unixbus:o");
  auto filtered = OpenCanBus("unixbus:o", only_node_1);
  RingByHand ring(dir_ + "/o/ring");
  ASSERT_EQ(ring.problem(), "");
  const uint64_t seq = ring.ClaimUnwritten();
  ASSERT_EQ(sender->Send(Frame(0x021, 2)), SendResult::kOk);  // wanted, behind it
  std::thread late_commit([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ring.Commit(seq, 0x041);  // another node's id: the filters drop it
  });
  const auto t0 = std::chrono::steady_clock::now();
  CanFrame got;
  const ReceiveResult r = filtered->Receive(&got, 1000);
  const double waited_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  late_commit.join();
  ASSERT_EQ(r, ReceiveResult::kFrame);
  EXPECT_EQ(got, Frame(0x021, 2));
  EXPECT_LT(waited_ms, 40.0) << "waited for the stuck-slot timeout";
  EXPECT_EQ(filtered->counters().receive_overruns, 0u);
}

// What a starved reader would have had on CAN: no socket queue (net.unix.max_dgram_qlen is 10
// by default) decides how far behind a node may fall.
TEST_F(UnixBusTest, AReaderBehindByLessThanTheRingLosesNothing) {
  auto a = OpenCanBus("unixbus:q");
  auto slow = OpenCanBus("unixbus:q");
  const int n = static_cast<int>(kUnixBusCapacity) - 1;
  for (int i = 0; i < n; ++i) ASSERT_EQ(a->Send(Frame(0x001, i & 0xFF)), SendResult::kOk);
  CanFrame got;
  ReceiveInfo info;
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(slow->Receive(&got, 0, &info), ReceiveResult::kFrame) << "frame " << i;
    ASSERT_EQ(got, Frame(0x001, i & 0xFF));
    EXPECT_EQ(info.drained, i == n - 1) << "frame " << i;
  }
  EXPECT_EQ(slow->counters().receive_overruns, 0u);
  EXPECT_EQ(a->counters().back_pressure, 0u);
}

TEST_F(UnixBusTest, AReaderLappedByTheRingLosesTheOldestFramesCountedAndTheSenderNeverBlocks) {
  auto a = OpenCanBus("unixbus:s");
  auto slow = OpenCanBus("unixbus:s");
  const int n = static_cast<int>(kUnixBusCapacity) + 1000;
  for (int i = 0; i < n; ++i) ASSERT_EQ(a->Send(Frame(0x001, i & 0xFF)), SendResult::kOk);
  EXPECT_EQ(a->counters().back_pressure, 0u);
  CanFrame got;
  ASSERT_EQ(slow->Receive(&got, 0), ReceiveResult::kFrame);
  EXPECT_EQ(got, Frame(0x001, 1000 & 0xFF)) << "the first frame still in the ring";
  EXPECT_EQ(slow->counters().receive_overruns, 1000u);
}

TEST_F(UnixBusTest, AFrameCarriesTheTimeItWasPutOnTheBus) {
  auto a = OpenCanBus("unixbus:t");
  auto b = OpenCanBus("unixbus:t");
  CanFrame got;
  ReceiveInfo info;
  ASSERT_EQ(b->Receive(&got, 0, &info), ReceiveResult::kTimeout);
  EXPECT_TRUE(info.drained) << "nothing waiting";
  const auto before = std::chrono::steady_clock::now().time_since_epoch().count();
  a->Send(Frame(0x002, 1));
  const auto after = std::chrono::steady_clock::now().time_since_epoch().count();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));  // read late: stamp is the send's
  ASSERT_EQ(b->Receive(&got, 0, &info), ReceiveResult::kFrame);
  EXPECT_GE(info.arrival_ns, before);
  EXPECT_LE(info.arrival_ns, after);
  EXPECT_TRUE(info.drained);
  EXPECT_GE(info.drained_ns, after + 30000000);
}

TEST_F(UnixBusTest, AReceiverWaitingForAFrameWakesWhenItIsSent) {
  auto a = OpenCanBus("unixbus:w");
  auto b = OpenCanBus("unixbus:w");
  std::thread sender([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    a->Send(Frame(0x003, 3));
  });
  CanFrame got;
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(b->Receive(&got, 5000), ReceiveResult::kFrame);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  EXPECT_EQ(got, Frame(0x003, 3));
  sender.join();
}

// Voluntary context switches of the calling thread: one per sleep that ended in a wake-up.
long ThreadWakeUps() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return u.ru_nvcsw;
}

// What a filtered reader does while 200 frames for other nodes pass, one a millisecond, then
// one for it: how often it woke, and whether it got its frame.
struct FilteredWait {
  long wake_ups = 0;
  bool got_own = false;
};
FilteredWait WaitThroughOthersTraffic(const std::string& bus) {
  CanBusOptions only_node_1;
  only_node_1.filters = {{0x020, 0x7E0}};
  auto sender = OpenCanBus(bus);
  auto filtered = OpenCanBus(bus, only_node_1);
  FilteredWait result;
  std::atomic<bool> asleep{false};
  std::thread reader([&] {
    const long before = ThreadWakeUps();
    asleep = true;
    CanFrame got;
    result.got_own = filtered->Receive(&got, 3000) == ReceiveResult::kFrame && got.id == 0x021;
    result.wake_ups = ThreadWakeUps() - before;
  });
  while (!asleep) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  for (int k = 0; k < 200; ++k) {
    sender->Send(Frame(0x041 + (k % 8) * 0x20, 1));  // other nodes' ids: never pass
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  sender->Send(Frame(0x021, 2));  // node 1's
  reader.join();
  return result;
}

// As the kernel's can-raw filters: a sender wakes only the readers whose filters pass its
// frame, so a robot's agent sleeps through the other robots' traffic on a shared bus.
TEST_F(UnixBusTest, AFilteredReaderSleepsThroughFramesItsFiltersDrop) {
  const FilteredWait w = WaitThroughOthersTraffic("unixbus:z");
  EXPECT_TRUE(w.got_own);
  EXPECT_LT(w.wake_ups, 20) << "woken for frames its filters drop";
}

// A node killed holds its waiter slot (SIGKILL runs no destructor); the next reader takes over
// a slot whose process is gone, and still sleeps through the frames it does not want.
TEST_F(UnixBusTest, WaiterSlotsOfKilledNodesAreTakenOver) {
  for (int k = 0; k < 70; ++k) {  // more than the 64 slots
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      CanBusOptions filters;
      filters.filters = {{0x020, 0x7E0}};
      auto bus = OpenCanBus("unixbus:k", filters);
      raise(SIGKILL);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
  }
  const FilteredWait w = WaitThroughOthersTraffic("unixbus:k");
  EXPECT_TRUE(w.got_own);
  EXPECT_LT(w.wake_ups, 20) << "no waiter slot: woken for every frame";
}

// The control: a reader without filters is woken by the same traffic (so the test above
// measures what it names).
TEST_F(UnixBusTest, AnUnfilteredReaderIsWokenByEveryFrame) {
  auto sender = OpenCanBus("unixbus:u");
  auto every = OpenCanBus("unixbus:u");
  std::atomic<long> wake_ups{0};
  std::thread reader([&] {
    const long before = ThreadWakeUps();
    CanFrame got;
    int frames = 0;
    while (frames < 50 && every->Receive(&got, 3000) == ReceiveResult::kFrame) ++frames;
    wake_ups = ThreadWakeUps() - before;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  for (int k = 0; k < 50; ++k) {
    sender->Send(Frame(0x041, 1));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  reader.join();
  EXPECT_GE(wake_ups.load(), 10);
}

TEST_F(UnixBusTest, ANodeThatJoinsLaterHearsOnlyWhatIsSentAfterIt) {
  auto a = OpenCanBus("unixbus:j");
  a->Send(Frame(0x004, 1));
  auto b = OpenCanBus("unixbus:j");
  CanFrame got;
  EXPECT_EQ(b->Receive(&got, 0), ReceiveResult::kTimeout);
  a->Send(Frame(0x004, 2));
  ASSERT_EQ(b->Receive(&got, 0), ReceiveResult::kFrame);
  EXPECT_EQ(got, Frame(0x004, 2));
}

TEST(MemoryCanHub, ReceiveSaysWhenTheFrameCameAndWhetherMoreWait) {
  MemoryCanHub hub;
  auto a = hub.Connect();
  auto b = hub.Connect();
  a->Send(Frame(0x001, 1));
  a->Send(Frame(0x001, 2));
  CanFrame got;
  ReceiveInfo info;
  ASSERT_EQ(b->Receive(&got, 0, &info), ReceiveResult::kFrame);
  EXPECT_GT(info.arrival_ns, 0);
  EXPECT_FALSE(info.drained);
  ASSERT_EQ(b->Receive(&got, 0, &info), ReceiveResult::kFrame);
  EXPECT_TRUE(info.drained);
  EXPECT_EQ(b->Receive(&got, 0, &info), ReceiveResult::kTimeout);
  EXPECT_TRUE(info.drained);
}

TEST(CanBusSpec, NamesTransportAndRejectsUnknownOnes) {
  EXPECT_EQ(ParseCanBusSpec("can0").transport, "socketcan");
  EXPECT_EQ(ParseCanBusSpec("socketcan:vcan0").name, "vcan0");
  EXPECT_EQ(ParseCanBusSpec("unixbus:sim").transport, "unixbus");
  EXPECT_EQ(ErrorOf("udp:x"),
            "CAN bus 'udp:x': unknown transport 'udp' (expected socketcan:IFACE or unixbus:NAME)");
  EXPECT_EQ(ErrorOf("unixbus:"), "CAN bus 'unixbus:': empty interface or bus name");
  EXPECT_EQ(ErrorOf("unixbus:a/b"), "unixbus:a/b: a bus name is one word without '/', got 'a/b'");
}

TEST(SocketCan, FailureNamesTheBusAndTheCall) {
  const std::string error = ErrorOf("socketcan:haulnosuch0");
  // Without kernel CAN the socket call fails; with it, the interface lookup does.
  EXPECT_TRUE(error.rfind("socketcan:haulnosuch0: socket(PF_CAN, SOCK_RAW, CAN_RAW): ", 0) == 0 ||
              error.rfind("socketcan:haulnosuch0: ioctl(SIOCGIFINDEX): No such device", 0) == 0)
      << error;
}

// Runs where vcan0 is up (tests/vcan/run_in_vcan.sh sets HAUL_REQUIRE_VCAN=1 there, so a
// missing vcan0 fails instead of skipping).
TEST(SocketCan, BusSemanticsAndFiltersOnVcan0) {
  std::unique_ptr<CanBus> a, b, c, filtered;
  try {
    a = OpenCanBus("socketcan:vcan0");
  } catch (const CanError& e) {
    if (std::getenv("HAUL_REQUIRE_VCAN") != nullptr) FAIL() << e.what();
    GTEST_SKIP() << "no vcan0 here (" << e.what() << "); the vcan run covers this";
  }
  b = OpenCanBus("socketcan:vcan0");
  c = OpenCanBus("vcan0");
  CanBusOptions only_node_1;
  only_node_1.filters = {odrive::NodeFilter(1)};
  only_node_1.receive_buffer_bytes = 64 * 1024;
  filtered = OpenCanBus("socketcan:vcan0", only_node_1);
  EXPECT_EQ(a->InterfaceName(), "vcan0");
  ExpectBusSemantics(*a, *b, *c);
  CanFrame got;
  EXPECT_EQ(filtered->Receive(&got, 50), ReceiveResult::kTimeout) << "0x123 is node 9";
  a->Send(odrive::EncodeHeartbeat(1, {0, odrive::AxisState::kIdle}));
  ASSERT_EQ(filtered->Receive(&got, 200), ReceiveResult::kFrame);
  EXPECT_EQ(got, odrive::EncodeHeartbeat(1, {0, odrive::AxisState::kIdle}));
  CanFrame extended = Frame(0x021, 1);
  extended.extended = true;
  a->Send(extended);
  EXPECT_EQ(filtered->Receive(&got, 50), ReceiveResult::kTimeout) << "filters pass 11-bit only";
  ASSERT_EQ(b->Receive(&got, 200), ReceiveResult::kFrame);  // the heartbeat
  ASSERT_EQ(b->Receive(&got, 200), ReceiveResult::kFrame);
  EXPECT_EQ(got, extended);
  // The kernel's receive time, on the monotonic clock, and the queue drained behind it.
  const auto before = std::chrono::steady_clock::now().time_since_epoch().count();
  a->Send(Frame(0x7FF, 2));
  const auto after = std::chrono::steady_clock::now().time_since_epoch().count();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  ReceiveInfo info;
  ASSERT_EQ(b->Receive(&got, 200, &info), ReceiveResult::kFrame);
  EXPECT_EQ(got, Frame(0x7FF, 2));
  EXPECT_GE(info.arrival_ns, before);
  EXPECT_LE(info.arrival_ns, after + 1000000) << "stamped on arrival, not on the late read";
  EXPECT_TRUE(info.drained);
}

TEST(CanFrameText, ErrorFramesAreDescribed) {
  CanFrame f;
  f.error = true;
  f.id = 0x40 | 0x04;  // CAN_ERR_BUSOFF | CAN_ERR_CRTL
  f.len = 8;
  f.data[1] = 0x10;
  EXPECT_EQ(DescribeErrorFrame(f), "controller problem 0x10, bus-off");
  EXPECT_EQ(ToCandump(f), "20000044#0010000000000000");
}

}  // namespace
}  // namespace haul::can
