#pragma once
// NatNet encoder: the packets a NatNet server (Motive) and client send, byte for byte as the
// decoder in haul/natnet/natnet.h reads them. Tests build packets with it, and the plant
// simulator sends it over UDP in place of Motive.
//
// Frames are encoded with rigid bodies only: marker sets, unlabeled and labeled markers,
// skeletons, assets (4.1+), force plates and devices are written as empty sections. MODELDEF
// holds rigid-body descriptions without markers. Each function returns one whole UDP payload
// (header included) and throws std::length_error naming the size when it would not fit the
// 16-bit payload size of the header.

#include <cstdint>
#include <string>
#include <vector>

#include "haul/natnet/natnet.h"

namespace haul::mocap {

// SERVERINFO; the connection fields are written when `info.has_connection_info`.
std::vector<uint8_t> EncodeServerInfo(const ServerInfo& info);
// MODELDEF in the layout of `version` (4.1+: a byte count after each description type).
std::vector<uint8_t> EncodeModelDef(const ModelDef& model, const NatNetVersion& version);
// FRAMEOFDATA in the layout of `version` (4.1+: byte counts, assets, precision timestamp).
std::vector<uint8_t> EncodeFrameOfData(const FrameOfData& frame, const NatNetVersion& version);
// Same, into `out` (cleared first), reusing its capacity: no allocation once it is warm.
void EncodeFrameOfData(const FrameOfData& frame, const NatNetVersion& version,
                       std::vector<uint8_t>* out);
// CONNECT from a client: its name and the NatNet version it speaks.
std::vector<uint8_t> EncodeConnect(const std::string& client_name, const NatNetVersion& version);
// A packet with an empty payload: KEEPALIVE, REQUEST_MODELDEF, DISCONNECT, ...
std::vector<uint8_t> EncodeEmpty(NatNetMessage message);

}  // namespace haul::mocap
