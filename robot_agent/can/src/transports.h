#pragma once
// The transports behind OpenCanBus.

#include <memory>
#include <string>

#include "haul/can/can_bus.h"

namespace haul::can::internal {

std::unique_ptr<CanBus> OpenSocketCan(const std::string& interface, const CanBusOptions& options);
std::unique_ptr<CanBus> OpenUnixBus(const std::string& name, const CanBusOptions& options);

}  // namespace haul::can::internal
