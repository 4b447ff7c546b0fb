#include "haul/mocap_bridge/sources.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "haul/common/bounds.h"
#include "haul/common/clock.h"
#include "haul/natnet/udp_socket.h"
#include "sources_internal.h"

namespace haul::mocap {

SourceSpec ParseSourceSpec(const std::string& text) {
  SourceSpec s;
  const auto starts = [&](const std::string& p) {
    return text.size() > p.size() && text.compare(0, p.size(), p) == 0;
  };
  if (text == "natnet:multicast") {
    s.kind = SourceSpec::Kind::kNatNetMulticast;
  } else if (text == "natnet:unicast" || starts("natnet:unicast:")) {
    s.kind = SourceSpec::Kind::kNatNetUnicast;
    if (text.size() > 15) s.argument = text.substr(15);
    uint32_t address = 0;
    if (!s.argument.empty() && !ParseIpv4(s.argument, &address)) {
      throw std::invalid_argument(
          "--source: natnet:unicast:HOST: expected an IPv4 address "
          "(a.b.c.d), got '" +
          s.argument + "'");
    }
  } else if (starts("pcap:")) {
    s.kind = SourceSpec::Kind::kPcap;
    s.argument = text.substr(5);
  } else if (starts("csv:")) {
    s.kind = SourceSpec::Kind::kCsv;
    s.argument = text.substr(4);
  } else {
    throw std::invalid_argument(
        "--source: expected natnet:multicast, natnet:unicast[:HOST], pcap:FILE or csv:FILE, got "
        "'" +
        text + "'");
  }
  return s;
}

std::string ToString(const SourceSpec& s) {
  switch (s.kind) {
    case SourceSpec::Kind::kNatNetMulticast:
      return "natnet:multicast";
    case SourceSpec::Kind::kNatNetUnicast:
      return s.argument.empty() ? "natnet:unicast" : "natnet:unicast:" + s.argument;
    case SourceSpec::Kind::kPcap:
      return "pcap:" + s.argument;
    case SourceSpec::Kind::kCsv:
      return "csv:" + s.argument;
  }
  return "invalid";
}

std::unique_ptr<FrameSource> MakeSource(const SourceSpec& spec, const SourceOptions& options) {
  switch (spec.kind) {
    case SourceSpec::Kind::kNatNetMulticast:
    case SourceSpec::Kind::kNatNetUnicast:
      return MakeNatNetSource(spec, options);
    case SourceSpec::Kind::kPcap:
      return MakePcapSource(spec.argument, options);
    case SourceSpec::Kind::kCsv:
      return MakeCsvSource(spec.argument, options);
  }
  throw std::invalid_argument("source: unknown kind");
}

SourceCounters SessionCounters(const NatNetSession& session) {
  SourceCounters c;
  c.frames = session.frames();
  c.dropped = session.dropped_total();
  for (size_t i = 1; i < kDecodeErrorCount; ++i) {
    const uint64_t n = session.dropped(static_cast<DecodeError>(i));
    if (n > 0) c.dropped_by_reason.emplace_back(ToString(static_cast<DecodeError>(i)), n);
  }
  return c;
}

std::string Describe(const SourceCounters& c, const std::string& kind) {
  if (kind == "csv") {
    return "frames " + std::to_string(c.frames) + " of " + std::to_string(c.recorded_frames);
  }
  std::string out = "frames " + std::to_string(c.frames) + ", dropped " + std::to_string(c.dropped);
  std::string reasons;
  for (const auto& [reason, n] : c.dropped_by_reason) {
    reasons += (reasons.empty() ? "" : ", ") + reason + " " + std::to_string(n);
  }
  if (!reasons.empty()) out += " (" + reasons + ")";
  if (kind == "pcap") {
    return out + "; capture: " + std::to_string(c.other_ports) +
           " UDP datagrams on other ports, " + std::to_string(c.skipped_packets) +
           " packets skipped (not UDP/IPv4), " + std::to_string(c.ip_fragments) + " IP fragments";
  }
  return out + ", superseded " + std::to_string(c.superseded) +
         " (older frames queued behind a newer one, not published)";
}

int64_t MonoNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

bool ReplayPacer::WaitFor(int64_t recorded_ns) {
  if (!started_) {
    started_ = true;
    first_recorded_ns_ = recorded_ns;
    last_recorded_ns_ = recorded_ns;
    start_mono_ns_ = MonoNowNs();
  }
  const double gap_s = static_cast<double>(SaturatingSubNs(recorded_ns, last_recorded_ns_)) * 1e-9;
  if (gap_s > kMaxGapS) {
    throw std::runtime_error("the recorded time jumps " + ShortNumber(gap_s) +
                             " s ahead between two packets (more than " + ShortNumber(kMaxGapS) +
                             " s: a corrupted time stamp?)");
  }
  last_recorded_ns_ = std::max(last_recorded_ns_, recorded_ns);
  if (speed_ <= 0.0) return !(stop_requested_ && stop_requested_());
  // Each gap is at most kMaxGapS, so the offset stays far from int64's limits.
  const int64_t due =
      start_mono_ns_ +
      static_cast<int64_t>(
          static_cast<double>(SaturatingSubNs(last_recorded_ns_, first_recorded_ns_)) / speed_);
  for (;;) {
    if (stop_requested_ && stop_requested_()) return false;
    const int64_t left = due - MonoNowNs();
    if (left <= 0) return true;
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<int64_t>(left, 50000000)));
  }
}

}  // namespace haul::mocap
