// DAIDALUS .daa under libFuzzer: arbitrary bytes, after the writer's header or as their own
// header, never crash the reader; fed in two pieces they read as fed whole; every decoded row
// the writer accepts reads back as the same state, to the writer's resolution.
#include <heliguard/traffic/daa.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include "require.h"

namespace daa = heliguard::traffic::daa;

namespace {

using heliguard::fuzz::Require;

struct Outcome {
  std::vector<daa::State> states;
  long skipped = 0;
};

Outcome Read(const std::string& header, std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  daa::Reader r;
  r.Feed(header);
  r.Feed(a);
  r.Feed(b);
  r.Finish();
  return {r.TakeStates(), r.skipped().total()};
}

// Within the writer's decimals in the unit written (scale: SI per unit), and round-off.
bool Near(double x, double y, double decimals, double scale) {
  return std::abs(x - y) <= (0.5 * decimals + 1e-12 * std::abs(x / scale)) * scale + 1e-300;
}

bool Same(const daa::State& x, const daa::State& y) {
  constexpr double ft = 0.3048, knot = 1852.0 / 3600.0, fpm = 0.3048 / 60.0;
  return x.name == y.name && Near(x.lat, y.lat, 1e-9, 1.0) && Near(x.lon, y.lon, 1e-9, 1.0) &&
         Near(x.alt, y.alt, 1e-4, ft) && Near(x.track, y.track, 1e-6, 1.0) &&
         Near(x.ground_speed, y.ground_speed, 1e-6, knot) && Near(x.vertical_speed, y.vertical_speed, 1e-4, fpm) &&
         Near(x.time, y.time, 1e-6, 1.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const std::size_t cut = size == 0 ? 0 : data[0] % (size + 1);
  for (const std::string& header : {daa::HeaderLines(), std::string()}) {
    const Outcome whole = Read(header, bytes, {});
    const Outcome split = Read(header, bytes.first(cut), bytes.subspan(cut));
    Require(whole.states.size() == split.states.size() && whole.skipped == split.skipped);
    for (const daa::State& s : whole.states) {
      std::string row;
      try {
        row = daa::FormatRow(s);
      } catch (const std::invalid_argument&) {
        continue;  // a name or a value the writer refuses
      }
      const Outcome back = Read(daa::HeaderLines() + row + "\n", {}, {});
      Require(back.states.size() == 1 && Same(back.states[0], s));
    }
  }
  return 0;
}
