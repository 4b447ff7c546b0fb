#include "haul/mocap_bridge/pcap_udp.h"

#include <pcap/pcap.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace haul::mocap {
namespace {

constexpr size_t kEthernetBytes = 14;
constexpr size_t kIpv4Bytes = 20;
constexpr size_t kUdpBytes = 8;
constexpr size_t kMaxIpv4Payload = 65535 - kIpv4Bytes - kUdpBytes;

uint16_t Be16(const uint8_t* p) { return static_cast<uint16_t>((p[0] << 8) | p[1]); }
uint32_t Be32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | p[3];
}
void PutBe16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v >> 8);
  p[1] = static_cast<uint8_t>(v);
}
void PutBe32(uint8_t* p, uint32_t v) {
  PutBe16(p, static_cast<uint16_t>(v >> 16));
  PutBe16(p + 2, static_cast<uint16_t>(v));
}

constexpr size_t kNotIpv4 = SIZE_MAX;

// Offset of the IPv4 header for the link type, or kNotIpv4 when the frame carries another
// protocol.
size_t Ipv4Offset(int link_type, const uint8_t* p, size_t n) {
  switch (link_type) {
    case DLT_EN10MB: {
      if (n < kEthernetBytes) return kNotIpv4;
      uint16_t type = Be16(p + 12);
      size_t at = kEthernetBytes;
      if (type == 0x8100 && n >= at + 4) {  // one 802.1Q tag
        type = Be16(p + 16);
        at += 4;
      }
      return type == 0x0800 ? at : kNotIpv4;
    }
    case DLT_LINUX_SLL:
      return n >= 16 && Be16(p + 14) == 0x0800 ? 16 : kNotIpv4;
    case DLT_RAW:
    case DLT_IPV4:
      return 0;
    case DLT_NULL:
    case DLT_LOOP: {
      if (n < 4) return kNotIpv4;
      uint32_t family = 0;
      std::memcpy(&family, p, 4);
      return family == 2 || Be32(p) == 2 ? 4 : kNotIpv4;  // AF_INET, either byte order
    }
    default:
      return kNotIpv4;
  }
}

uint16_t Ipv4Checksum(const uint8_t* header) {
  uint32_t sum = 0;
  for (size_t i = 0; i < kIpv4Bytes; i += 2) sum += Be16(header + i);
  while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
  return static_cast<uint16_t>(~sum);
}

// The packet's time in ns since the epoch; false when the stamp is negative, its microseconds
// are out of range or the sum would overflow.
bool PacketTimeNs(const timeval& ts, int64_t* ns) {
  constexpr int64_t kMaxSeconds = INT64_MAX / 1000000000 - 1;
  if (ts.tv_sec < 0 || ts.tv_sec > kMaxSeconds || ts.tv_usec < 0 || ts.tv_usec >= 1000000) {
    return false;
  }
  *ns = int64_t{ts.tv_sec} * 1000000000 + int64_t{ts.tv_usec} * 1000;
  return true;
}

}  // namespace

struct PcapUdpReader::Impl {
  // An IPv4 datagram whose fragments are being collected.
  struct Fragments {
    uint32_t src = 0, dst = 0;
    uint16_t id = 0;
    std::vector<uint8_t> data;                      // the IP payload, as far as seen
    std::vector<std::pair<size_t, size_t>> pieces;  // [begin, end) received
    size_t total = 0;                               // known once the last fragment came
    int64_t first_ns = 0;
  };
  static constexpr size_t kMaxPending = 64;

  bool Add(const uint8_t* ip, size_t ip_payload_bytes, std::vector<uint8_t>* whole);

  pcap_t* pcap = nullptr;
  int link_type = 0;
  std::vector<Fragments> pending;
  std::vector<uint8_t> whole;
};

PcapUdpReader::PcapUdpReader(const std::string& file_path) : impl_(std::make_unique<Impl>()) {
  char error[PCAP_ERRBUF_SIZE] = {};
  impl_->pcap = pcap_open_offline(file_path.c_str(), error);
  if (impl_->pcap == nullptr) {
    throw std::runtime_error(file_path + ": cannot read as pcap or pcapng: " + error);
  }
  impl_->link_type = pcap_datalink(impl_->pcap);
}

PcapUdpReader::~PcapUdpReader() { pcap_close(impl_->pcap); }

// Takes the IP payload (UDP header and data) of one packet, fragment or not; true when a whole
// datagram's IP payload is in `whole`.
bool PcapUdpReader::Impl::Add(const uint8_t* ip, size_t ip_payload_bytes,
                              std::vector<uint8_t>* whole) {
  const uint16_t flags = Be16(ip + 6);
  const uint8_t* payload = ip + size_t{ip[0] & 0x0Fu} * 4;
  if ((flags & 0x3FFF) == 0) {
    whole->assign(payload, payload + ip_payload_bytes);
    return true;
  }
  const size_t offset = size_t{flags & 0x1FFFu} * 8;
  const bool last = (flags & 0x2000) == 0;
  if (offset + ip_payload_bytes > 65535 - kIpv4Bytes) return false;
  const uint32_t src = Be32(ip + 12), dst = Be32(ip + 16);
  const uint16_t id = Be16(ip + 4);
  auto it = std::find_if(pending.begin(), pending.end(), [&](const Fragments& f) {
    return f.src == src && f.dst == dst && f.id == id;
  });
  if (it == pending.end()) {
    if (pending.size() >= kMaxPending) pending.erase(pending.begin());  // the oldest
    pending.push_back({src, dst, id, {}, {}, 0});
    it = pending.end() - 1;
  }
  Fragments& f = *it;
  if (f.data.size() < offset + ip_payload_bytes) f.data.resize(offset + ip_payload_bytes);
  std::copy(payload, payload + ip_payload_bytes, f.data.begin() + static_cast<long>(offset));
  f.pieces.emplace_back(offset, offset + ip_payload_bytes);
  if (last) f.total = offset + ip_payload_bytes;
  if (f.total == 0) return false;
  std::sort(f.pieces.begin(), f.pieces.end());
  size_t covered = 0;
  for (const auto& [begin, end] : f.pieces) {
    if (begin > covered) return false;  // a hole
    covered = std::max(covered, end);
  }
  if (covered < f.total) return false;
  whole->assign(f.data.begin(), f.data.begin() + static_cast<long>(f.total));
  pending.erase(it);
  return true;
}

bool PcapUdpReader::Next(UdpDatagram* out) {
  for (;;) {
    pcap_pkthdr* header = nullptr;
    const u_char* data = nullptr;
    const int r = pcap_next_ex(impl_->pcap, &header, &data);
    if (r == PCAP_ERROR_BREAK) return false;
    if (r < 0) {
      error_ = pcap_geterr(impl_->pcap);
      return false;
    }
    if (r == 0) continue;
    const size_t n = header->caplen;
    const size_t ip = Ipv4Offset(impl_->link_type, data, n);
    if (ip == kNotIpv4 || n < ip + kIpv4Bytes || (data[ip] >> 4) != 4) {
      ++skipped_;
      continue;
    }
    const size_t ihl = size_t{data[ip] & 0x0Fu} * 4;
    const size_t total = Be16(data + ip + 2);
    if (data[ip + 9] != 17 || ihl < kIpv4Bytes || total < ihl || n < ip + total) {
      ++skipped_;
      continue;
    }
    int64_t time_ns = 0;
    if (!PacketTimeNs(header->ts, &time_ns)) {
      error_ = "packet time stamp " + std::to_string(header->ts.tv_sec) + " s " +
               std::to_string(header->ts.tv_usec) + " us is not a time (a corrupted capture?)";
      return false;
    }
    if ((Be16(data + ip + 6) & 0x3FFF) != 0) ++fragments_;
    if (!impl_->Add(data + ip, total - ihl, &impl_->whole)) continue;
    const std::vector<uint8_t>& udp = impl_->whole;
    const size_t udp_len = udp.size() >= kUdpBytes ? Be16(udp.data() + 4) : 0;
    if (udp_len < kUdpBytes || udp_len > udp.size()) {
      ++skipped_;
      continue;
    }
    out->time_ns = time_ns;
    out->src_ip = Be32(data + ip + 12);
    out->dst_ip = Be32(data + ip + 16);
    out->src_port = Be16(udp.data());
    out->dst_port = Be16(udp.data() + 2);
    out->payload.assign(udp.begin() + kUdpBytes, udp.begin() + static_cast<long>(udp_len));
    return true;
  }
}

struct PcapUdpWriter::Impl {
  void DumpIpv4(const UdpDatagram& d, uint16_t id, uint16_t flags, const uint8_t* payload,
                size_t bytes);

  pcap_t* pcap = nullptr;
  pcap_dumper_t* dumper = nullptr;
  size_t mtu_bytes = 0;
  uint16_t ip_id = 0;
  std::vector<uint8_t> frame;
};

PcapUdpWriter::PcapUdpWriter(const std::string& file_path, size_t mtu_bytes)
    : impl_(std::make_unique<Impl>()) {
  if (mtu_bytes != 0 && mtu_bytes < 68) {
    throw std::invalid_argument("pcap writer: mtu_bytes must be 0 or >= 68, got " +
                                std::to_string(mtu_bytes));
  }
  impl_->mtu_bytes = mtu_bytes;
  impl_->pcap = pcap_open_dead(DLT_EN10MB, 65535);
  impl_->dumper = impl_->pcap ? pcap_dump_open(impl_->pcap, file_path.c_str()) : nullptr;
  if (impl_->dumper == nullptr) {
    const std::string why = impl_->pcap ? pcap_geterr(impl_->pcap) : "pcap_open_dead failed";
    if (impl_->pcap) pcap_close(impl_->pcap);
    throw std::runtime_error(file_path + ": cannot create the capture: " + why);
  }
}

PcapUdpWriter::~PcapUdpWriter() {
  pcap_dump_close(impl_->dumper);
  pcap_close(impl_->pcap);
}

void PcapUdpWriter::Write(const UdpDatagram& d) {
  if (d.payload.size() > kMaxIpv4Payload) {
    throw std::length_error("pcap writer: UDP payload of " + std::to_string(d.payload.size()) +
                            " bytes does not fit one IPv4 datagram");
  }
  std::vector<uint8_t> udp(kUdpBytes);
  PutBe16(&udp[0], d.src_port);
  PutBe16(&udp[2], d.dst_port);
  PutBe16(&udp[4], static_cast<uint16_t>(kUdpBytes + d.payload.size()));  // checksum 0: none
  udp.insert(udp.end(), d.payload.begin(), d.payload.end());
  // Fragments carry a multiple of 8 bytes each, but the last.
  const size_t chunk = impl_->mtu_bytes == 0 ? udp.size() : (impl_->mtu_bytes - kIpv4Bytes) / 8 * 8;
  const uint16_t id = impl_->ip_id++;
  for (size_t at = 0; at < udp.size(); at += chunk) {
    const size_t n = std::min(chunk, udp.size() - at);
    const bool more = at + n < udp.size();
    const uint16_t flags = impl_->mtu_bytes == 0 ? 0x4000 : static_cast<uint16_t>(at / 8);
    impl_->DumpIpv4(d, id, static_cast<uint16_t>(flags | (more ? 0x2000 : 0)), &udp[at], n);
  }
}

void PcapUdpWriter::Impl::DumpIpv4(const UdpDatagram& d, uint16_t id, uint16_t flags,
                                   const uint8_t* payload, size_t bytes) {
  frame.assign(kEthernetBytes + kIpv4Bytes, 0);
  frame[0] = frame[6] = 0x02;  // locally administered MAC addresses
  frame[5] = 1;
  frame[11] = 2;
  PutBe16(&frame[12], 0x0800);  // IPv4
  uint8_t* ip = &frame[kEthernetBytes];
  ip[0] = 0x45;  // version 4, 20-byte header
  PutBe16(ip + 2, static_cast<uint16_t>(kIpv4Bytes + bytes));
  PutBe16(ip + 4, id);
  PutBe16(ip + 6, flags);
  ip[8] = 64;  // TTL
  ip[9] = 17;  // UDP
  PutBe32(ip + 12, d.src_ip);
  PutBe32(ip + 16, d.dst_ip);
  PutBe16(ip + 10, Ipv4Checksum(ip));
  frame.insert(frame.end(), payload, payload + bytes);
  pcap_pkthdr header{};
  header.ts.tv_sec = static_cast<time_t>(d.time_ns / 1000000000);
  header.ts.tv_usec = static_cast<suseconds_t>((d.time_ns % 1000000000) / 1000);
  header.caplen = header.len = static_cast<bpf_u_int32>(frame.size());
  pcap_dump(reinterpret_cast<u_char*>(dumper), &header, frame.data());
}

}  // namespace haul::mocap
