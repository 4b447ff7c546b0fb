// haul-dds-rematch: how long long-lived DDS participants take to hear a restarted one.
//
//   haul-dds-rematch --profiles FILE [--participant-profile NAME] [--domain ID] [--peers N]
//                    [--restarts R] [--victim K] [--restart-delay-s S] [--max-s S]
//                    [--limit-s S]
//   haul-dds-rematch --peer NAME --incarnation K --profiles FILE ...   (started by the above)
//
// The driver starts N peer processes. Every peer is a writer and a reader on four topics, one
// per QoS profile of haul's traffic (robot_command, robot_status, mocap_frame, plan_status, at
// 50, 50, 120 and 50 Hz), so each plays a planner, an agent or a bridge as far as discovery and
// matching go. Once every peer hears every other on every topic, the driver R times SIGKILLs
// peer K (as a crash), waits --restart-delay-s (systemd's RestartSec=1) and starts it again as a
// new incarnation. It times, from the new process's start, when its participant is up, (a) when
// every other peer has heard the new incarnation on all four topics and (b) when the new one has
// heard every other peer. A restart passes when both (a) and (b) come within --max-s (1 s) of
// the participant being up: re-matching is discovery's work, while how long a process takes to
// start is the host's (both are printed). After --limit-s (10 s) it is a miss.
//
// Peers write one line per event on stdout, tab-separated (the driver reads them as data):
//   ready - <peer> <incarnation> <monotonic ns>    (its participant and endpoints exist)
//   heard <kind> <from-peer> <incarnation> <monotonic ns>
// Output of the driver: one line per restart, then a table; exit 0 when every restart passed,
// 1 otherwise, 2 on bad arguments.

#include <signal.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "haul/common/bounds.h"
#include "haul/common/clock.h"
#include "haul/common/flags.h"
#include "haul/common/process.h"
#include "haul/common/stats.h"
#include "haul/idl/topics.h"
#include "lib/children.h"

namespace {

struct Kind {
  const char* name;  // the QoS profile's stem: <name>_writer, <name>_reader
  double rate_hz;
};
constexpr std::array<Kind, 4> kKinds = {{{"robot_command", 50.0},
                                         {"robot_status", 50.0},
                                         {"mocap_frame", 120.0},
                                         {"plan_status", 50.0}}};

struct Args {
  std::string peer;  // empty: the driver
  int incarnation = 0;
  std::string profiles;
  std::string participant_profile = "haul_participant";
  int domain_id = 0;
  int peers = 8;
  int restarts = 20;
  int victim = 0;
  double restart_delay_s = 1.0;
  double max_s = 1.0;
  double limit_s = 10.0;
};

constexpr haul::Bound kIncarnation{0, 1000000, ""};
constexpr haul::Bound kPeers{2, 32, "peers"};
constexpr haul::Bound kRestarts{1, 1000, "restarts"};
constexpr haul::Bound kVictim{0, 31, ""};
constexpr haul::Bound kMaxS{0.01, 60, "s"};
constexpr haul::Bound kLimitS{0.1, 600, "s"};

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags("haul-dds-rematch",
                    "--profiles FILE [--participant-profile NAME] [--domain ID] [--peers N]\n"
                    "                        [--restarts R] [--victim K] [--restart-delay-s S]\n"
                    "                        [--max-s S] [--limit-s S]\n"
                    "       haul-dds-rematch --peer NAME --incarnation K --profiles FILE ...   "
                    "(started by the above)");
  flags.Text("--profiles", "FILE", &a->profiles, "Fast DDS XML profiles file")
      .Require()
      .Text("--participant-profile", "NAME", &a->participant_profile,
            "participant profile of the profiles file (default haul_participant)")
      .Integer("--domain", "ID", &a->domain_id, haul::bounds::kDomainId, "DDS domain (default 0)")
      .Integer("--peers", "N", &a->peers, kPeers, "peer processes (default 8)")
      .Integer("--restarts", "R", &a->restarts, kRestarts, "restarts of the victim (default 20)")
      .Integer("--victim", "K", &a->victim, kVictim,
               "the peer SIGKILLed and restarted, below --peers (default 0)")
      .Number("--restart-delay-s", "S", &a->restart_delay_s, haul::bounds::kShortTimeS,
              "from the kill to the restart (default 1: systemd's RestartSec=1)")
      .Number("--max-s", "S", &a->max_s, kMaxS,
              "pass: re-matched within S of the participant being up (default 1)")
      .Number("--limit-s", "S", &a->limit_s, kLimitS,
              "miss: not re-matched after S, at least --max-s (default 10)")
      .Text("--peer", "NAME", &a->peer, "run as the peer NAME (the driver starts them)")
      .Integer("--incarnation", "K", &a->incarnation, kIncarnation,
               "the peer's incarnation: its restarts so far (default 0)")
      .Footer("exit: 0 every restart re-matched in time, 1 otherwise, 2 bad arguments\n");
  return flags;
}

// What the table cannot check alone: flags against each other.
void CheckArgs(const Args& a) {
  if (a.victim >= a.peers) throw haul::UsageError("--victim must be below --peers");
  if (a.limit_s < a.max_s) throw haul::UsageError("--limit-s must be at least --max-s");
}

// ---- peer -------------------------------------------------------------------------------------

// Writes `me` on each kind's topic at the kind's rate until SIGTERM.
void WriteUntilStopped(
    const std::vector<std::unique_ptr<haul::msg::Publisher<haul::msg::PlanStatus>>>& writers,
    const std::string& me, const haul::StopSignal& stop) {
  const haul::MonotonicClock mono;
  haul::msg::PlanStatus sample;
  sample.detail = me;
  std::array<int64_t, kKinds.size()> next{};
  while (!stop.Requested()) {
    const int64_t now = mono.NowNs();
    for (size_t k = 0; k < kKinds.size(); ++k) {
      if (now < next[k]) continue;
      writers[k]->Publish(sample);
      next[k] = now + static_cast<int64_t>(1e9 / kKinds[k].rate_hz);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// Writes "NAME INCARNATION" on every topic at its rate and reports the first sample of every
// (kind, sender, incarnation) it hears. Runs until SIGTERM or SIGKILL.
int RunPeer(const Args& args, const haul::StopSignal& stop) {
  haul::dds::ParticipantOptions options;
  options.domain_id = static_cast<uint32_t>(args.domain_id);
  options.profiles_file = args.profiles;
  options.participant_profile = args.participant_profile;
  options.name = "rematch-" + args.peer;
  haul::dds::Participant participant(options);
  haul::MonotonicClock mono;
  const std::string me = args.peer + " " + std::to_string(args.incarnation);
  std::mutex mutex;
  std::set<std::string> heard;
  using Pub = haul::msg::Publisher<haul::msg::PlanStatus>;
  using Sub = haul::msg::Subscriber<haul::msg::PlanStatus>;
  std::vector<std::unique_ptr<Pub>> writers;
  std::vector<std::unique_ptr<Sub>> readers;
  for (const Kind& kind : kKinds) {
    const std::string topic = std::string("haul_rematch/") + kind.name;
    const std::string stem = kind.name;
    writers.push_back(
        std::make_unique<Pub>(participant, haul::msg::TopicOptions(topic, stem + "_writer")));
    readers.push_back(std::make_unique<Sub>(
        participant,
        [&, stem](const haul::msg::PlanStatus& s) {
          if (s.detail == me) return;
          std::lock_guard<std::mutex> lock(mutex);
          if (!heard.insert(stem + " " + s.detail).second) return;
          std::istringstream words(s.detail);
          std::string from, incarnation;
          words >> from >> incarnation;
          std::printf("heard\t%s\t%s\t%s\t%lld\n", stem.c_str(), from.c_str(), incarnation.c_str(),
                      static_cast<long long>(mono.NowNs()));
          std::fflush(stdout);
        },
        haul::msg::TopicOptions(topic, stem + "_reader")));
  }
  std::printf("ready\t-\t%s\t%d\t%lld\n", args.peer.c_str(), args.incarnation,
              static_cast<long long>(mono.NowNs()));
  std::fflush(stdout);
  WriteUntilStopped(writers, me, stop);
  return 0;
}

// ---- driver -----------------------------------------------------------------------------------

using haul::testing::Child;
using haul::testing::StopChild;

// Starts `self --peer peer-<index> --incarnation K ...`.
Child StartPeer(const std::string& self, const Args& args, int index, int incarnation) {
  return haul::testing::StartChild(
      {self, "--peer", "peer-" + std::to_string(index), "--incarnation",
       std::to_string(incarnation), "--profiles", args.profiles, "--participant-profile",
       args.participant_profile, "--domain", std::to_string(args.domain_id)});
}

struct Heard {
  int listener;  // peer index that heard
  std::string kind, from;
  int incarnation;
  int64_t mono_ns;
};

// Reads whatever the peers wrote within `timeout_ms`; appends their events.
void Drain(std::vector<Child>* peers, int timeout_ms, std::vector<Heard>* out) {
  haul::testing::ReadLines(peers, timeout_ms, [out](size_t i, const std::string& text) {
    std::istringstream line(text);
    std::string tag;
    Heard h{static_cast<int>(i), "", "", 0, 0};
    long long ns = 0;
    if (line >> tag >> h.kind >> h.from >> h.incarnation >> ns &&
        (tag == "heard" || tag == "ready")) {
      h.mono_ns = ns;
      if (tag == "ready") h.kind = "ready";
      out->push_back(h);
    }
  });
}

// The latest time by which every (listener, sender) pair asked for was heard on every kind,
// or -1 while one is missing. `pairs` holds (listener index, sender name, sender incarnation).
struct Pair {
  int listener;
  std::string from;
  int incarnation;
};
int64_t AllHeardAt(const std::vector<Heard>& heard, const std::vector<Pair>& pairs) {
  int64_t latest = 0;
  for (const Pair& p : pairs) {
    for (const Kind& kind : kKinds) {
      int64_t at = -1;
      for (const Heard& h : heard) {
        if (h.listener == p.listener && h.from == p.from && h.incarnation == p.incarnation &&
            h.kind == kind.name) {
          at = h.mono_ns;
          break;
        }
      }
      if (at < 0) return -1;
      latest = std::max(latest, at);
    }
  }
  return latest;
}

// Who has not heard whom yet, for the report of a miss.
std::string Missing(const std::vector<Heard>& heard, const std::vector<Pair>& pairs) {
  std::string out;
  for (const Pair& p : pairs) {
    for (const Kind& kind : kKinds) {
      const bool got = std::any_of(heard.begin(), heard.end(), [&](const Heard& h) {
        return h.listener == p.listener && h.from == p.from && h.incarnation == p.incarnation &&
               h.kind == kind.name;
      });
      if (!got) {
        out += (out.empty() ? "" : ", ") + std::string("peer-") + std::to_string(p.listener) +
               " <- " + p.from + " " + kind.name;
      }
    }
  }
  return out;
}

// Waits until every pair is heard or `limit_s` has passed; seconds since `start_ns`, or -1.
double WaitHeard(std::vector<Child>* peers, std::vector<Heard>* heard,
                 const std::vector<Pair>& pairs, int64_t start_ns, double limit_s,
                 const haul::StopSignal& stop) {
  haul::MonotonicClock mono;
  const int64_t deadline = start_ns + static_cast<int64_t>(limit_s * 1e9);
  while (!stop.Requested() && mono.NowNs() < deadline) {
    Drain(peers, 20, heard);
    const int64_t at = AllHeardAt(*heard, pairs);
    if (at >= 0) return static_cast<double>(at - start_ns) * 1e-9;
  }
  return -1.0;
}

struct RestartResult {
  double ready_s;         // the new process has its participant and endpoints
  double peers_heard_s;   // every other peer heard the new incarnation (max over peers)
  double victim_heard_s;  // the new incarnation heard every other peer
};

// Seconds from `start_ns` until peer `index` said it was ready as `incarnation`, or -1.
double ReadyAfter(const std::vector<Heard>& heard, int index, int incarnation, int64_t start_ns) {
  for (const Heard& h : heard) {
    if (h.kind == "ready" && h.listener == index && h.incarnation == incarnation) {
      return static_cast<double>(h.mono_ns - start_ns) * 1e-9;
    }
  }
  return -1.0;
}

// The pairs a restart of `victim` as `incarnation` must re-establish, in both directions.
void RestartPairs(const Args& args, int incarnation, std::vector<Pair>* to_others,
                  std::vector<Pair>* to_victim) {
  const std::string victim = "peer-" + std::to_string(args.victim);
  for (int i = 0; i < args.peers; ++i) {
    if (i == args.victim) continue;
    to_others->push_back({i, victim, incarnation});
    to_victim->push_back({args.victim, "peer-" + std::to_string(i), 0});
  }
}

RestartResult RestartVictim(const std::string& self, const Args& args, int incarnation,
                            std::vector<Child>* peers, std::vector<Heard>* heard,
                            const haul::StopSignal& stop) {
  haul::MonotonicClock mono;
  StopChild(&(*peers)[args.victim], SIGKILL);
  std::this_thread::sleep_for(std::chrono::duration<double>(args.restart_delay_s));
  // Events of the dead incarnation's listener no longer count for the new one.
  heard->erase(std::remove_if(heard->begin(), heard->end(),
                              [&](const Heard& h) { return h.listener == args.victim; }),
               heard->end());
  const int64_t start = mono.NowNs();
  (*peers)[args.victim] = StartPeer(self, args, args.victim, incarnation);
  std::vector<Pair> to_others, to_victim;
  RestartPairs(args, incarnation, &to_others, &to_victim);
  const double others = WaitHeard(peers, heard, to_others, start, args.limit_s, stop);
  const double victim = WaitHeard(peers, heard, to_victim, start, args.limit_s, stop);
  if (others < 0) std::printf("  not heard: %s\n", Missing(*heard, to_others).c_str());
  if (victim < 0) std::printf("  not heard: %s\n", Missing(*heard, to_victim).c_str());
  return {ReadyAfter(*heard, args.victim, incarnation, start), others, victim};
}

std::string Cell(double s) {
  if (s < 0) return "miss";
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", s);
  return text;
}

// Re-matched: every other heard the restarted participant and it heard them, within `max_s` of
// its participant being up (how long the process took to get there is the host's, not DDS's;
// it is reported beside).
bool Rematched(const RestartResult& r, double max_s) {
  return r.ready_s >= 0 && r.peers_heard_s >= 0 && r.victim_heard_s >= 0 &&
         std::max(r.peers_heard_s, r.victim_heard_s) - r.ready_s <= max_s;
}

std::vector<double> Rematch(const std::vector<RestartResult>& results, double limit_s) {
  std::vector<double> out;
  for (const RestartResult& r : results) {
    const bool all = r.ready_s >= 0 && r.peers_heard_s >= 0 && r.victim_heard_s >= 0;
    out.push_back(all ? std::max(r.peers_heard_s, r.victim_heard_s) - r.ready_s : limit_s);
  }
  return out;
}

void PrintRow(const char* what, const std::vector<double>& v) {
  std::printf("%-34s %8.3f %8.3f %8.3f\n", what, haul::Quantile(v, 0.5), haul::Quantile(v, 0.9),
              haul::Quantile(v, 1.0));
}

// Prints the summary table; true when every restart passed.
bool Summarize(const Args& args, const std::vector<RestartResult>& results) {
  std::vector<double> ready, others, victim;
  int passed = 0;
  for (const RestartResult& r : results) {
    ready.push_back(r.ready_s < 0 ? args.limit_s : r.ready_s);
    others.push_back(r.peers_heard_s < 0 ? args.limit_s : r.peers_heard_s);
    victim.push_back(r.victim_heard_s < 0 ? args.limit_s : r.victim_heard_s);
    passed += Rematched(r, args.max_s);
  }
  std::printf("\n%-34s %8s %8s %8s\n", "after the restart (s)", "median", "p90", "max");
  PrintRow("participant up (from process start)", ready);
  PrintRow("others hear it (from start)", others);
  PrintRow("it hears others (from start)", victim);
  PrintRow("re-matched (from participant up)", Rematch(results, args.limit_s));
  std::printf(
      "profile %s, %d peers, victim peer-%d: %d of %zu restarts re-matched within %.3f s "
      "of the participant's start\n",
      args.participant_profile.c_str(), args.peers, args.victim, passed, results.size(),
      args.max_s);
  return passed == static_cast<int>(results.size());
}

int RunDriver(const std::string& self, const Args& args, const haul::StopSignal& stop) {
  haul::MonotonicClock mono;
  std::vector<Child> peers;
  std::vector<Heard> heard;
  const int64_t start = mono.NowNs();
  for (int i = 0; i < args.peers; ++i) peers.push_back(StartPeer(self, args, i, 0));
  std::vector<Pair> all;
  for (int i = 0; i < args.peers; ++i) {
    for (int j = 0; j < args.peers; ++j) {
      if (i != j) all.push_back({i, "peer-" + std::to_string(j), 0});
    }
  }
  const double first = WaitHeard(&peers, &heard, all, start, args.limit_s * 3, stop);
  std::printf("initial discovery: every peer heard every other in %s s\n", Cell(first).c_str());
  std::vector<RestartResult> results;
  for (int k = 1; first >= 0 && k <= args.restarts && !stop.Requested(); ++k) {
    results.push_back(RestartVictim(self, args, k, &peers, &heard, stop));
    const RestartResult& r = results.back();
    std::printf(
        "restart %2d: peer-%d up in %s s; others heard it in %s s, it heard them in %s s (from "
        "process start)\n",
        k, args.victim, Cell(r.ready_s).c_str(), Cell(r.peers_heard_s).c_str(),
        Cell(r.victim_heard_s).c_str());
    std::fflush(stdout);
  }
  for (Child& c : peers) StopChild(&c, SIGTERM);
  if (first < 0) {
    std::printf("FAILED: initial discovery incomplete: %s\n", Missing(heard, all).c_str());
    return 1;
  }
  return Summarize(args, results) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv, [&](const haul::StopSignal& stop) -> haul::Outcome {
    CheckArgs(args);
    if (!args.peer.empty()) return RunPeer(args, stop);
    return RunDriver(haul::testing::SelfPath(argv[0]), args, stop);
  });
}
