#pragma once
// UDP datagrams in packet-capture files (pcap or pcapng, through libpcap), both ways: the
// replay source reads NatNet packets from a capture, and tests and tools write captures with
// real Ethernet / IPv4 / UDP headers that tcpdump and Wireshark read.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace haul::mocap {

struct UdpDatagram {
  int64_t time_ns = 0;              // capture time stamp, ns since the Unix epoch
  uint32_t src_ip = 0, dst_ip = 0;  // host byte order
  uint16_t src_port = 0, dst_port = 0;
  std::vector<uint8_t> payload;
};

// Reads the UDP/IPv4 datagrams of a capture, skipping everything else (and counting it).
// Link types: Ethernet (with or without one VLAN tag), Linux cooked (SLL), raw IP, BSD loopback.
// IP fragments (a NatNet frame larger than the MTU) are reassembled, in any order; a datagram
// whose fragments never all arrive is dropped (at most 64 are pending at once).
class PcapUdpReader {
 public:
  // Throws std::runtime_error naming the file and libpcap's reason.
  explicit PcapUdpReader(const std::string& file_path);
  ~PcapUdpReader();
  PcapUdpReader(const PcapUdpReader&) = delete;
  PcapUdpReader& operator=(const PcapUdpReader&) = delete;

  // The next UDP datagram; false at the end of the file (or on a read error, see error()).
  bool Next(UdpDatagram* out);
  uint64_t skipped() const { return skipped_; }      // not IPv4/UDP, or truncated headers
  uint64_t fragments() const { return fragments_; }  // IP fragments read (and reassembled)
  const std::string& error() const { return error_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  uint64_t skipped_ = 0;
  uint64_t fragments_ = 0;
  std::string error_;
};

// Writes UDP/IPv4 datagrams as Ethernet frames into a pcap file with libpcap's pcap_dump.
class PcapUdpWriter {
 public:
  // `mtu_bytes` 0: every datagram in one IP packet (don't-fragment set); else datagrams whose
  // IP packet would exceed it are written as IP fragments, as they are on the wire.
  // Throws std::runtime_error naming the file when it cannot be created, std::invalid_argument
  // for an MTU below 68.
  explicit PcapUdpWriter(const std::string& file_path, size_t mtu_bytes = 0);
  ~PcapUdpWriter();  // flushes and closes
  PcapUdpWriter(const PcapUdpWriter&) = delete;
  PcapUdpWriter& operator=(const PcapUdpWriter&) = delete;

  // Throws std::length_error when the payload does not fit one unfragmented IPv4 datagram.
  void Write(const UdpDatagram& datagram);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haul::mocap
