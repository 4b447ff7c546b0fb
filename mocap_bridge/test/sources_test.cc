#include "haul/mocap_bridge/sources.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <thread>

#include "haul/mocap_bridge/pcap_udp.h"
#include "haul/natnet/natnet_encoder.h"
#include "haul/natnet/natnet_server.h"
#include "haul/natnet/udp_socket.h"

namespace haul::mocap {
namespace {

const NatNetVersion kV41{4, 1, 0, 0};

std::string TempPath(const std::string& name) {
  return testing::TempDir() + "/" + std::to_string(getpid()) + "_" + name;
}

FrameOfData Frame(int32_t number, float x) {
  FrameOfData f;
  f.frame_number = number;
  RigidBodyPose b;
  b.id = 1;
  b.x = x;
  b.params = 1;
  f.rigid_bodies = {b};
  f.timestamp_s = number / 100.0;
  return f;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SourceSpec, ParsesEveryKindAndNamesBadText) {
  EXPECT_EQ(ParseSourceSpec("natnet:multicast").kind, SourceSpec::Kind::kNatNetMulticast);
  EXPECT_EQ(ParseSourceSpec("natnet:unicast").argument, "");
  EXPECT_EQ(ParseSourceSpec("natnet:unicast:10.1.2.3").argument, "10.1.2.3");
  EXPECT_EQ(ParseSourceSpec("pcap:/tmp/a.pcapng").kind, SourceSpec::Kind::kPcap);
  EXPECT_EQ(ParseSourceSpec("csv:poses.csv").argument, "poses.csv");
  for (const char* text : {"natnet:multicast", "natnet:unicast:10.0.0.9", "pcap:f", "csv:f"}) {
    EXPECT_EQ(ToString(ParseSourceSpec(text)), text);
  }
  // Issue 19, D8: a bad host was found only when the socket opened (exit 1).
  EXPECT_EQ(ErrorOf([] { ParseSourceSpec("natnet:unicast:999.1.1.1"); }),
            "--source: natnet:unicast:HOST: expected an IPv4 address (a.b.c.d), got '999.1.1.1'");
  EXPECT_EQ(ErrorOf([] { ParseSourceSpec("pcap:"); }),
            "--source: expected natnet:multicast, natnet:unicast[:HOST], pcap:FILE or csv:FILE, "
            "got 'pcap:'");
}

TEST(NatNetVersionText, ParsesAutoAndVersionsAndNamesTheRest) {
  EXPECT_FALSE(ParseNatNetVersion("auto").known());
  EXPECT_EQ(ParseNatNetVersion("4.1"), (NatNetVersion{4, 1, 0, 0}));
  EXPECT_EQ(ParseNatNetVersion("3.1.2.3"), (NatNetVersion{3, 1, 2, 3}));
  EXPECT_EQ(ErrorOf([] { ParseNatNetVersion("2.10"); }),
            "natnet version: expected auto or 3.x / 4.x (such as 4.1), got '2.10'");
}

TEST(JsonLine, WritesTheDecodeContractFieldByField) {
  SourceFrame f;
  f.frame_number = 7;
  f.timestamp_s = 1.5;
  SourceBody b;
  b.id = 2;
  b.name = "robot\"1";
  b.x = 1.1f;  // floats print as their shortest float text, not 1.100000023841858
  b.y = -2.0;
  b.z = 0.5;
  b.qy = 0.70710677f;
  b.qw = 0.70710677f;
  b.mean_error_m = 0.25;
  b.tracking_valid = true;
  f.bodies = {b};
  f.bodies.push_back(b);
  f.bodies[1].tracking_valid = false;
  f.bodies[1].x = NAN;
  EXPECT_EQ(ToJsonLine(f),
            "{\"frame_number\": 7, \"timestamp_s\": 1.5, \"bodies\": ["
            "{\"id\": 2, \"name\": \"robot\\\"1\", \"x\": 1.1, \"y\": -2, \"z\": 0.5, \"qx\": 0, "
            "\"qy\": 0.70710677, \"qz\": 0, \"qw\": 0.70710677, \"error\": 0.25, \"valid\": true}, "
            "{\"id\": 2, \"name\": \"robot\\\"1\", \"x\": null, \"y\": -2, \"z\": 0.5, \"qx\": 0, "
            "\"qy\": 0.70710677, \"qz\": 0, \"qw\": 0.70710677, \"error\": 0.25, \"valid\": false}"
            "]}");
  SourceFrame empty;
  EXPECT_EQ(ToJsonLine(empty), "{\"frame_number\": 0, \"timestamp_s\": 0, \"bodies\": []}");
}

TEST(PcapUdp, WritesAndReadsBackDatagramsWithTheirHeaders) {
  const std::string path = TempPath("roundtrip.pcap");
  {
    PcapUdpWriter w(path);
    w.Write({1000000000, 0x0A000001, 0x0A000002, 1510, 1511, {1, 2, 3}});
    w.Write({1500000000, 0x7F000001, 0x7F000001, 5, 6, {}});
  }
  PcapUdpReader r(path);
  UdpDatagram d;
  ASSERT_TRUE(r.Next(&d));
  EXPECT_EQ(d.time_ns, 1000000000);
  EXPECT_EQ(FormatIpv4(d.src_ip), "10.0.0.1");
  EXPECT_EQ(d.dst_port, 1511);
  EXPECT_EQ(d.payload, (std::vector<uint8_t>{1, 2, 3}));
  ASSERT_TRUE(r.Next(&d));
  EXPECT_EQ(d.src_port, 5);
  EXPECT_TRUE(d.payload.empty());
  EXPECT_FALSE(r.Next(&d));
  EXPECT_TRUE(r.error().empty());
  std::remove(path.c_str());
  EXPECT_EQ(ErrorOf([] {
              PcapUdpReader("/nonexistent.pcap");
            }).rfind("/nonexistent.pcap: cannot read as pcap or pcapng: ", 0),
            0u);
}

TEST(PcapSource, ReplaysFramesAndCountsBadPacketsWithoutStopping) {
  const std::string path = TempPath("replay.pcap");
  {
    PcapUdpWriter w(path);
    ServerInfo info;
    info.natnet_version = kV41;
    w.Write({0, 1, 2, 1510, 1511, EncodeServerInfo(info)});
    ModelDef names;
    names.rigid_bodies = {{"payload", 1, -1, {}}};
    w.Write({1, 1, 2, 1510, 1511, EncodeModelDef(names, kV41)});
    w.Write({2, 1, 2, 1511, 1511, EncodeFrameOfData(Frame(10, 0.5f), kV41)});
    w.Write({3, 1, 2, 1511, 1511, {7, 0, 200, 0, 1}});                      // truncated
    w.Write({4, 1, 2, 4000, 4001, EncodeFrameOfData(Frame(99, 9), kV41)});  // other ports
    w.Write({5, 1, 2, 1511, 1511, EncodeFrameOfData(Frame(11, 0.75f), kV41)});
  }
  SourceOptions o;
  o.replay_speed = 0.0;
  auto source = MakeSource(ParseSourceSpec("pcap:" + path), o);
  ASSERT_EQ(source->Next(1.0), FrameSource::Status::kFrame);
  EXPECT_EQ(source->frame().frame_number, 10u);
  EXPECT_EQ(source->frame().bodies[0].name, "payload");
  ASSERT_EQ(source->Next(1.0), FrameSource::Status::kFrame);
  EXPECT_EQ(source->frame().frame_number, 11u);
  EXPECT_EQ(source->frame().bodies[0].x, 0.75);
  EXPECT_EQ(source->Next(1.0), FrameSource::Status::kEnd);
  const SourceCounters c = source->counters();
  EXPECT_EQ(c.frames, 2u);
  EXPECT_EQ(c.dropped, 1u);
  ASSERT_EQ(c.dropped_by_reason.size(), 1u);
  EXPECT_EQ(c.dropped_by_reason[0], (std::pair<std::string, uint64_t>{"truncated", 1}));
  EXPECT_EQ(c.other_ports, 1u);
  EXPECT_EQ(c.skipped_packets, 0u);
  EXPECT_EQ(c.ip_fragments, 0u);
  EXPECT_EQ(source->Stats(),  // and the report line says the same
            "frames 2, dropped 1 (truncated 1); capture: 1 UDP datagrams on other ports, 0 "
            "packets skipped (not UDP/IPv4), 0 IP fragments");
  std::remove(path.c_str());
}

TEST(PcapSource, ReassemblesAFrameLargerThanTheMtu) {
  const std::string path = TempPath("fragments.pcap");
  FrameOfData big = Frame(3, 0.5f);
  big.rigid_bodies.resize(100, big.rigid_bodies[0]);  // 3.8 kB: three 1500-byte fragments
  big.rigid_bodies[99].x = 7.0f;
  {
    PcapUdpWriter w(path, 1500);
    ServerInfo info;
    info.natnet_version = kV41;
    w.Write({0, 1, 2, 1510, 1511, EncodeServerInfo(info)});
    w.Write({1, 1, 2, 1511, 1511, EncodeFrameOfData(big, kV41)});
  }
  SourceOptions o;
  o.replay_speed = 0.0;
  auto source = MakeSource(ParseSourceSpec("pcap:" + path), o);
  ASSERT_EQ(source->Next(1.0), FrameSource::Status::kFrame) << source->Stats();
  ASSERT_EQ(source->frame().bodies.size(), 100u);
  EXPECT_EQ(source->frame().bodies[99].x, 7.0);
  EXPECT_EQ(source->counters().ip_fragments, 3u) << source->Stats();
  std::remove(path.c_str());
}

// A pcapng file (libpcap reads it, but only writes pcap): the pcap's packets re-wrapped in a
// section header, an interface description and one enhanced packet block each.
void PcapToPcapng(const std::string& pcap_path, const std::string& pcapng_path) {
  std::ifstream in(pcap_path, std::ios::binary);
  std::vector<uint8_t> pcap((std::istreambuf_iterator<char>(in)), {});
  std::vector<uint8_t> out;
  auto u32 = [&](uint32_t v) {
    out.insert(out.end(), {uint8_t(v), uint8_t(v >> 8), uint8_t(v >> 16), uint8_t(v >> 24)});
  };
  u32(0x0A0D0D0A), u32(28), u32(0x1A2B3C4D), u32(1), u32(0xFFFFFFFF), u32(0xFFFFFFFF), u32(28);
  u32(1), u32(20), u32(1), u32(65535), u32(20);  // interface: Ethernet, snaplen
  for (size_t at = 24; at + 16 <= pcap.size();) {
    uint32_t sec, usec, caplen;
    std::memcpy(&sec, &pcap[at], 4);
    std::memcpy(&usec, &pcap[at + 4], 4);
    std::memcpy(&caplen, &pcap[at + 8], 4);
    const uint64_t ts = uint64_t{sec} * 1000000 + usec;
    const uint32_t padded = (caplen + 3) / 4 * 4;
    u32(6), u32(32 + padded), u32(0), u32(uint32_t(ts >> 32)), u32(uint32_t(ts)), u32(caplen),
        u32(caplen);
    out.insert(out.end(), pcap.begin() + long(at + 16), pcap.begin() + long(at + 16 + caplen));
    out.resize(out.size() + (padded - caplen), 0);
    u32(32 + padded);
    at += 16 + caplen;
  }
  std::ofstream(pcapng_path, std::ios::binary)
      .write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
}

TEST(PcapSource, ReadsPcapng) {
  const std::string pcap = TempPath("ng.pcap"), pcapng = TempPath("ng.pcapng");
  {
    PcapUdpWriter w(pcap);
    ServerInfo info;
    info.natnet_version = kV41;
    w.Write({1000, 1, 2, 1510, 1511, EncodeServerInfo(info)});
    w.Write({2000, 1, 2, 1511, 1511, EncodeFrameOfData(Frame(77, 1.25f), kV41)});
  }
  PcapToPcapng(pcap, pcapng);
  SourceOptions o;
  o.replay_speed = 0.0;
  auto source = MakeSource(ParseSourceSpec("pcap:" + pcapng), o);
  ASSERT_EQ(source->Next(1.0), FrameSource::Status::kFrame) << source->Stats();
  EXPECT_EQ(source->frame().frame_number, 77u);
  EXPECT_EQ(source->frame().bodies[0].x, 1.25);
  std::remove(pcap.c_str());
  std::remove(pcapng.c_str());
}

// ---- issue 19, D7: a corrupted capture neither hangs the bridge nor ends as a success ----

void WriteCaptureWithTimes(const std::string& path, const std::vector<int64_t>& frame_times_ns) {
  PcapUdpWriter w(path);
  ServerInfo info;
  info.natnet_version = kV41;
  w.Write({0, 1, 2, 1510, 1511, EncodeServerInfo(info)});
  ModelDef names;
  names.rigid_bodies = {{"payload", 1, -1, {}}};
  w.Write({0, 1, 2, 1510, 1511, EncodeModelDef(names, kV41)});
  int32_t number = 1;
  for (int64_t t : frame_times_ns) {
    w.Write({t, 1, 2, 1511, 1511, EncodeFrameOfData(Frame(number++, 0.5f), kV41)});
  }
}

TEST(PcapSource, ATimeStampThatJumpsFarAheadIsAnErrorNotAWait) {
  const std::string path = TempPath("jump.pcap");
  WriteCaptureWithTimes(path, {1000000, 2000000, 2000000000000000000, 3000000});
  std::atomic<bool> stop{false};
  SourceOptions o;
  o.replay_speed = 1.0;  // real time: the jump would be waited for, 63 years
  o.stop_requested = [&stop] { return stop.load(); };
  std::thread watchdog([&stop] {
    std::this_thread::sleep_for(std::chrono::seconds(5));
    stop = true;
  });
  auto source = MakeSource(ParseSourceSpec("pcap:" + path), o);
  std::string error;
  try {
    while (source->Next(1.0) == FrameSource::Status::kFrame) {
    }
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  stop = true;
  watchdog.join();
  EXPECT_EQ(error,
            "the recorded time jumps 2e+09 s ahead between two packets (more than 3600 s: a "
            "corrupted time stamp?)");
  std::remove(path.c_str());
}

TEST(PcapSource, ANegativeTimeStampIsNamed) {
  const std::string path = TempPath("negative.pcap");
  WriteCaptureWithTimes(path, {1000000, -2000000000});
  SourceOptions o;
  o.replay_speed = 0.0;
  auto source = MakeSource(ParseSourceSpec("pcap:" + path), o);
  ASSERT_EQ(source->Next(1.0), FrameSource::Status::kFrame);
  EXPECT_EQ(ErrorOf([&] { source->Next(1.0); }),
            "capture: packet time stamp -2 s 0 us is not a time (a corrupted capture?)");
  std::remove(path.c_str());
}

TEST(PcapSource, ACaptureCutMidPacketEndsInAnError) {
  const std::string path = TempPath("cut.pcap");
  WriteCaptureWithTimes(path, {1000000, 2000000, 3000000});
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 20);
  SourceOptions o;
  o.replay_speed = 0.0;
  auto source = MakeSource(ParseSourceSpec("pcap:" + path), o);
  ASSERT_EQ(source->Next(1.0), FrameSource::Status::kFrame);
  ASSERT_EQ(source->Next(1.0), FrameSource::Status::kFrame);
  EXPECT_EQ(ErrorOf([&] { source->Next(1.0); }).rfind("capture: ", 0), 0u)
      << "the third frame is cut: the replay fails instead of ending";
  std::remove(path.c_str());
}

TEST(CsvSource, GroupsRowsIntoFrames) {
  const std::string path = TempPath("poses.csv");
  std::ofstream(path) << "frame_number,timestamp_s,id,name,x,y,z,qx,qy,qz,qw,error,valid\n"
                      << "5,0.01,1,payload,1,2,3,0,0,0,1,0.001,true\n"
                      << "5,0.01,2,robot1,4,5,6,0,0,0,1,0.001,false\n"
                      << "6,0.02,1,payload,1.5,2,3,0,0,0,1,0.001,1\n";
  SourceOptions o;
  o.replay_speed = 0.0;
  auto source = MakeSource(ParseSourceSpec("csv:" + path), o);
  ASSERT_EQ(source->Next(1.0), FrameSource::Status::kFrame);
  EXPECT_EQ(source->frame().frame_number, 5u);
  ASSERT_EQ(source->frame().bodies.size(), 2u);
  EXPECT_EQ(source->frame().bodies[1].name, "robot1");
  EXPECT_FALSE(source->frame().bodies[1].tracking_valid);
  ASSERT_EQ(source->Next(1.0), FrameSource::Status::kFrame);
  EXPECT_EQ(source->frame().bodies[0].x, 1.5);
  EXPECT_EQ(source->Next(1.0), FrameSource::Status::kEnd);
  std::remove(path.c_str());
}

TEST(CsvSource, NamesTheLineFieldAndValueOfABadRow) {
  const std::string path = TempPath("bad.csv");
  const std::string header = "frame_number,timestamp_s,id,name,x,y,z,qx,qy,qz,qw,error,valid\n";
  auto error = [&](const std::string& text) {
    std::ofstream(path) << text;
    return ErrorOf([&] { MakeSource(ParseSourceSpec("csv:" + path), {}); });
  };
  EXPECT_EQ(error(header + "5,0.01,1,payload,abc,2,3,0,0,0,1,0.001,true\n"),
            path + ":2: x: expected a finite number, got 'abc'");
  EXPECT_EQ(error(header + "5,0.01,1,payload,1,2,3,0,0,0,1,0.001,maybe\n"),
            path + ":2: valid: expected true or false, got 'maybe'");
  EXPECT_EQ(error(header + "5,0.01,1,payload,1,2\n"),
            path + ":2: expected 13 comma-separated fields, got 6");
  EXPECT_EQ(error("x,y\n"), path + ":1: expected the header '" +
                                header.substr(0, header.size() - 1) + "', got 'x,y'");
  std::remove(path.c_str());
}

// The live path in one process: a NatNetServer on 127.0.0.1 and the unicast source.
TEST(NatNetUnicastSource, ConnectsLearnsNamesAndReceivesFrames) {
  const uint16_t port = static_cast<uint16_t>(30000 + getpid() % 20000);
  NatNetServerOptions so;
  so.command_port = port;
  so.data_port = static_cast<uint16_t>(port + 1);
  so.server_info.app_name = "test";
  so.server_info.natnet_version = kV41;
  so.model_def.rigid_bodies = {{"payload", 1, -1, {}}};
  std::atomic<bool> done{false};
  NatNetServer server(so);
  std::thread serve([&] {
    for (int32_t k = 0; !done; ++k) {
      server.Poll(0.005);
      server.Send(EncodeFrameOfData(Frame(k, 0.25f), kV41));
    }
  });
  SourceOptions o;
  o.mocap.server_address = "127.0.0.1";
  o.mocap.local_address = "127.0.0.1";
  o.mocap.command_port = port;
  o.mocap.data_port = port + 1u;
  auto source = MakeSource(ParseSourceSpec("natnet:unicast"), o);
  bool named = false;
  for (int i = 0; i < 400 && !named; ++i) {
    if (source->Next(0.05) != FrameSource::Status::kFrame) continue;
    named = source->frame().bodies.size() == 1 && source->frame().bodies[0].name == "payload";
  }
  done = true;
  serve.join();
  EXPECT_TRUE(named) << source->Stats();
  EXPECT_EQ(source->frame().bodies[0].x, 0.25);
  EXPECT_GE(server.requests_answered(), 2u);  // SERVERINFO and MODELDEF

  // A bridge that fell behind publishes the newest frame, not the backlog.
  while (source->Next(0.02) == FrameSource::Status::kFrame) {
  }
  auto superseded = [&] { return static_cast<long>(source->counters().superseded); };
  const long before = superseded();
  for (int32_t k = 100000; k < 100005; ++k) server.Send(EncodeFrameOfData(Frame(k, 0.5f), kV41));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(source->Next(0.5), FrameSource::Status::kFrame);
  EXPECT_EQ(source->frame().frame_number, 100004u);
  EXPECT_EQ(superseded() - before, 4) << source->Stats();
  EXPECT_EQ(source->Next(0.05), FrameSource::Status::kTimeout);
}

}  // namespace
}  // namespace haul::mocap
