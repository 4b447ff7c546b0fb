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
#include <vector>
#include <utility>

#include "haul/common/team_config.h"
#include "haul/mocap_bridge/source_frame.h"
#include "haul/natnet/natnet.h"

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

struct SourceOptions {
  MocapSettings mocap;
  double replay_speed = 1.0;
  // Polled while waiting; true ends the wait (Next returns kStopped).
  std::function<bool()> stop_requested;
  std::function<void(const std::string&)> log;  // one line per event worth telling
};

// What a source did, as data (the bridge's end-of-run report prints it with Describe). A
// count a source does not keep stays 0.
struct SourceCounters {
  uint64_t frames = 0;   // frames decoded (NatNet) or read (CSV)
  uint64_t dropped = 0;  // NatNet packets refused by the decoder, all reasons
  // (reason, count) for each decoder refusal that happened: "truncated", "count_overrun", ...
  std::vector<std::pair<std::string, uint64_t>> dropped_by_reason;
  uint64_t superseded = 0;          // live: older frames queued behind a newer one, not published
  uint64_t other_ports = 0;         // capture: UDP datagrams on other ports
  uint64_t skipped_packets = 0;     // capture: packets that are not UDP/IPv4
  uint64_t ip_fragments = 0;        // capture: IP fragments reassembled
  uint64_t recorded_frames = 0;     // CSV: frames in the file
};

// "frames 2, dropped 1 (truncated 1)", then the counts the kind of source keeps.
std::string Describe(const SourceCounters& c, const std::string& kind);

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
  virtual SourceCounters counters() const = 0;
  // "natnet", "pcap" or "csv": which counts Describe prints.
  virtual const char* kind() const = 0;
  // The counts for the end-of-run report: "frames 120, dropped 2 (truncated 1, count_overrun 1)".
  std::string Stats() const { return Describe(counters(), kind()); }
};

// Throws std::runtime_error naming what failed: a socket that cannot be bound, a file that
// cannot be read, a CSV row that does not parse (file:line: field: value).
std::unique_ptr<FrameSource> MakeSource(const SourceSpec& spec, const SourceOptions& options);

}  // namespace haul::mocap
