// The userspace virtual bus: one ring of frames in a shared file that every node of the bus
// maps. A sender claims the next sequence number, writes its slot and commits it; each reader
// follows the sequence at its own pace from where it joined. Nobody waits for anybody: a
// reader more than the ring behind loses the oldest frames (an overrun, counted), as a CAN
// controller would. Readers sleep on a futex in the file and senders wake them.
//
// Slots are seqlocks of 64-bit atomics (lock-free and address-free on every 64-bit Linux
// target), so a frame is read without a lock and a torn read is detected, never used. A sender
// killed between its claim and its commit leaves one slot that never commits: readers skip it
// after kStuckSlotNs, counted as an overrun.
//
// A sender wakes only the readers whose receive filters pass its frame, as the kernel's can-raw
// filters do: each reader has a waiter slot in the file with its filters and its own futex
// word. Without that every frame would wake every node (16 robots: each agent woken for the
// other 15 robots' traffic, about 700 times a second). A reader that finds no free slot sleeps
// on the shared `commits` word, which every commit wakes.
#include <fcntl.h>
#include <signal.h>
#include <linux/futex.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <thread>

#include "can_internal.h"
#include "transports.h"

namespace haul::can::internal {
namespace {

constexpr uint64_t kMagic = 0x3276'6e69'7262'7568;  // "haubrinv2": the layout below, version 2
constexpr uint64_t kWriting = ~uint64_t{0};         // a slot whose frame is being written
constexpr int64_t kStuckSlotNs = 50'000'000;        // a claim not committed after this: lost
constexpr int kJoinWaitMs = 2000;                   // for a file another node is creating

struct Slot {
  std::atomic<uint64_t> seq;       // the sequence committed here; kWriting while written
  std::atomic<uint64_t> stamp_ns;  // when it was put on the bus (CLOCK_MONOTONIC)
  std::atomic<uint64_t> id_node;   // Linux can_id (low 32 bits) | sending node (high 32)
  std::atomic<uint64_t> len;
  std::atomic<uint64_t> data;  // the 8 data bytes
};

constexpr uint32_t kWaiters = 64;       // readers that get a filtered wake-up
constexpr uint32_t kWaiterFilters = 8;  // a reader with more filters is woken for every frame

// One reader's wake-up: who holds it, what it wants, and its futex word.
struct Waiter {
  std::atomic<uint64_t> owner;         // 0: free; else node | pid << 32 of the reader
  std::atomic<uint32_t> word;          // futex word: a sender bumps it to wake this reader
  std::atomic<uint32_t> sleeping;      // 1 while the reader waits on `word`
  std::atomic<uint32_t> every_frame;   // 1: no filters (or too many to hold here)
  std::atomic<uint32_t> error_frames;  // 1: error frames pass
  std::atomic<uint32_t> filter_count;
  uint32_t reserved;
  std::atomic<uint64_t> filters[kWaiterFilters];  // id | mask << 32 (CanFilter)
};

struct Header {
  std::atomic<uint64_t> magic;      // kMagic once the creator has initialised the file
  std::atomic<uint64_t> capacity;   // slots
  std::atomic<uint64_t> claimed;    // the next sequence a sender will claim
  std::atomic<uint32_t> commits;    // futex word: bumped after every commit
  std::atomic<uint32_t> sleepers;   // readers without a waiter slot waiting on `commits`
  std::atomic<uint32_t> next_node;  // node numbers, so a node skips its own frames
  uint32_t reserved;
  Waiter waiters[kWaiters];
};

static_assert(std::atomic<uint64_t>::is_always_lock_free, "unixbus needs lock-free 64-bit atomics");
static_assert(std::atomic<uint32_t>::is_always_lock_free, "unixbus needs lock-free 32-bit atomics");

constexpr size_t FileSize() { return sizeof(Header) + kUnixBusCapacity * sizeof(Slot); }

std::string BusFolder(const std::string& name) {
  const char* base = std::getenv("HAUL_UNIXBUS_DIR");
  return std::string(base != nullptr && base[0] != '\0' ? base : "/dev/shm/haul-unixbus") + "/" +
         name;
}

void MakeFolders(const std::string& bus, const std::string& path) {
  for (size_t slash = path.find('/', 1);; slash = path.find('/', slash + 1)) {
    const std::string part = path.substr(0, slash);
    if (mkdir(part.c_str(), 0777) < 0 && errno != EEXIST) {
      throw CanError(ErrnoText(bus, "mkdir " + part, errno));
    }
    if (slash == std::string::npos) return;
  }
}

void FutexWait(std::atomic<uint32_t>* word, uint32_t expected, int timeout_ms) {
  const struct timespec ts = {timeout_ms / 1000, (timeout_ms % 1000) * 1000000L};
  syscall(SYS_futex, reinterpret_cast<uint32_t*>(word), FUTEX_WAIT, expected, &ts, nullptr, 0);
}

void FutexWakeAll(std::atomic<uint32_t>* word) {
  syscall(SYS_futex, reinterpret_cast<uint32_t*>(word), FUTEX_WAKE, INT_MAX, nullptr, nullptr, 0);
}

// Whether the reader of `w` wants the frame `raw` (Passes() on the filters it stored).
bool Wants(const Waiter& w, const struct can_frame& raw) {
  if ((raw.can_id & CAN_ERR_FLAG) != 0) return w.error_frames.load(std::memory_order_relaxed);
  if (w.every_frame.load(std::memory_order_relaxed) != 0) return true;
  if ((raw.can_id & CAN_EFF_FLAG) != 0) return false;  // filters name 11-bit ids
  const uint32_t id = raw.can_id & CAN_SFF_MASK;
  const uint32_t n = std::min(w.filter_count.load(std::memory_order_relaxed), kWaiterFilters);
  for (uint32_t k = 0; k < n; ++k) {
    const uint64_t f = w.filters[k].load(std::memory_order_relaxed);
    const uint32_t fid = static_cast<uint32_t>(f), mask = static_cast<uint32_t>(f >> 32);
    if ((id & mask) == (fid & mask)) return true;
  }
  return false;
}

// Wakes every sleeping reader but the sender's own node (`node`) that wants `raw`. Called after
// the frame's commit.
void WakeWaiters(Header& h, uint32_t node, const struct can_frame& raw) {
  std::atomic_thread_fence(std::memory_order_seq_cst);  // pairs with Sleep's: no lost wake-up
  for (Waiter& w : h.waiters) {
    if (w.sleeping.load(std::memory_order_acquire) == 0 || !Wants(w, raw)) continue;
    if (static_cast<uint32_t>(w.owner.load(std::memory_order_relaxed)) == node) continue;
    w.word.fetch_add(1, std::memory_order_release);
    FutexWakeAll(&w.word);
  }
}

// Whether the process that holds a waiter slot is gone. The nodes of a bus share a PID
// namespace (they share /dev/shm and the ring's futexes); a node in another one would look gone.
bool ProcessGone(uint64_t owner) {
  const pid_t pid = static_cast<pid_t>(owner >> 32);
  return pid > 0 && kill(pid, 0) < 0 && errno == ESRCH;
}

// Frees the slots of nodes whose process died (SIGKILL runs no destructor, and one killed asleep
// would cost every matching send a futex wake for the rest of the bus's life).
void FreeDeadWaiters(Header& h) {
  for (Waiter& w : h.waiters) {
    uint64_t held = w.owner.load(std::memory_order_acquire);
    if (held == 0 || !ProcessGone(held)) continue;
    if (w.owner.compare_exchange_strong(held, 0, std::memory_order_acq_rel)) {
      w.sleeping.store(0, std::memory_order_relaxed);  // nobody sleeps on a free slot
    }
  }
}

// A waiter slot for node `node` with the reader's filters, or nullptr when all are held by
// live processes.
Waiter* TakeWaiter(Header& h, uint32_t node, const CanBusOptions& options) {
  FreeDeadWaiters(h);
  const uint64_t me = node | (static_cast<uint64_t>(getpid()) << 32);
  for (Waiter& w : h.waiters) {
    uint64_t held = 0;
    if (!w.owner.compare_exchange_strong(held, me, std::memory_order_acq_rel)) continue;
    w.sleeping.store(0, std::memory_order_relaxed);
    w.error_frames.store(options.error_frames ? 1 : 0, std::memory_order_relaxed);
    const size_t n = options.filters.size();
    w.every_frame.store(n == 0 || n > kWaiterFilters ? 1 : 0, std::memory_order_relaxed);
    for (size_t k = 0; k < n && k < kWaiterFilters; ++k) {
      const CanFilter& f = options.filters[k];
      w.filters[k].store(f.id | (static_cast<uint64_t>(f.mask) << 32), std::memory_order_relaxed);
    }
    w.filter_count.store(static_cast<uint32_t>(std::min<size_t>(n, kWaiterFilters)),
                         std::memory_order_release);
    return &w;
  }
  return nullptr;
}

// The shared file, mapped. The first node creates and initialises it; the others wait until it
// is ready. Owns the mapping.
class RingFile {
 public:
  RingFile(const std::string& bus, const std::string& path) {
    int fd = open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    const bool creator = fd >= 0;
    if (!creator && errno == EEXIST) fd = open(path.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) throw CanError(ErrnoText(bus, "open " + path, errno));
    try {
      if (creator) {
        if (fchmod(fd, 0666) < 0) {  // every user of the host may join, whatever the umask
          throw CanError(ErrnoText(bus, "fchmod " + path, errno));
        }
        if (ftruncate(fd, static_cast<off_t>(FileSize())) < 0) {
          throw CanError(ErrnoText(bus, "ftruncate " + path, errno));
        }
      } else {
        WaitForSize(bus, path, fd);
      }
      void* map = mmap(nullptr, FileSize(), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
      if (map == MAP_FAILED) throw CanError(ErrnoText(bus, "mmap " + path, errno));
      map_ = map;
    } catch (...) {
      close(fd);
      throw;
    }
    close(fd);
    if (creator) Initialise();
    WaitForMagic(bus, path);
  }
  ~RingFile() { munmap(map_, FileSize()); }
  RingFile(const RingFile&) = delete;
  RingFile& operator=(const RingFile&) = delete;

  Header& header() { return *static_cast<Header*>(map_); }
  Slot& slot(uint64_t seq) {
    return reinterpret_cast<Slot*>(static_cast<char*>(map_) +
                                   sizeof(Header))[seq % kUnixBusCapacity];
  }

 private:
  void Initialise() {
    Header& h = header();
    h.capacity.store(kUnixBusCapacity);
    h.claimed.store(0);
    h.commits.store(0);
    h.sleepers.store(0);
    h.next_node.store(1);
    for (uint64_t k = 0; k < kUnixBusCapacity; ++k) slot(k).seq.store(kWriting - 1);
    h.magic.store(kMagic, std::memory_order_release);
  }

  static void WaitForSize(const std::string& bus, const std::string& path, int fd) {
    struct stat st;
    for (int waited = 0;; ++waited) {
      if (fstat(fd, &st) < 0) throw CanError(ErrnoText(bus, "fstat " + path, errno));
      if (static_cast<size_t>(st.st_size) == FileSize()) return;
      if (waited >= kJoinWaitMs || static_cast<size_t>(st.st_size) > FileSize()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    throw CanError(bus + ": " + path + " is " + std::to_string(st.st_size) + " bytes, not the " +
                   std::to_string(FileSize()) +
                   " of this version's ring (left by another haul version? remove it)");
  }

  void WaitForMagic(const std::string& bus, const std::string& path) {
    for (int waited = 0; header().magic.load(std::memory_order_acquire) != kMagic; ++waited) {
      if (waited >= kJoinWaitMs) {
        throw CanError(bus + ": " + path + " was never initialised (its creator died? remove it)");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (header().capacity.load() != kUnixBusCapacity) {
      throw CanError(bus + ": " + path + " has a ring of " +
                     std::to_string(header().capacity.load()) + " frames, not " +
                     std::to_string(kUnixBusCapacity) + " (another haul version? remove it)");
    }
  }

  void* map_ = nullptr;
};

class UnixBus final : public FdCanBus {
 public:
  UnixBus(const std::string& name, const CanBusOptions& options)
      : FdCanBus("unixbus:" + name, "unixbus:" + name), options_(options) {
    if (name.find('/') != std::string::npos || name == "." || name == "..") {
      throw CanError(name_ + ": a bus name is one word without '/', got '" + name + "'");
    }
    const std::string folder = BusFolder(name);
    MakeFolders(name_, folder);
    ring_ = std::make_unique<RingFile>(name_, folder + "/ring");
    node_ = ring_->header().next_node.fetch_add(1);
    cursor_ = ring_->header().claimed.load(std::memory_order_acquire);  // frames from now on
    waiter_ = TakeWaiter(ring_->header(), node_, options_);
  }
  ~UnixBus() override {
    if (waiter_ != nullptr) waiter_->owner.store(0, std::memory_order_release);
  }

  SendResult Send(const CanFrame& frame) override {
    const struct can_frame raw = ToLinux(frame);
    Header& h = ring_->header();
    const uint64_t seq = h.claimed.fetch_add(1, std::memory_order_acq_rel);
    Slot& s = ring_->slot(seq);
    s.seq.store(kWriting, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    uint64_t data = 0;
    std::memcpy(&data, raw.data, sizeof(data));
    s.stamp_ns.store(static_cast<uint64_t>(MonotonicNowNs()), std::memory_order_relaxed);
    s.id_node.store(raw.can_id | (uint64_t{node_} << 32), std::memory_order_relaxed);
    s.len.store(raw.len, std::memory_order_relaxed);
    s.data.store(data, std::memory_order_relaxed);
    s.seq.store(seq, std::memory_order_release);
    h.commits.fetch_add(1, std::memory_order_release);
    if (h.sleepers.load(std::memory_order_acquire) > 0) FutexWakeAll(&h.commits);
    WakeWaiters(h, node_, raw);
    ++counters_.sent;
    return SendResult::kOk;
  }

  // Frames that do not pass the filters, and this node's own, are skipped here, as the kernel
  // would.
  using CanBus::Receive;
  ReceiveResult Receive(CanFrame* frame, int timeout_ms, ReceiveInfo* info) override {
    *info = ReceiveInfo{};
    const int64_t deadline = MonotonicNowNs() + int64_t{std::max(0, timeout_ms)} * 1000000;
    for (;;) {
      const uint32_t commits = ring_->header().commits.load(std::memory_order_acquire);
      const int64_t now = MonotonicNowNs();
      struct can_frame raw;
      uint64_t stamp = 0;
      if (Next(&raw, &stamp, now)) {
        const CanFrame f = FromLinux(raw);
        if (!Passes(f, options_)) continue;
        *frame = f;
        info->arrival_ns = static_cast<int64_t>(stamp);
        NoteIfCaughtUp();
        TellCaughtUp(info);
        ++counters_.received;
        return ReceiveResult::kFrame;
      }
      if (now >= deadline) {
        TellCaughtUp(info);
        return ReceiveResult::kTimeout;
      }
      Sleep(commits, deadline - now);
    }
  }

 private:
  // The next frame from another node at the cursor; false when there is none yet (at the end
  // of the ring: caught up at `now`, sampled before the look; or a slot still being written).
  bool Next(struct can_frame* raw, uint64_t* stamp, int64_t now) {
    for (;;) {
      const uint64_t claimed = ring_->header().claimed.load(std::memory_order_acquire);
      seen_claimed_ = claimed;
      if (cursor_ >= claimed) {
        caught_up_ns_ = now;
        return false;
      }
      if (claimed - cursor_ > kUnixBusCapacity) {  // lapped: the oldest frames are gone
        counters_.receive_overruns += claimed - kUnixBusCapacity - cursor_;
        cursor_ = claimed - kUnixBusCapacity;
      }
      uint32_t node = 0;
      const int read = ReadSlot(raw, stamp, &node);
      if (read < 0) {  // claimed but not committed yet: a sender is writing it
        if (!SkipIfStuck(now)) return false;
        continue;
      }
      stuck_since_ns_ = -1;
      ++cursor_;
      if (read > 0 && node != node_) return true;
    }
  }

  // 1: *raw holds the frame of sequence cursor_; 0: it was overwritten while read (lapped, it
  // counts as lost); -1: not committed yet.
  int ReadSlot(struct can_frame* raw, uint64_t* stamp, uint32_t* node) {
    Slot& s = ring_->slot(cursor_);
    const uint64_t before = s.seq.load(std::memory_order_acquire);
    if (before != cursor_) {
      if (before == kWriting || before < cursor_ || before == kWriting - 1) return -1;
      ++counters_.receive_overruns;
      return 0;
    }
    *stamp = s.stamp_ns.load(std::memory_order_relaxed);
    const uint64_t id_node = s.id_node.load(std::memory_order_relaxed);
    const uint64_t len = s.len.load(std::memory_order_relaxed);
    const uint64_t data = s.data.load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (s.seq.load(std::memory_order_relaxed) != cursor_) {
      ++counters_.receive_overruns;
      return 0;
    }
    std::memset(raw, 0, sizeof(*raw));
    raw->can_id = static_cast<canid_t>(id_node & 0xFFFFFFFFu);
    raw->len = static_cast<uint8_t>(len > 8 ? 8 : len);
    std::memcpy(raw->data, &data, sizeof(data));
    *node = static_cast<uint32_t>(id_node >> 32);
    return 1;
  }

  // A slot claimed and not committed for kStuckSlotNs belongs to a sender that died: skip it.
  bool SkipIfStuck(int64_t now) {
    if (stuck_since_ns_ < 0) stuck_since_ns_ = now;
    if (now - stuck_since_ns_ < kStuckSlotNs) return false;
    stuck_since_ns_ = -1;
    ++cursor_;
    ++counters_.receive_overruns;
    return true;
  }

  void NoteIfCaughtUp() {
    const int64_t now = MonotonicNowNs();
    if (cursor_ >= ring_->header().claimed.load(std::memory_order_acquire)) caught_up_ns_ = now;
  }
  void TellCaughtUp(ReceiveInfo* info) const {
    info->drained = caught_up_ns_ >= 0;
    info->drained_ns = caught_up_ns_;
  }

  // Until a sender commits a frame (with a waiter slot: a frame this reader's filters pass), or
  // `left_ns`, at most the stuck-slot wait, has passed.
  void Sleep(uint32_t commits_seen, int64_t left_ns) {
    Header& h = ring_->header();
    const int64_t wait_ns = std::min(left_ns, stuck_since_ns_ >= 0 ? kStuckSlotNs : left_ns);
    const int wait_ms = static_cast<int>(std::max<int64_t>(1, (wait_ns + 999999) / 1000000));
    // Blocked at a slot still being written (stuck_since_ns_ set), the reader waits for any
    // commit: that slot's frame may be one its filters drop, whose sender would not wake it,
    // and the wanted frames behind it would wait for the stuck-slot timeout.
    if (waiter_ != nullptr && stuck_since_ns_ < 0) {
      const uint32_t word = waiter_->word.load(std::memory_order_acquire);
      waiter_->sleeping.store(1, std::memory_order_release);
      std::atomic_thread_fence(std::memory_order_seq_cst);  // pairs with WakeWaiters'
      if (!CommittedAfterCursor()) FutexWait(&waiter_->word, word, wait_ms);
      waiter_->sleeping.store(0, std::memory_order_relaxed);
      return;
    }
    h.sleepers.fetch_add(1, std::memory_order_acq_rel);
    if (h.commits.load(std::memory_order_acquire) == commits_seen) {
      FutexWait(&h.commits, commits_seen, wait_ms);
    }
    h.sleepers.fetch_sub(1, std::memory_order_acq_rel);
  }

  // Whether a frame was committed since the reader last looked (Next): at the cursor, or claimed
  // after that look. Then it must look again rather than sleep: the sender may have checked
  // `sleeping` before it was set. A slot stuck at the cursor does not count twice, so a reader
  // behind a dead sender's slot sleeps rather than spins.
  bool CommittedAfterCursor() {
    if (ring_->slot(cursor_).seq.load(std::memory_order_acquire) == cursor_) return true;
    const uint64_t claimed = ring_->header().claimed.load(std::memory_order_acquire);
    const uint64_t from = std::max(seen_claimed_, cursor_ + 1);
    for (uint64_t seq = from; seq < claimed && seq < from + kUnixBusCapacity; ++seq) {
      if (ring_->slot(seq).seq.load(std::memory_order_acquire) == seq) return true;
    }
    return false;
  }

  CanBusOptions options_;
  std::unique_ptr<RingFile> ring_;
  Waiter* waiter_ = nullptr;  // in the file; nullptr: wait on the shared commits word
  uint64_t seen_claimed_ = 0;  // `claimed` at Next's last look
  uint32_t node_ = 0;
  uint64_t cursor_ = 0;  // the next sequence this node reads
  int64_t stuck_since_ns_ = -1;
  int64_t caught_up_ns_ = -1;  // ReceiveInfo::drained_ns
};

}  // namespace

std::unique_ptr<CanBus> OpenUnixBus(const std::string& name, const CanBusOptions& options) {
  return std::make_unique<UnixBus>(name, options);
}

}  // namespace haul::can::internal
