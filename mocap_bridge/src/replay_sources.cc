// Replays: a packet capture through the same NatNet session as the live stream, and a CSV of
// poses. Both are paced by their recorded time stamps.

#include <climits>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "haul/common/bounds.h"
#include "haul/mocap_bridge/pcap_udp.h"
#include "sources_internal.h"

namespace haul::mocap {
namespace {

class PcapSource final : public FrameSource {
 public:
  PcapSource(const std::string& file, const SourceOptions& o)
      : reader_(file),
        options_(o),
        session_(ParseNatNetVersion(o.mocap.natnet_version)),
        pacer_(o.replay_speed, o.stop_requested) {}

  Status Next(double /*timeout_s*/) override {
    UdpDatagram d;
    while (reader_.Next(&d)) {
      if (!IsNatNet(d)) continue;
      if (!pacer_.WaitFor(d.time_ns)) return Status::kStopped;
      received_ns_ = MonoNowNs();
      const NatNetSession::Event e = session_.Accept(d.payload.data(), d.payload.size());
      if (e == NatNetSession::Event::kFrame) return Status::kFrame;
      if (e == NatNetSession::Event::kDropped && session_.dropped_total() <= 10 && options_.log) {
        options_.log("dropped a packet: " + session_.last_error().message);
      }
    }
    // A capture that cannot be read to its end is a failure, not an end.
    if (!reader_.error().empty()) throw std::runtime_error("capture: " + reader_.error());
    return Status::kEnd;
  }

  const SourceFrame& frame() const override { return session_.frame(); }
  int64_t received_mono_ns() const override { return received_ns_; }
  SourceCounters counters() const override {
    SourceCounters c = SessionCounters(session_);
    c.other_ports = other_ports_;
    c.skipped_packets = reader_.skipped();
    c.ip_fragments = reader_.fragments();
    return c;
  }
  const char* kind() const override { return "pcap"; }

 private:
  // Frames go to the data port; the server answers requests from its command port.
  bool IsNatNet(const UdpDatagram& d) {
    const bool natnet = d.dst_port == options_.mocap.data_port ||
                        d.src_port == options_.mocap.command_port ||
                        d.src_port == options_.mocap.data_port;
    if (!natnet) ++other_ports_;
    return natnet;
  }

  PcapUdpReader reader_;
  SourceOptions options_;
  NatNetSession session_;
  ReplayPacer pacer_;
  int64_t received_ns_ = 0;
  uint64_t other_ports_ = 0;
};

constexpr const char* kCsvHeader = "frame_number,timestamp_s,id,name,x,y,z,qx,qy,qz,qw,error,valid";

class CsvRow {
 public:
  CsvRow(const std::string& where, const std::string& line) : where_(where) {
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells_.push_back(cell);
    if (!line.empty() && line.back() == ',') cells_.push_back("");
    if (cells_.size() != 13) {
      throw std::runtime_error(where_ + ": expected 13 comma-separated fields, got " +
                               std::to_string(cells_.size()));
    }
  }
  double Number(size_t i, const char* field) const {
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(cells_[i], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != cells_[i].size() || !std::isfinite(v)) {
      throw std::runtime_error(where_ + ": " + field + ": expected a finite number, got '" +
                               cells_[i] + "'");
    }
    return v;
  }
  int64_t Integer(size_t i, const char* field, double lo, double hi) const {
    const double v = Number(i, field);
    if (v != std::floor(v) || v < lo || v > hi) {
      throw std::runtime_error(where_ + ": " + field + ": expected an integer in " +
                               std::to_string(static_cast<int64_t>(lo)) + ".." +
                               std::to_string(static_cast<int64_t>(hi)) + ", got '" + cells_[i] +
                               "'");
    }
    return static_cast<int64_t>(v);
  }
  bool Bool(size_t i, const char* field) const {
    if (cells_[i] == "true" || cells_[i] == "1") return true;
    if (cells_[i] == "false" || cells_[i] == "0") return false;
    throw std::runtime_error(where_ + ": " + field + ": expected true or false, got '" + cells_[i] +
                             "'");
  }
  const std::string& Text(size_t i) const { return cells_[i]; }

 private:
  std::string where_;
  std::vector<std::string> cells_;
};

SourceBody ParseBody(const CsvRow& row) {
  SourceBody b;
  b.id = static_cast<int32_t>(row.Integer(2, "id", INT32_MIN, INT32_MAX));
  b.name = row.Text(3);
  b.x = row.Number(4, "x");
  b.y = row.Number(5, "y");
  b.z = row.Number(6, "z");
  b.qx = row.Number(7, "qx");
  b.qy = row.Number(8, "qy");
  b.qz = row.Number(9, "qz");
  b.qw = row.Number(10, "qw");
  b.mean_error_m = row.Number(11, "error");
  b.tracking_valid = row.Bool(12, "valid");
  return b;
}

std::vector<SourceFrame> ReadCsv(const std::string& file) {
  std::ifstream in(file);
  if (!in)
    throw std::runtime_error(file + ": cannot open file (does it exist and is it readable?)");
  std::string line;
  if (!std::getline(in, line) || line != kCsvHeader) {
    throw std::runtime_error(file + ":1: expected the header '" + std::string(kCsvHeader) +
                             "', got '" + line + "'");
  }
  std::vector<SourceFrame> frames;
  for (int n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const CsvRow row(file + ":" + std::to_string(n), line);
    const int64_t number = row.Integer(0, "frame_number", 0, 9e15);
    if (frames.empty() || frames.back().frame_number != static_cast<uint64_t>(number)) {
      frames.emplace_back();
      frames.back().frame_number = static_cast<uint64_t>(number);
      frames.back().timestamp_s = row.Number(1, "timestamp_s");
      const std::string bad = BoundError(frames.back().timestamp_s, bounds::kRecordedTimeS);
      if (!bad.empty())
        throw std::runtime_error(file + ":" + std::to_string(n) + ": timestamp_s: " + bad);
    }
    frames.back().bodies.push_back(ParseBody(row));
  }
  return frames;
}

class CsvSource final : public FrameSource {
 public:
  CsvSource(const std::string& file, const SourceOptions& o)
      : frames_(ReadCsv(file)), pacer_(o.replay_speed, o.stop_requested) {}

  Status Next(double /*timeout_s*/) override {
    if (next_ >= frames_.size()) return Status::kEnd;
    const SourceFrame& f = frames_[next_];
    if (!pacer_.WaitFor(static_cast<int64_t>(f.timestamp_s * 1e9))) return Status::kStopped;
    received_ns_ = MonoNowNs();
    current_ = next_++;
    return Status::kFrame;
  }
  const SourceFrame& frame() const override { return frames_[current_]; }
  int64_t received_mono_ns() const override { return received_ns_; }
  SourceCounters counters() const override {
    SourceCounters c;
    c.frames = next_;
    c.recorded_frames = frames_.size();
    return c;
  }
  const char* kind() const override { return "csv"; }

 private:
  std::vector<SourceFrame> frames_;
  ReplayPacer pacer_;
  size_t next_ = 0;
  size_t current_ = 0;
  int64_t received_ns_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> MakePcapSource(const std::string& file, const SourceOptions& o) {
  return std::make_unique<PcapSource>(file, o);
}

std::unique_ptr<FrameSource> MakeCsvSource(const std::string& file, const SourceOptions& o) {
  return std::make_unique<CsvSource>(file, o);
}

}  // namespace haul::mocap
