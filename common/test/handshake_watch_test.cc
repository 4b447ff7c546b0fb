// When a secure participant starts afresh: only for a remote that is discovered, neither
// authorized nor refused, for long enough; first the side named first; with a growing wait and
// a limit.
#include "handshake_watch.h"

#include <gtest/gtest.h>

namespace haul::dds::internal {
namespace {

constexpr int64_t kS = 1000000000;

HandshakeWatch::Options Options() {
  HandshakeWatch::Options o;
  o.stuck_s = 4.0;
  o.prefix = "haul-";
  return o;
}

// Calls Check every 0.25 s from `from_s` to `to_s`; the first time (s) it says restart, or -1.
double FirstRestart(HandshakeWatch* w, const std::string& own, double from_s, double to_s,
                    std::string* why) {
  for (double t = from_s; t <= to_s + 1e-9; t += 0.25) {
    if (w->Check(own, static_cast<int64_t>(t * kS), why)) return t;
  }
  return -1.0;
}

TEST(HandshakeWatch, AuthorizedOrRefusedRemotesAreNotStuck) {
  HandshakeWatch w(Options());
  w.OnParticipant("p1", "haul-agent-1", true);
  w.OnParticipant("p2", "haul-attacker", true);
  w.OnAuthentication("p1", true, 0);
  std::string why;
  for (double t = 0; t < 30; t += 1) {
    w.OnAuthentication("p2", false, static_cast<int64_t>(t * kS));  // refused, again and again
    EXPECT_FALSE(w.Check("haul-planner x", static_cast<int64_t>(t * kS), &why)) << t;
  }
}

TEST(HandshakeWatch, ARemoteNeitherAuthorizedNorRefusedIsStuckAfterTheWait) {
  HandshakeWatch w(Options());
  w.OnParticipant("p1", "haul-agent-1", true);
  w.OnParticipant("p2", "haul-agent-2", true);
  w.OnAuthentication("p1", true, 0);
  std::string why;
  // "haul-agent-0" sorts before "haul-agent-2": it goes first, at 4 s.
  EXPECT_DOUBLE_EQ(FirstRestart(&w, "haul-agent-0", 0.0, 10.0, &why), 4.0);
  EXPECT_EQ(why, "no handshake ended with 1 participant(s) (haul-agent-2) in 4.0 s");
}

TEST(HandshakeWatch, ASlowStartWhoseHandshakesKeepEndingIsNotStuck) {
  // Eight participants on a loaded host: someone is always waiting, but nobody for 4 s.
  HandshakeWatch w(Options());
  std::string why;
  for (int k = 0; k < 8; ++k) {
    const std::string prefix = "p" + std::to_string(k);
    w.OnParticipant(prefix, "haul-agent-" + std::to_string(k + 1), true);
    EXPECT_LT(FirstRestart(&w, "haul-agent-0", 1.5 * k, 1.5 * k + 1.25, &why), 0.0) << k;
    if (k > 0) w.OnAuthentication("p" + std::to_string(k - 1), true, (1.5 * k + 1.5) * kS);
  }
  // p7, found at 10.5 s, is the last one waiting: stuck once it alone waited 4 s.
  EXPECT_LT(FirstRestart(&w, "haul-agent-0", 12.0, 14.25, &why), 0.0);
  EXPECT_DOUBLE_EQ(FirstRestart(&w, "haul-agent-0", 14.5, 20.0, &why), 14.5);
  EXPECT_EQ(why, "no handshake ended with 1 participant(s) (haul-agent-8) in 4.0 s");
}

TEST(HandshakeWatch, TheSideNamedSecondWaitsLongerSoThatTheFirstGoesFirst) {
  HandshakeWatch w(Options());
  w.OnParticipant("p1", "haul-agent-1", true);
  std::string why;
  EXPECT_DOUBLE_EQ(FirstRestart(&w, "haul-planner x", 0.0, 10.0, &why), 5.5);
}

TEST(HandshakeWatch, OnlyNamesWithThePrefixCount) {
  HandshakeWatch w(Options());
  w.OnParticipant("p1", "ros2cli_daemon", true);  // another program on the domain
  std::string why;
  EXPECT_LT(FirstRestart(&w, "haul-planner x", 0.0, 30.0, &why), 0.0);
}

TEST(HandshakeWatch, AnAuthorizationOrADepartureInTimeEndsTheWait) {
  HandshakeWatch w(Options());
  w.OnParticipant("p1", "haul-agent-1", true);
  w.OnParticipant("p2", "haul-agent-2", true);
  std::string why;
  EXPECT_LT(FirstRestart(&w, "haul-agent-0", 0.0, 3.0, &why), 0.0);
  w.OnAuthentication("p1", true, 3 * kS);
  w.OnParticipant("p2", "haul-agent-2", false);  // gone: its lease expired
  EXPECT_LT(FirstRestart(&w, "haul-agent-0", 3.0, 30.0, &why), 0.0);
}

TEST(HandshakeWatch, EachRestartDoublesTheWaitAndFiveInARowWithNoneAuthorizedIsTheEnd) {
  HandshakeWatch w(Options());
  std::string why;
  double t = 0.0;
  double expected_wait = 4.0;
  for (int restart = 0; restart < 5; ++restart) {
    w.OnParticipant("p1", "haul-agent-1", true);  // seen again by the new participant
    const double at = FirstRestart(&w, "haul-agent-0", t, t + 200.0, &why);
    ASSERT_GE(at, 0.0) << "restart " << restart;
    EXPECT_DOUBLE_EQ(at - t, expected_wait) << "restart " << restart;
    w.Restarted(static_cast<int64_t>(at * kS));
    t = at;
    expected_wait = std::min(2 * expected_wait, 60.0);
  }
  w.OnParticipant("p1", "haul-agent-1", true);
  EXPECT_LT(FirstRestart(&w, "haul-agent-0", t, t + 300.0, &why), 0.0) << "gave up";
}

TEST(HandshakeWatch, AnAuthorizationResetsTheCountAndACalmMinuteTheWait) {
  HandshakeWatch w(Options());
  std::string why;
  w.OnParticipant("p1", "haul-agent-1", true);
  ASSERT_DOUBLE_EQ(FirstRestart(&w, "haul-agent-0", 0.0, 10.0, &why), 4.0);
  w.Restarted(4 * kS);
  w.OnParticipant("p1", "haul-agent-1", true);
  w.OnAuthentication("p1", true, 5 * kS);  // the new participant made it
  EXPECT_LT(FirstRestart(&w, "haul-agent-0", 5.0, 70.0, &why), 0.0);
  w.OnParticipant("p2", "haul-agent-2", true);  // a minute later another one hangs
  EXPECT_DOUBLE_EQ(FirstRestart(&w, "haul-agent-0", 70.0, 100.0, &why) - 70.0, 4.0);
}

}  // namespace
}  // namespace haul::dds::internal
