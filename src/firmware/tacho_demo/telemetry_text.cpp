// One sample's telemetry line (telemetry_text.hpp).
#include "telemetry_text.hpp"

namespace rwtacho::demo {

TextLine sampleLine(const core::TachoTelemetry& t) {
  TextLine line;
  line.text("S ").field("n", t.sampleIndex).field("count", t.count).field("periods", t.periods);
  line.text("speed_q16=").i32(t.speedRpmQ16).text(" avg_q16=").i32(t.avgSpeedRpmQ16).text(" ");
  line.field("lo", t.bandLo).field("hi", t.bandHi).text("status=").hex(t.status).text("\n");
  return line;
}

}  // namespace rwtacho::demo
