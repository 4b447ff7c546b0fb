#pragma once
// When a secure participant should start afresh because a DDS Security handshake never ended.
//
// Fast DDS 2.9.1 sometimes leaves the handshake of a pair of participants unfinished for good
// when they start together (one side keeps resending its request or its reply, the other
// ignores it; deploy/security/README.md). Such a remote participant has been discovered (Fast
// DDS reports discovery before authentication) but is neither authorized nor refused. A new
// participant (a new GUID) starts every handshake again. The watch follows discovery and
// authentication and says when a remote has been waiting too long (each remote's wait on its
// own: a slow start in which handshakes keep ending is not stuck). The side whose name sorts
// first starts afresh first; the other waits 1.5 s longer, so where both sides wait usually
// one restarts, and where only one side does (the other thinks the handshake ended) it does.
// After a restart the next wait is twice as long, up to max_wait_s, and after max_restarts in
// a row in which nobody was authorized it gives up, so a remote that never completes (a haul
// process without security on the same domain) costs a few restarts, not a storm. Only names
// with the prefix count (haul's processes, not other programs on the domain).
// Thread-safe: events come from Fast DDS's threads, Check from the participant's watch thread.

#include <cstdint>
#include <map>
#include <mutex>
#include <set>
#include <string>

namespace haul::dds::internal {

class HandshakeWatch {
 public:
  struct Options {
    double stuck_s = 4.0;      // a remote unauthorized this long is a stuck handshake
    std::string prefix;        // only names that start with this count
    double max_wait_s = 60.0;  // the wait doubles after each restart up to this
    double calm_s = 60.0;      // after this long without a stuck remote the wait is stuck_s again
    int max_restarts = 5;      // in a row with nobody authorized: then it gives up
  };
  explicit HandshakeWatch(const Options& options);

  // A remote participant discovered (alive true), or gone (false).
  void OnParticipant(const std::string& guid_prefix, const std::string& name, bool alive);
  // A remote participant's handshake ended: authorized, or refused (then it is not stuck; a
  // refused participant is refused again every few seconds while it is there).
  void OnAuthentication(const std::string& guid_prefix, bool authorized, int64_t now_ns);

  // True when this participant (named `own`) should start afresh now; `why` then names the
  // remotes it waits for.
  bool Check(const std::string& own, int64_t now_ns, std::string* why);
  // After starting afresh: forget every remote, and wait twice as long next time.
  void Restarted(int64_t now_ns);

 private:
  std::map<std::string, std::string> Pending(int64_t now_ns);

  const Options options_;
  std::mutex mutex_;
  std::map<std::string, std::string> known_;      // guid prefix -> name, as discovered
  std::set<std::string> authorized_;              // guid prefixes
  std::map<std::string, int64_t> refused_;        // guid prefix -> last refusal
  std::map<std::string, int64_t> pending_since_;  // guid prefix -> first found pending
  int64_t last_stuck_ns_ = -1;
  double wait_s_;
  int restarts_in_a_row_ = 0;  // since a remote was last authorized
};

}  // namespace haul::dds::internal
