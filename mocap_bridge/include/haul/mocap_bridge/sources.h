#pragma once
// Where the bridge's frames come from, named on the command line:
//   natnet:multicast        Motive's multicast data stream (group and ports from team.yaml)
//   natnet:unicast[:HOST]   unicast from Motive at HOST (default mocap.server_address): the
//                           bridge sends CONNECT and keep-alives to HOST's command port and
//                           listens on mocap.local_address:mocap.data_port
//   pcap:FILE               a packet capture (pcap or pcapng): the UDP payloads to the data
//                           port (and the server's replies from its command port) are NatNet
//   csv:FILE                poses in CSV, header
//                           frame_number,timestamp_s,id,name,x,y,z,qx,qy,qz,qw,error,valid
//                           one row per body, consecutive rows of one frame_number are a frame
// Replays run at the recorded speed times `replay_speed` (0: as fast as possible).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "haul/common/team_config.h"
#include "haul/mocap_bridge/natnet.h"
#include "haul/mocap_bridge/source_frame.h"

namespace haul::mocap {

struct SourceSpec {
  enum class Kind { kNatNetMulticast, kNatNetUnicast, kPcap, kCsv };
  Kind kind = Kind::kNatNetMulticast;
  std::string argument;  // unicast: host (empty: from the config); pcap/csv: the file
};

// Throws std::invalid_argument naming the text: "--source: expected natnet:multicast,
// natnet:unicast[:HOST], pcap:FILE or csv:FILE, got 'udp:1511'".
SourceSpec ParseSourceSpec(const std::string& text);
std::string ToString(const SourceSpec& spec);

// "auto" -> unknown version; "4.1" -> 4.1.0.0. Throws std::invalid_argument naming the text.
NatNetVersion ParseNatNetVersion(const std::string& text);

struct SourceOptions {
  MocapSettings mocap;
  double replay_speed = 1.0;
  // Polled while waiting; true ends the wait (Next returns kStopped).
  std::function<bool()> stop_requested;
  std::function<void(const std::string&)> log;  // one line per event worth telling
};

class FrameSource {
 public:
  enum class Status { kFrame, kTimeout, kEnd, kStopped };
  virtual ~FrameSource() = default;

  // Waits up to `timeout_s` for the next frame. kFrame: frame() holds it until the next call.
  virtual Status Next(double timeout_s) = 0;
  virtual const SourceFrame& frame() const = 0;
  // std::chrono::steady_clock (as haul::MonotonicClock), ns, just after the frame's packet was
  // received (or its replay time came).
  virtual int64_t received_mono_ns() const = 0;
  // Counts for the end-of-run report: "frames 120, dropped 2 (truncated 1, count_overrun 1)".
  virtual std::string Stats() const = 0;
};

// Throws std::runtime_error naming what failed: a socket that cannot be bound, a file that
// cannot be read, a CSV row that does not parse (file:line: field: value).
std::unique_ptr<FrameSource> MakeSource(const SourceSpec& spec, const SourceOptions& options);

}  // namespace haul::mocap
