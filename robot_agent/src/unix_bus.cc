// The userspace virtual bus: one AF_UNIX datagram socket per node in a shared folder; a frame
// is sent to every other node's socket.
#include <dirent.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

#include "can_internal.h"
#include "transports.h"

namespace haul::can::internal {
namespace {

std::string BusFolder(const std::string& name) {
  const char* base = std::getenv("HAUL_UNIXBUS_DIR");
  return std::string(base != nullptr && base[0] != '\0' ? base : "/tmp/haul-unixbus") + "/" + name;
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

sockaddr_un Address(const std::string& path) {
  sockaddr_un addr;
  std::memset(&addr, 0, sizeof(addr));
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof(addr.sun_path) - 1);
  return addr;
}

class UnixBus final : public FdCanBus {
 public:
  UnixBus(const std::string& name, const CanBusOptions& options)
      : FdCanBus("unixbus:" + name, "unixbus:" + name),
        folder_(BusFolder(name)),
        options_(options) {
    if (name.find('/') != std::string::npos || name == "." || name == "..") {
      throw CanError(name_ + ": a bus name is one word without '/', got '" + name + "'");
    }
    MakeFolders(name_, folder_);
    static std::atomic<int> sequence{0};
    own_path_ =
        folder_ + "/" + std::to_string(getpid()) + "-" + std::to_string(sequence++) + ".sock";
    if (own_path_.size() >= sizeof(sockaddr_un::sun_path)) {
      throw CanError(name_ + ": socket path '" + own_path_ + "' is too long for AF_UNIX");
    }
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw CanError(ErrnoText(name_, "socket(AF_UNIX, SOCK_DGRAM)", errno));
    const sockaddr_un addr = Address(own_path_);
    unlink(own_path_.c_str());
    if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) < 0) {
      throw CanError(ErrnoText(name_, "bind " + own_path_, errno));
    }
    if (options.receive_buffer_bytes > 0) {
      setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes,
                 sizeof(options.receive_buffer_bytes));
    }
  }
  ~UnixBus() override { unlink(own_path_.c_str()); }

  SendResult Send(const CanFrame& frame) override {
    const struct can_frame raw = ToLinux(frame);
    std::lock_guard<std::mutex> lock(send_mutex_);
    RefreshPeers();
    bool failed = false;
    for (const std::string& peer : peers_) {
      const sockaddr_un addr = Address(peer);
      if (sendto(fd_, &raw, sizeof(raw), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&addr),
                 sizeof(addr)) == static_cast<ssize_t>(sizeof(raw))) {
        continue;
      }
      if (errno == EAGAIN || errno == ENOBUFS) {
        ++counters_.back_pressure;  // that node is not reading: it loses the frame
      } else if (errno == ECONNREFUSED || errno == ENOENT) {
        unlink(peer.c_str());  // a node that died without cleaning up
        folder_mtime_ns_ = -1;
      } else {
        failed = true;
        last_error_ = ErrnoText(name_, "sendto " + peer, errno);
      }
    }
    if (failed) {
      ++counters_.send_errors;
      return SendResult::kError;
    }
    ++counters_.sent;
    return SendResult::kOk;
  }

  // Frames that do not pass the filters are dropped here, as the kernel would.
  ReceiveResult Receive(CanFrame* frame, int timeout_ms) override {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      struct can_frame raw;
      const ReceiveResult r = ReceiveRecord(&raw, static_cast<int>(left.count()));
      if (r != ReceiveResult::kFrame) return r;
      const CanFrame f = FromLinux(raw);
      if (!Passes(f, options_)) continue;
      *frame = f;
      ++counters_.received;
      return r;
    }
  }

 private:
  // Rescans the folder when it changed (a node joined or left). Some filesystems (hostfs under
  // user-mode Linux) keep whole-second times, so a folder changed in the last two seconds is
  // rescanned every time: a second change within the same second would not show in its time.
  void RefreshPeers() {
    struct stat st;
    if (stat(folder_.c_str(), &st) < 0) return;
    const int64_t mtime_ns =
        static_cast<int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
    struct timespec now;
    clock_gettime(CLOCK_REALTIME, &now);
    const int64_t now_ns = static_cast<int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
    const bool recent = now_ns - mtime_ns < 2000000000;
    if (mtime_ns == folder_mtime_ns_ && !recent) return;
    folder_mtime_ns_ = mtime_ns;
    peers_.clear();
    DIR* dir = opendir(folder_.c_str());
    if (dir == nullptr) return;
    while (const dirent* entry = readdir(dir)) {
      const std::string file = entry->d_name;
      if (file.size() < 5 || file.compare(file.size() - 5, 5, ".sock") != 0) continue;
      const std::string path = folder_ + "/" + file;
      if (path != own_path_) peers_.push_back(path);
    }
    closedir(dir);
  }

  std::string folder_;
  CanBusOptions options_;
  std::string own_path_;
  std::mutex send_mutex_;
  std::vector<std::string> peers_;
  int64_t folder_mtime_ns_ = -1;
};

}  // namespace

std::unique_ptr<CanBus> OpenUnixBus(const std::string& name, const CanBusOptions& options) {
  return std::make_unique<UnixBus>(name, options);
}

}  // namespace haul::can::internal
