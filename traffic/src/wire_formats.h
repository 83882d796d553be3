// The shipped wire formats, each defined in its own file (gdl90_format.cc, ...).
#pragma once

#include <heliguard/traffic/wire_format.h>

namespace heliguard::traffic {

WireFormat Gdl90Format();
WireFormat MavlinkFormat();
WireFormat OpenSkyFormat();
WireFormat DaaFormat();

}  // namespace heliguard::traffic
