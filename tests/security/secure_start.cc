// haul-secure-start: does a secure team start complete, every time?
//
//   haul-secure-start --config TEAM [--starts N (50)] [--limit-s S (10)] [--monitors M (2)]
//                     [--pause-s S (0.5)]
//   haul-secure-start --peer ROLE --config TEAM     (started by the above)
//
// TEAM is a team file with dds.security on. Each start launches, at once, one process per
// participant of that team: haul-planner's, every robot's haul-agent, haul-mocap-bridge's and
// M monitors (haul-launch and haul-drill's observer), each with its role's identity and the
// endpoints of its real process (the planner writes every robot's command and the plan
// status and reads every status and the mocap; agent ID reads its command and writes its
// status; the bridge writes mocap; a monitor reads the statuses, the mocap and the plan
// status, as its permissions allow). A start is complete when every
// participant has authenticated every other (Fast DDS's onParticipantAuthentication) and has
// heard every topic it reads; it fails when that takes more than --limit-s. Then all are
// killed and the next start begins.
//
// A participant whose handshakes are stuck starts afresh (haul/common/dds.h, SecurityOptions);
// the start is complete when the new one is authenticated by all and has heard its topics.
//
// Peers write one tab-separated line per event on stdout, read by the driver as data:
//   me <guid prefix>     auth <guid prefix> <1|0> <mono ns>     heard <topic> <mono ns>
// The driver prints one line per start and a table; exit 0 when every start completed in time,
// 1 otherwise, 2 on bad arguments.

#include <signal.h>

#include <algorithm>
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
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/topics.h"
#include "lib/children.h"

namespace {

namespace msg = haul::msg;
using haul::testing::Child;

struct Args {
  std::string peer;  // empty: the driver
  std::string config;
  int starts = 50;
  double limit_s = 10.0;
  int monitors = 2;
  double pause_s = 0.5;
  double stagger_s = 0.0;  // between one participant's start and the next one's
};

constexpr haul::Bound kStarts{1, 10000, "starts"};
constexpr haul::Bound kLimitS{0.5, 600, "s"};
constexpr haul::Bound kMonitors{0, 8, "monitors"};
constexpr haul::Bound kStaggerS{0, 10, "s"};

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags(
      "haul-secure-start",
      "--config TEAM [--starts N] [--limit-s S] [--monitors M] [--pause-s S]\n"
      "                         [--stagger-s S]\n"
      "       haul-secure-start --peer ROLE --config TEAM     (started by the above)");
  flags.Text("--config", "TEAM", &a->config, "team file with dds.security on")
      .Require()
      .Integer("--starts", "N", &a->starts, kStarts, "team starts, one after another (default 50)")
      .Number("--limit-s", "S", &a->limit_s, kLimitS,
              "a start not complete after S fails (default 10)")
      .Integer("--monitors", "M", &a->monitors, kMonitors,
               "monitor participants (haul-launch, haul-drill's observer; default 2)")
      .Number("--pause-s", "S", &a->pause_s, haul::bounds::kShortTimeS,
              "between one start's end and the next (default 0.5)")
      .Number("--stagger-s", "S", &a->stagger_s, kStaggerS,
              "between one participant's start and the next one's (default 0: all at once)")
      .Text("--peer", "ROLE", &a->peer, "run as the participant ROLE (the driver starts them)")
      .Footer("exit: 0 every start complete in time, 1 otherwise, 2 bad arguments or team file\n");
  return flags;
}

haul::TeamConfig LoadTeam(const std::string& file) {
  haul::TeamConfig team = haul::LoadTeamConfig(file);
  if (!team.dds.security.enabled) {
    throw haul::ConfigError(file + ": dds.security.enabled is not true");
  }
  return team;
}

// ---- the topics each role reads -------------------------------------------------------------

std::vector<std::string> TopicsRead(const std::string& role, const haul::TeamConfig& team) {
  std::vector<std::string> topics;
  const bool monitor = role.rfind("monitor", 0) == 0;
  for (const haul::RobotConfig& r : team.robots) {
    if (role == "planner" || monitor) topics.push_back(msg::RobotStatusTopic(r.id));
    if (role == haul::dds::AgentRole(r.id)) topics.push_back(msg::RobotCommandTopic(r.id));
  }
  if (role == "planner" || monitor) topics.push_back(msg::kMocapFrameTopic);
  if (monitor) topics.push_back(msg::kPlanStatusTopic);
  return topics;
}

// ---- peer -------------------------------------------------------------------------------------

// One participant with the endpoints of its role's process; writes at 20 Hz.
class Peer {
 public:
  Peer(const std::string& role, const haul::TeamConfig& team, const haul::StopSignal& stop)
      : role_(role), team_(team), stop_(stop) {}

  int Run() {
    haul::dds::ParticipantOptions o =
        haul::ParticipantOptionsFor(team_, SecurityRole(), "haul-secure-start " + role_);
    o.events.on_authentication = [this](const std::string& prefix, bool ok,
                                        const std::string& local) {
      Say("auth\t" + prefix + "\t" + (ok ? "1" : "0") + "\t" + Now() + "\t" + local);
    };
    participant_ = std::make_unique<haul::dds::Participant>(o);
    std::string me = participant_->GuidPrefix();
    Say("me\t" + me);
    Open(*participant_);
    while (!stop_.Requested()) {
      if (participant_->GuidPrefix() != me) {  // started afresh: a new participant
        me = participant_->GuidPrefix();
        std::lock_guard<std::mutex> lock(mutex_);
        heard_.clear();
        Say("me\t" + me);
      }
      WriteAll();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return 0;
  }

 private:
  std::string SecurityRole() const {
    return role_.rfind("monitor", 0) == 0 ? haul::dds::kMonitorRole : role_;
  }

  void Open(haul::dds::Participant& p) {
    for (const haul::RobotConfig& r : team_.robots) {
      if (role_ == "planner") {
        commands_.push_back(
            std::make_unique<msg::Publisher<msg::RobotCommand>>(p, msg::RobotCommandTopic(r.id)));
      }
      if (role_ == haul::dds::AgentRole(r.id)) {
        agent_id_ = r.id;
        statuses_.push_back(
            std::make_unique<msg::Publisher<msg::RobotStatus>>(p, msg::RobotStatusTopic(r.id)));
      }
    }
    if (role_ == "planner") plan_ = std::make_unique<msg::Publisher<msg::PlanStatus>>(p);
    if (role_ == "bridge") mocap_ = std::make_unique<msg::Publisher<msg::MocapFrame>>(p);
    for (const std::string& topic : TopicsRead(role_, team_)) Read(p, topic);
  }

  void Read(haul::dds::Participant& p, const std::string& topic) {
    auto heard = [this, topic] {
      std::lock_guard<std::mutex> lock(mutex_);
      if (heard_.insert(topic).second) Say("heard\t" + topic + "\t" + Now());
    };
    if (topic == msg::kMocapFrameTopic) {
      mocap_in_.push_back(std::make_unique<msg::Subscriber<msg::MocapFrame>>(
          p, [heard](const msg::MocapFrame&) { heard(); }));
    } else if (topic == msg::kPlanStatusTopic) {
      plan_in_.push_back(std::make_unique<msg::Subscriber<msg::PlanStatus>>(
          p, [heard](const msg::PlanStatus&) { heard(); }));
    } else if (topic.find("/command") != std::string::npos) {
      commands_in_.push_back(std::make_unique<msg::Subscriber<msg::RobotCommand>>(
          p, [heard](const msg::RobotCommand&) { heard(); }, msg::TopicOptions(topic)));
    } else {
      statuses_in_.push_back(std::make_unique<msg::Subscriber<msg::RobotStatus>>(
          p, [heard](const msg::RobotStatus&) { heard(); }, msg::TopicOptions(topic)));
    }
  }

  void WriteAll() {
    const int64_t now = wall_.NowNs();
    for (size_t i = 0; i < commands_.size(); ++i) {
      msg::RobotCommand c;
      c.robot_id = team_.robots[i].id;
      c.sequence_number = ++sequence_;
      c.created_at_ns = now;
      c.expires_ns = now + 200000000;
      c.mode = msg::RobotMode::kStop;
      commands_[i]->Publish(c);
    }
    for (auto& s : statuses_) {
      msg::RobotStatus status;
      status.robot_id = agent_id_;
      status.created_at_ns = now;
      s->Publish(status);
    }
    if (plan_) plan_->Publish(msg::PlanStatus{});
    if (mocap_) {
      msg::MocapFrame f;
      f.frame_number = ++sequence_;
      f.capture_time_ns = f.received_time_ns = now;
      mocap_->Publish(f);
    }
  }

  std::string Now() const { return std::to_string(mono_.NowNs()); }
  static void Say(const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }

  const std::string role_;
  const haul::TeamConfig& team_;
  const haul::StopSignal& stop_;
  uint32_t agent_id_ = 0;  // the robot of role agent-ID
  haul::WallClock wall_;
  haul::MonotonicClock mono_;
  uint64_t sequence_ = 0;
  std::mutex mutex_;
  std::set<std::string> heard_;
  std::unique_ptr<haul::dds::Participant> participant_;  // outlives the endpoints below
  std::vector<std::unique_ptr<msg::Publisher<msg::RobotCommand>>> commands_;
  std::vector<std::unique_ptr<msg::Publisher<msg::RobotStatus>>> statuses_;
  std::unique_ptr<msg::Publisher<msg::PlanStatus>> plan_;
  std::unique_ptr<msg::Publisher<msg::MocapFrame>> mocap_;
  std::vector<std::unique_ptr<msg::Subscriber<msg::MocapFrame>>> mocap_in_;
  std::vector<std::unique_ptr<msg::Subscriber<msg::PlanStatus>>> plan_in_;
  std::vector<std::unique_ptr<msg::Subscriber<msg::RobotCommand>>> commands_in_;
  std::vector<std::unique_ptr<msg::Subscriber<msg::RobotStatus>>> statuses_in_;
};

// ---- driver -----------------------------------------------------------------------------------

std::vector<std::string> Roles(const haul::TeamConfig& team, int monitors) {
  std::vector<std::string> roles = {"planner", "bridge"};
  for (const haul::RobotConfig& r : team.robots) roles.push_back(haul::dds::AgentRole(r.id));
  for (int k = 1; k <= monitors; ++k) roles.push_back("monitor-" + std::to_string(k));
  return roles;
}

// What one start's peers said, and what is still missing.
class StartState {
 public:
  StartState(const std::vector<std::string>& roles, const haul::TeamConfig& team)
      : roles_(roles),
        prefix_(roles.size()),
        authorized_(roles.size()),
        refused_(roles.size()),
        heard_(roles.size()) {
    for (const std::string& role : roles) expected_.push_back(TopicsRead(role, team));
  }

  void OnLine(size_t peer, const std::string& text) {
    std::istringstream line(text);
    std::string tag, a, b, local;
    long long ns = 0;
    line >> tag >> a;
    // At start, and again when its participant starts afresh (a new prefix): what the old one
    // heard no longer counts. The first events may come before the first "me": a handshake is
    // kept by the pair of prefixes it joined, topics heard are said again after a "me".
    if (tag == "me" && !prefix_[peer].empty() && prefix_[peer] != a) heard_[peer].clear();
    if (tag == "me") prefix_[peer] = a;
    if (tag == "auth" && line >> b >> ns >> local) {
      (b == "1" ? authorized_ : refused_)[peer][Pair(local, a)] = ns;
    }
    if (tag == "heard" && line >> ns) heard_[peer][a] = ns;
  }

  // The time (mono ns) by which everything was there, or -1 while something is missing.
  int64_t CompleteAt() const {
    int64_t latest = 0;
    for (size_t i = 0; i < roles_.size(); ++i) {
      for (size_t j = 0; j < roles_.size(); ++j) {
        if (i == j) continue;
        const auto it = authorized_[i].find(Pair(prefix_[i], prefix_[j]));
        if (prefix_[j].empty() || it == authorized_[i].end()) return -1;
        latest = std::max<int64_t>(latest, it->second);
      }
      for (const std::string& topic : expected_[i]) {
        const auto it = heard_[i].find(topic);
        if (it == heard_[i].end()) return -1;
        latest = std::max<int64_t>(latest, it->second);
      }
    }
    return latest;
  }

  // "agent-1 <-> planner unauthenticated; monitor-1 never heard haul/mocap_frame; ..."
  std::string Missing() const {
    std::string out;
    auto add = [&out](const std::string& s) { out += (out.empty() ? "" : "; ") + s; };
    for (size_t i = 0; i < roles_.size(); ++i) {
      for (size_t j = i + 1; j < roles_.size(); ++j) {
        const bool ij = authorized_[i].count(Pair(prefix_[i], prefix_[j])) > 0;
        const bool ji = authorized_[j].count(Pair(prefix_[j], prefix_[i])) > 0;
        if (!ij || !ji) {
          add(roles_[i] + " <-> " + roles_[j] + " unauthenticated" +
              (ij || ji ? std::string(" on one side (") + (ij ? roles_[j] : roles_[i]) +
                              " has not authorized " + (ij ? roles_[i] : roles_[j]) + ")"
                        : "") +
              (refused_[i].count(Pair(prefix_[i], prefix_[j])) > 0
                   ? ", " + roles_[i] + " refused it"
                   : "") +
              (refused_[j].count(Pair(prefix_[j], prefix_[i])) > 0
                   ? ", " + roles_[j] + " refused it"
                   : ""));
        }
      }
      for (const std::string& topic : expected_[i]) {
        if (heard_[i].count(topic) == 0) add(roles_[i] + " never heard " + topic);
      }
    }
    return out;
  }

 private:
  std::vector<std::string> roles_;
  std::vector<std::vector<std::string>> expected_;
  std::vector<std::string> prefix_;
  // The handshake between one's own prefix and the other's: Pair(own, other).
  static std::string Pair(const std::string& own, const std::string& other) {
    return own + "\t" + other;
  }
  std::vector<std::map<std::string, int64_t>> authorized_;  // by Pair(own, other)
  std::vector<std::map<std::string, int64_t>> refused_;     // by Pair(own, other)
  std::vector<std::map<std::string, int64_t>> heard_;       // by topic
};

// One start: every peer at once; seconds until complete, or -1 after the limit.
double RunStart(const std::string& self, const Args& args, const haul::TeamConfig& team,
                const haul::StopSignal& stop, std::string* missing) {
  const std::vector<std::string> roles = Roles(team, args.monitors);
  haul::MonotonicClock mono;
  const int64_t start = mono.NowNs();
  std::vector<Child> peers;
  for (const std::string& role : roles) {
    if (!peers.empty()) std::this_thread::sleep_for(std::chrono::duration<double>(args.stagger_s));
    peers.push_back(haul::testing::StartChild({self, "--peer", role, "--config", args.config}));
  }
  StartState state(roles, team);
  const int64_t deadline = start + static_cast<int64_t>(args.limit_s * 1e9);
  int64_t done = -1;
  while (done < 0 && !stop.Requested() && mono.NowNs() < deadline) {
    haul::testing::ReadLines(
        &peers, 20, [&state](size_t i, const std::string& line) { state.OnLine(i, line); });
    done = state.CompleteAt();
  }
  if (done < 0) *missing = state.Missing();
  for (Child& c : peers) haul::testing::StopChild(&c, SIGKILL);
  return done < 0 ? -1.0 : static_cast<double>(done - start) * 1e-9;
}

int RunDriver(const std::string& self, const Args& args, const haul::StopSignal& stop) {
  const haul::TeamConfig team = LoadTeam(args.config);
  const size_t participants = Roles(team, args.monitors).size();
  std::vector<double> times;
  int complete = 0;
  for (int k = 1; k <= args.starts && !stop.Requested(); ++k) {
    std::string missing;
    const double s = RunStart(self, args, team, stop, &missing);
    complete += s >= 0;
    times.push_back(s >= 0 ? s : args.limit_s);
    if (s >= 0) {
      std::printf("start %2d: complete in %.3f s\n", k, s);
    } else {
      std::printf("start %2d: INCOMPLETE after %.1f s: %s\n", k, args.limit_s, missing.c_str());
    }
    std::fflush(stdout);
    std::this_thread::sleep_for(std::chrono::duration<double>(args.pause_s));
  }
  std::printf("\n%-34s %8s %8s %8s\n", "secure start (s)", "median", "p90", "max");
  std::printf("%-34s %8.3f %8.3f %8.3f\n", "every pair authenticated and heard",
              haul::Quantile(times, 0.5), haul::Quantile(times, 0.9), haul::Quantile(times, 1.0));
  std::printf("%zu participants (%zu pairs): %d of %zu starts complete within %.1f s\n",
              participants, participants * (participants - 1) / 2, complete, times.size(),
              args.limit_s);
  return complete == static_cast<int>(times.size()) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv, [&](const haul::StopSignal& stop) -> haul::Outcome {
    if (args.peer.empty()) return RunDriver(haul::testing::SelfPath(argv[0]), args, stop);
    const haul::TeamConfig team = LoadTeam(args.config);
    return Peer(args.peer, team, stop).Run();
  });
}
