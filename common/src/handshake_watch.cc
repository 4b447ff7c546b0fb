#include "handshake_watch.h"

#include <algorithm>
#include <cstdio>

namespace haul::dds::internal {
namespace {

constexpr int64_t kRefusedForgetNs = 5000000000;
// When both sides of a pair wait, the one named first restarts this much earlier; when only
// one side waits (the other thinks the handshake ended), it restarts only this much later.
constexpr double kSecondSideLagS = 1.5;

int64_t Ns(double s) { return static_cast<int64_t>(s * 1e9); }

}  // namespace

HandshakeWatch::HandshakeWatch(const Options& options)
    : options_(options), wait_s_(options.stuck_s) {}

void HandshakeWatch::OnParticipant(const std::string& guid_prefix, const std::string& name,
                                   bool alive) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (alive) {
    known_[guid_prefix] = name;
  } else {
    known_.erase(guid_prefix);
    authorized_.erase(guid_prefix);
    refused_.erase(guid_prefix);
  }
}

void HandshakeWatch::OnAuthentication(const std::string& guid_prefix, bool authorized,
                                      int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (authorized) {
    authorized_.insert(guid_prefix);
    restarts_in_a_row_ = 0;
  } else {
    refused_[guid_prefix] = now_ns;
  }
}

// The names of the remotes discovered, neither authorized nor refused lately.
std::multiset<std::string> HandshakeWatch::Pending(int64_t now_ns) {
  std::multiset<std::string> pending;
  for (const auto& [prefix, name] : known_) {
    if (name.rfind(options_.prefix, 0) != 0 || authorized_.count(prefix) > 0) continue;
    const auto refused = refused_.find(prefix);
    if (refused != refused_.end() && now_ns - refused->second < kRefusedForgetNs) continue;
    pending.insert(name);
  }
  return pending;
}

bool HandshakeWatch::Check(const std::string& own, int64_t now_ns, std::string* why) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::multiset<std::string> pending = Pending(now_ns);
  if (pending.empty()) {
    stuck_since_ns_ = -1;
    if (last_stuck_ns_ >= 0 && now_ns - last_stuck_ns_ > Ns(options_.calm_s)) {
      wait_s_ = options_.stuck_s;
    }
    return false;
  }
  last_stuck_ns_ = now_ns;
  if (restarts_in_a_row_ >= options_.max_restarts) return false;  // given up
  if (stuck_since_ns_ < 0) stuck_since_ns_ = now_ns;
  const bool first = own < *pending.begin();  // the side named first goes first
  const double wait_s = first ? wait_s_ : wait_s_ + kSecondSideLagS;
  if (now_ns - stuck_since_ns_ < Ns(wait_s)) return false;
  std::string list;
  for (const std::string& name : pending) list += (list.empty() ? "" : ", ") + name;
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f", static_cast<double>(now_ns - stuck_since_ns_) * 1e-9);
  *why = "no handshake ended with " + std::to_string(pending.size()) + " participant(s) (" + list +
         ") in " + text + " s";
  return true;
}

void HandshakeWatch::Restarted(int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  known_.clear();
  authorized_.clear();
  refused_.clear();
  stuck_since_ns_ = -1;
  last_stuck_ns_ = now_ns;
  wait_s_ = std::min(2.0 * wait_s_, options_.max_wait_s);
  ++restarts_in_a_row_;
}

}  // namespace haul::dds::internal
