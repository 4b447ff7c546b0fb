#include "plant_mocap.h"

#include <cmath>

#include "haul/sim/plant.h"

namespace haul::sim {

mocap::RigidBodyPose ToMotive(MocapUpAxis up, const Pose2& X_W, double height_m) {
  mocap::RigidBodyPose b;
  const float s = static_cast<float>(std::sin(0.5 * X_W.yaw_rad));
  b.qw = static_cast<float>(std::cos(0.5 * X_W.yaw_rad));
  b.x = static_cast<float>(X_W.x_m);
  if (up == MocapUpAxis::kY) {  // the inverse of the bridge's W = (x, -z, y)
    b.y = static_cast<float>(height_m);
    b.z = static_cast<float>(-X_W.y_m);
    b.qy = s;
  } else {
    b.y = static_cast<float>(X_W.y_m);
    b.z = static_cast<float>(height_m);
    b.qz = s;
  }
  b.params = 0x01;  // tracked
  return b;
}

MocapStream::MocapStream(const PlantMocapOptions& options, size_t bodies, uint64_t seed)
    : options_(options),
      bodies_(bodies),
      latency_ns_(static_cast<int64_t>(std::llround(options.latency_s * 1e9))),
      rng_(seed) {}

int64_t MocapStream::CaptureNs(int64_t k) const {
  return static_cast<int64_t>(std::llround(static_cast<double>(k) * 1e9 / options_.rate_hz));
}

void MocapStream::Capture(int64_t t_ns, const std::vector<Pose2>& poses_W,
                          const std::vector<std::pair<int64_t, int64_t>>& dropouts) {
  // Capture k is at k / rate_hz exactly (no drift from a rounded period).
  for (int64_t capture_ns = CaptureNs(frame_number_); capture_ns <= t_ns;
       capture_ns = CaptureNs(frame_number_)) {
    ++frame_number_;
    bool dropout = false;
    for (const auto& [start, end] : dropouts) dropout |= capture_ns >= start && capture_ns < end;
    const bool lost = dropout || (options_.dropout_probability > 0.0 &&
                                  uniform_(rng_) < options_.dropout_probability);
    if (lost) {
      ++dropped_;
      continue;
    }
    ++captured_;
    queue_.push_back(Frame(capture_ns, poses_W));
  }
}

mocap::FrameOfData MocapStream::Frame(int64_t capture_ns, const std::vector<Pose2>& poses_W) {
  mocap::FrameOfData f;
  f.frame_number = frame_number_;
  f.timestamp_s = static_cast<double>(capture_ns) * 1e-9;
  // Camera ticks at the server's 1 GHz clock: the bridge reads the latency from them.
  f.camera_mid_exposure_ticks = static_cast<uint64_t>(capture_ns);
  f.camera_data_received_ticks = static_cast<uint64_t>(capture_ns);
  f.transmit_ticks = static_cast<uint64_t>(capture_ns + latency_ns_);
  for (size_t i = 0; i < bodies_ && i < poses_W.size(); ++i) {
    Pose2 X = poses_W[i];
    X.x_m += options_.position_noise_m * normal_(rng_);
    X.y_m += options_.position_noise_m * normal_(rng_);
    X.yaw_rad += options_.yaw_noise_rad * normal_(rng_);
    const double height = i == 0 ? options_.payload_height_m : options_.robot_height_m;
    mocap::RigidBodyPose body = ToMotive(options_.up_axis, X, height);
    body.id = static_cast<int32_t>(i + 1);
    body.mean_error_m = static_cast<float>(options_.position_noise_m);
    f.rigid_bodies.push_back(body);
  }
  return f;
}

void MocapStream::PopDue(int64_t t_ns, std::vector<mocap::FrameOfData>* out) {
  while (!queue_.empty() && static_cast<int64_t>(queue_.front().transmit_ticks) <= t_ns) {
    out->push_back(std::move(queue_.front()));
    queue_.pop_front();
  }
}

}  // namespace haul::sim
