#include "haul/mocap_bridge/pcap_udp.h"

#include <arpa/inet.h>
#include <pcap/pcap.h>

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

}  // namespace

bool ParseIpv4(const std::string& text, uint32_t* address) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) return false;
  *address = ntohl(a.s_addr);
  return true;
}

std::string FormatIpv4(uint32_t address) {
  in_addr a{};
  a.s_addr = htonl(address);
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a, text, sizeof(text));
  return text;
}

struct PcapUdpReader::Impl {
  pcap_t* pcap = nullptr;
  int link_type = 0;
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
    if (data[ip + 9] != 17 || ihl < kIpv4Bytes || total < ihl + kUdpBytes || n < ip + total) {
      ++skipped_;
      continue;
    }
    if ((Be16(data + ip + 6) & 0x3FFF) != 0) {  // more-fragments flag or a fragment offset
      ++fragments_;
      continue;
    }
    const uint8_t* udp = data + ip + ihl;
    const size_t udp_len = Be16(udp + 4);
    if (udp_len < kUdpBytes || udp_len > total - ihl) {
      ++skipped_;
      continue;
    }
    out->time_ns = int64_t{header->ts.tv_sec} * 1000000000 + int64_t{header->ts.tv_usec} * 1000;
    out->src_ip = Be32(data + ip + 12);
    out->dst_ip = Be32(data + ip + 16);
    out->src_port = Be16(udp);
    out->dst_port = Be16(udp + 2);
    out->payload.assign(udp + kUdpBytes, udp + udp_len);
    return true;
  }
}

struct PcapUdpWriter::Impl {
  pcap_t* pcap = nullptr;
  pcap_dumper_t* dumper = nullptr;
  uint16_t ip_id = 0;
  std::vector<uint8_t> frame;
};

PcapUdpWriter::PcapUdpWriter(const std::string& file_path) : impl_(std::make_unique<Impl>()) {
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
  std::vector<uint8_t>& f = impl_->frame;
  f.assign(kEthernetBytes + kIpv4Bytes + kUdpBytes, 0);
  f[0] = f[6] = 0x02;  // locally administered MAC addresses
  f[5] = 1;
  f[11] = 2;
  PutBe16(&f[12], 0x0800);  // IPv4
  uint8_t* ip = &f[kEthernetBytes];
  ip[0] = 0x45;  // version 4, 20-byte header
  PutBe16(ip + 2, static_cast<uint16_t>(kIpv4Bytes + kUdpBytes + d.payload.size()));
  PutBe16(ip + 4, impl_->ip_id++);
  PutBe16(ip + 6, 0x4000);  // don't fragment
  ip[8] = 64;               // TTL
  ip[9] = 17;               // UDP
  PutBe32(ip + 12, d.src_ip);
  PutBe32(ip + 16, d.dst_ip);
  PutBe16(ip + 10, Ipv4Checksum(ip));
  uint8_t* udp = ip + kIpv4Bytes;
  PutBe16(udp, d.src_port);
  PutBe16(udp + 2, d.dst_port);
  PutBe16(udp + 4, static_cast<uint16_t>(kUdpBytes + d.payload.size()));  // checksum 0: none
  f.insert(f.end(), d.payload.begin(), d.payload.end());
  pcap_pkthdr header{};
  header.ts.tv_sec = static_cast<time_t>(d.time_ns / 1000000000);
  header.ts.tv_usec = static_cast<suseconds_t>((d.time_ns % 1000000000) / 1000);
  header.caplen = header.len = static_cast<bpf_u_int32>(f.size());
  pcap_dump(reinterpret_cast<u_char*>(impl_->dumper), &header, f.data());
}

}  // namespace haul::mocap
