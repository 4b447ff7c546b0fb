#include "haul/mocap_bridge/frame_mapper.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace haul::mocap {
namespace {

TeamConfig Team() {
  return ParseTeamConfig(R"(
payload: {mocap_body: payload}
robots:
  - {id: 1, mocap_body: r1, formation: auto, can: {left_node_id: 1, right_node_id: 2}}
  - {id: 2, mocap_body: r2, formation: auto, can: {left_node_id: 3, right_node_id: 4}}
planner: {goal: [5, 3, 0]}
)",
                         "team.yaml");
}

SourceBody Body(int32_t id, const std::string& name, double x, double y, double z, bool valid) {
  SourceBody b;
  b.id = id;
  b.name = name;
  b.x = x;
  b.y = y;
  b.z = z;
  b.mean_error_m = 0.001;
  b.tracking_valid = valid;
  return b;
}

TEST(UpAxis, NamesRoundTripThroughOneTable) {
  for (UpAxis a : {UpAxis::kY, UpAxis::kZ}) {
    UpAxis back = a == UpAxis::kY ? UpAxis::kZ : UpAxis::kY;
    ASSERT_TRUE(FromString(ToString(a), &back));
    EXPECT_EQ(back, a);
  }
  UpAxis a = UpAxis::kY;
  EXPECT_FALSE(FromString("x", &a));
}

TEST(ToWorld, YUpGroundPlaneBecomesXYAndStaysRightHanded) {
  double x = 0, y = 0, z = 0;
  ToWorld(UpAxis::kY, 1.0, 2.0, 3.0, &x, &y, &z);
  EXPECT_EQ(x, 1.0);
  EXPECT_EQ(y, -3.0);
  EXPECT_EQ(z, 2.0);
  ToWorld(UpAxis::kZ, 1.0, 2.0, 3.0, &x, &y, &z);
  EXPECT_EQ(y, 2.0);
}

TEST(ToWorld, TurnAboutMotiveUpIsYawInWorld) {
  // Property: a body turned by theta about Motive's +Y has yaw theta in W, for any theta.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.1, 3.1);
  for (int i = 0; i < 100; ++i) {
    const double theta = angle(rng);
    const Quaternion q_M{0.0, std::sin(theta / 2), 0.0, std::cos(theta / 2)};
    EXPECT_NEAR(YawFromQuaternion(ToWorld(UpAxis::kY, q_M)), theta, 1e-12);
    const Quaternion q_Z{0.0, 0.0, std::sin(theta / 2), std::cos(theta / 2)};
    EXPECT_NEAR(YawFromQuaternion(ToWorld(UpAxis::kZ, q_Z)), theta, 1e-12);
  }
  // And the body's x axis, rotated by q in Motive then mapped, points at (cos, sin) in W.
  const double theta = 0.7;
  const double mx = std::cos(theta), mz = -std::sin(theta);  // R_y(theta) * (1, 0, 0)
  double x = 0, y = 0, z = 0;
  ToWorld(UpAxis::kY, mx, 0.0, mz, &x, &y, &z);
  EXPECT_NEAR(std::atan2(y, x), theta, 1e-12);
}

TEST(FrameMapper, PublishesEveryConfiguredBodyInConfigOrder) {
  std::vector<std::string> warnings;
  FrameMapper mapper(Team(), {UpAxis::kY, [&](const std::string& w) { warnings.push_back(w); }});
  SourceFrame f;
  f.frame_number = 12;
  f.capture_latency_ns = 3000000;
  f.bodies = {Body(7, "r2", 1, 0.2, -3, true), Body(5, "payload", 4, 0.5, -6, true)};
  msg::MocapFrame out;
  mapper.Map(f, 1000000000, &out);
  EXPECT_EQ(out.frame_number, 12u);
  EXPECT_EQ(out.received_time_ns, 1000000000);
  EXPECT_EQ(out.capture_time_ns, 997000000);
  ASSERT_EQ(out.bodies.size(), 3u);
  EXPECT_EQ(out.bodies[0].name, "payload");
  EXPECT_EQ(out.bodies[0].id, 5);
  EXPECT_TRUE(out.bodies[0].tracking_valid);
  EXPECT_DOUBLE_EQ(out.bodies[0].x_m, 4.0);
  EXPECT_DOUBLE_EQ(out.bodies[0].y_m, 6.0);
  EXPECT_DOUBLE_EQ(out.bodies[0].z_m, 0.5);
  EXPECT_DOUBLE_EQ(out.bodies[0].mean_marker_error_m, 0.001);
  EXPECT_EQ(out.bodies[1].name, "r1");  // configured but absent: invalid
  EXPECT_EQ(out.bodies[1].id, -1);
  EXPECT_FALSE(out.bodies[1].tracking_valid);
  EXPECT_EQ(out.bodies[2].name, "r2");
  EXPECT_DOUBLE_EQ(out.bodies[2].y_m, 3.0);
  EXPECT_TRUE(warnings.empty());
}

TEST(FrameMapper, NeverPublishesAStalePoseOfAnUntrackedBody) {
  FrameMapper mapper(Team(), {UpAxis::kY, nullptr});
  SourceFrame f;
  f.bodies = {Body(1, "payload", 9, 9, 9, false)};
  f.bodies[0].qy = 0.5;
  msg::MocapFrame out;
  mapper.Map(f, 0, &out);
  const msg::MocapRigidBody& b = out.bodies[0];
  EXPECT_FALSE(b.tracking_valid);
  EXPECT_EQ(b.id, 1);
  EXPECT_EQ(b.x_m, 0.0);
  EXPECT_EQ(b.y_m, 0.0);
  EXPECT_EQ(b.z_m, 0.0);
  EXPECT_EQ(b.qy, 0.0);
  EXPECT_EQ(b.qw, 1.0);
  EXPECT_EQ(mapper.invalid_bodies(), 3u);  // the untracked payload, r1 and r2 absent
}

TEST(FrameMapper, RejectsNonFinitePosesAndZeroQuaternions) {
  FrameMapper mapper(Team(), {UpAxis::kZ, nullptr});
  SourceFrame f;
  f.bodies = {Body(1, "payload", NAN, 0, 0, true), Body(2, "r1", 1, 1, 1, true)};
  f.bodies[1].qw = 0.0;
  msg::MocapFrame out;
  mapper.Map(f, 0, &out);
  EXPECT_FALSE(out.bodies[0].tracking_valid);
  EXPECT_EQ(out.bodies[0].x_m, 0.0);
  EXPECT_FALSE(out.bodies[1].tracking_valid);
}

TEST(FrameMapper, NormalisesTheQuaternion) {
  FrameMapper mapper(Team(), {UpAxis::kZ, nullptr});
  SourceFrame f;
  f.bodies = {Body(1, "payload", 0, 0, 0, true)};
  f.bodies[0].qz = 2.0;
  f.bodies[0].qw = 2.0;
  msg::MocapFrame out;
  mapper.Map(f, 0, &out);
  EXPECT_NEAR(out.bodies[0].qz, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(out.bodies[0].qw, std::sqrt(0.5), 1e-12);
}

TEST(FrameMapper, WarnsOnceAboutABodyTheConfigDoesNotName) {
  std::vector<std::string> warnings;
  FrameMapper mapper(Team(), {UpAxis::kY, [&](const std::string& w) { warnings.push_back(w); }});
  SourceFrame f;
  f.bodies = {Body(9, "chair", 0, 0, 0, true), Body(4, "", 0, 0, 0, true)};
  msg::MocapFrame out;
  for (int i = 0; i < 100; ++i) mapper.Map(f, 0, &out);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0],
            "rigid body 'chair' (id 9) is not in the team config (payload.mocap_body, "
            "robots[].mocap_body); ignoring it");
  EXPECT_EQ(warnings[1],
            "rigid body id 4 has no name (no MODELDEF for it yet); ignoring it until it is named");
  EXPECT_EQ(mapper.ignored_bodies(), 200u);
  EXPECT_EQ(out.bodies.size(), 3u);
}

}  // namespace
}  // namespace haul::mocap
