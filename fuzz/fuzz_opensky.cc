// OpenSky CSV under libFuzzer: arbitrary bytes, after the real header or as their own header,
// never crash the reader; fed in two pieces they read as fed whole; every decoded row written
// back reads as the same state vector.
#include <heliguard/traffic/opensky.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "require.h"

namespace opensky = heliguard::traffic::opensky;

namespace {

using heliguard::fuzz::Require;

struct Outcome {
  std::vector<opensky::StateVector> states;
  long skipped = 0;
};

Outcome Read(const std::string& header, std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  opensky::Reader r;
  r.Feed(header);
  r.Feed(a);
  r.Feed(b);
  r.Finish();
  return {r.TakeStates(), r.skipped().total()};
}

bool Same(const opensky::StateVector& x, const opensky::StateVector& y) {
  return x.time == y.time && x.icao24 == y.icao24 && x.lat == y.lat && x.lon == y.lon && x.velocity == y.velocity &&
         x.heading == y.heading && x.vertrate == y.vertrate && x.callsign == y.callsign && x.onground == y.onground &&
         x.baroaltitude == y.baroaltitude && x.geoaltitude == y.geoaltitude && x.lastposupdate == y.lastposupdate;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const std::size_t cut = size == 0 ? 0 : data[0] % (size + 1);
  for (const std::string& header : {opensky::HeaderLine() + "\n", std::string()}) {
    const Outcome whole = Read(header, bytes, {});
    const Outcome split = Read(header, bytes.first(cut), bytes.subspan(cut));
    Require(whole.states.size() == split.states.size() && whole.skipped == split.skipped);
    for (const opensky::StateVector& s : whole.states) {
      if (s.callsign.find_first_of(",\"") != std::string::npos) continue;  // the writer refuses those
      const std::string row = opensky::HeaderLine() + "\n" + opensky::FormatRow(s) + "\n";
      const Outcome back = Read(row, {}, {});
      Require(back.states.size() == 1 && Same(back.states[0], s));
    }
  }
  return 0;
}
