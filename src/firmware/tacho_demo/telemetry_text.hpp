// The demo's telemetry as text lines on the UART, one per sample (key=value fields, parsed by
// tests/firmware/check_telemetry.py; README "Firmware demo" lists them):
//   S n=<tick> count=<mcnt> periods=<k> speed_q16=<w_M, RpmQ16> avg_q16=<average, RpmQ16>
//     lo=<band low> hi=<band high> status=<status:: bits, hex>
#pragma once

#include "rwtacho/core/telemetry.hpp"
#include "text_line.hpp"

namespace rwtacho::demo {

TextLine sampleLine(const core::TachoTelemetry& t);

}  // namespace rwtacho::demo
