#include "handshake_watch.h"

#include <algorithm>
#include <cstdio>
#include <iterator>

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

// The remotes discovered, neither authorized nor refused lately (guid prefix -> name); each
// one's wait is counted from the first Check that found it so, on its own: in a slow start
// that keeps making progress, no single handshake waits long, though some always do.
std::map<std::string, std::string> HandshakeWatch::Pending(int64_t now_ns) {
  std::map<std::string, std::string> pending;
  for (const auto& [prefix, name] : known_) {
    if (name.rfind(options_.prefix, 0) != 0 || authorized_.count(prefix) > 0) continue;
    const auto refused = refused_.find(prefix);
    if (refused != refused_.end() && now_ns - refused->second < kRefusedForgetNs) continue;
    pending[prefix] = name;
  }
  for (auto it = pending_since_.begin(); it != pending_since_.end();) {
    it = pending.count(it->first) > 0 ? std::next(it) : pending_since_.erase(it);
  }
  for (const auto& [prefix, name] : pending) pending_since_.emplace(prefix, now_ns);
  return pending;
}

bool HandshakeWatch::Check(const std::string& own, int64_t now_ns, std::string* why) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::map<std::string, std::string> pending = Pending(now_ns);
  if (pending.empty()) {
    if (last_stuck_ns_ >= 0 && now_ns - last_stuck_ns_ > Ns(options_.calm_s)) {
      wait_s_ = options_.stuck_s;
    }
    return false;
  }
  last_stuck_ns_ = now_ns;
  if (restarts_in_a_row_ >= options_.max_restarts) return false;  // given up
  std::multiset<std::string> stuck;
  int64_t longest_ns = 0;
  for (const auto& [prefix, name] : pending) {
    const int64_t waited_ns = now_ns - pending_since_.at(prefix);
    const bool first = own < name;  // of a pair, the side named first goes first
    if (waited_ns < Ns(first ? wait_s_ : wait_s_ + kSecondSideLagS)) continue;
    stuck.insert(name);
    longest_ns = std::max(longest_ns, waited_ns);
  }
  if (stuck.empty()) return false;
  std::string list;
  for (const std::string& name : stuck) list += (list.empty() ? "" : ", ") + name;
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f", static_cast<double>(longest_ns) * 1e-9);
  *why = "no handshake ended with " + std::to_string(stuck.size()) + " participant(s) (" + list +
         ") in " + text + " s";
  return true;
}

void HandshakeWatch::Restarted(int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  known_.clear();
  authorized_.clear();
  refused_.clear();
  pending_since_.clear();
  last_stuck_ns_ = now_ns;
  wait_s_ = std::min(2.0 * wait_s_, options_.max_wait_s);
  ++restarts_in_a_row_;
}

}  // namespace haul::dds::internal
