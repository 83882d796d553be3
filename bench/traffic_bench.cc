// Decoding throughput of each wire format (bytes of input per second, one core), against the
// least any decoder of the format must do: one checksum pass over the bytes (GDL90, MAVLink),
// one newline search (OpenSky).
#include <heliguard/traffic/gdl90.h>
#include <heliguard/traffic/mavlink.h>
#include <heliguard/traffic/opensky.h>
#include <heliguard/traffic/traffic_log.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>

namespace {

namespace ht = heliguard::traffic;

// 50 aircraft around Munich, 1 Hz for 400 s: 20,000 reports with every field set.
const std::vector<ht::TrafficRecord>& Records() {
  static const std::vector<ht::TrafficRecord> records = [] {
    std::vector<ht::TrafficRecord> out;
    for (int k = 0; k < 400; ++k) {
      for (int a = 0; a < 50; ++a) {
        ht::TrafficRecord r;
        r.time_s = 1700000000.0 + k;
        r.address = 0x3C0000 + static_cast<std::uint32_t>(a);
        r.callsign = "DLH" + std::to_string(100 + a);
        r.latitude_deg = 48.35 + 0.01 * a + 1e-4 * k;
        r.longitude_deg = 11.78 - 0.005 * a + 2e-4 * k;
        r.altitude_m = 300.0 + 20.0 * a + 0.5 * k;
        r.ground_speed_mps = 60.0 + a;
        r.track_deg = std::fmod(10.0 * a + 0.2 * k, 360.0);
        r.vertical_rate_mps = 2.5;
        out.push_back(r);
      }
    }
    return out;
  }();
  return records;
}

const std::vector<std::uint8_t>& Bytes(ht::Format f) {
  static const std::vector<std::uint8_t> gdl90 = ht::EncodeTraffic(Records(), ht::Format::kGdl90);
  static const std::vector<std::uint8_t> mavlink = ht::EncodeTraffic(Records(), ht::Format::kMavlink);
  static const std::vector<std::uint8_t> opensky = ht::EncodeTraffic(Records(), ht::Format::kOpenSky);
  return f == ht::Format::kGdl90 ? gdl90 : f == ht::Format::kMavlink ? mavlink : opensky;
}

void Finish(benchmark::State& state, std::size_t bytes, std::size_t reports) {
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * reports));
}

void BM_Gdl90Decoder(benchmark::State& state) {
  const auto& bytes = Bytes(ht::Format::kGdl90);
  std::size_t reports = 0;
  for (auto _ : state) {
    ht::gdl90::Decoder d;
    d.Feed(bytes);
    d.Finish();
    reports = d.TakeTraffic().size();
    benchmark::DoNotOptimize(reports);
  }
  Finish(state, bytes.size(), reports);
}
BENCHMARK(BM_Gdl90Decoder);

void BM_MavlinkDecoder(benchmark::State& state) {
  const auto& bytes = Bytes(ht::Format::kMavlink);
  std::size_t reports = 0;
  for (auto _ : state) {
    ht::mavlink::Decoder d;
    d.Feed(bytes);
    d.Finish();
    reports = d.TakeVehicles().size();
    benchmark::DoNotOptimize(reports);
  }
  Finish(state, bytes.size(), reports);
}
BENCHMARK(BM_MavlinkDecoder);

void BM_OpenSkyReader(benchmark::State& state) {
  const auto& bytes = Bytes(ht::Format::kOpenSky);
  std::size_t reports = 0;
  for (auto _ : state) {
    ht::opensky::Reader r;
    r.Feed(bytes);
    r.Finish();
    reports = r.TakeStates().size();
    benchmark::DoNotOptimize(reports);
  }
  Finish(state, bytes.size(), reports);
}
BENCHMARK(BM_OpenSkyReader);

// The whole path to common records (what encounter and adsb_dump use).
void BM_DecodeTraffic(benchmark::State& state) {
  constexpr ht::Format kFormats[] = {ht::Format::kGdl90, ht::Format::kMavlink, ht::Format::kOpenSky};
  const ht::Format format = kFormats[state.range(0)];
  const auto& bytes = Bytes(format);
  std::size_t reports = 0;
  for (auto _ : state) {
    reports = ht::DecodeTraffic(bytes, format).records.size();
    benchmark::DoNotOptimize(reports);
  }
  state.SetLabel(ht::FormatName(format));
  Finish(state, bytes.size(), reports);
}
BENCHMARK(BM_DecodeTraffic)->Arg(0)->Arg(1)->Arg(2);  // gdl90, mavlink, opensky

// Baselines: a checksum pass over the bytes (each decoder checks every frame byte once) ...
void BM_BaselineGdl90Crc(benchmark::State& state) {
  const auto& bytes = Bytes(ht::Format::kGdl90);
  for (auto _ : state) benchmark::DoNotOptimize(ht::gdl90::Crc(bytes));
  Finish(state, bytes.size(), Records().size());
}
BENCHMARK(BM_BaselineGdl90Crc);

void BM_BaselineMavlinkCrc(benchmark::State& state) {
  const auto& bytes = Bytes(ht::Format::kMavlink);
  for (auto _ : state) benchmark::DoNotOptimize(ht::mavlink::Crc(bytes));
  Finish(state, bytes.size(), Records().size());
}
BENCHMARK(BM_BaselineMavlinkCrc);

// ... and a line count for the CSV.
void BM_BaselineCsvLines(benchmark::State& state) {
  const auto& bytes = Bytes(ht::Format::kOpenSky);
  for (auto _ : state) {
    std::size_t lines = 0;
    for (const std::uint8_t* p = bytes.data(); (p = static_cast<const std::uint8_t*>(
                                                    std::memchr(p, '\n', static_cast<std::size_t>(bytes.data() + bytes.size() - p))));
         ++p) {
      ++lines;
    }
    benchmark::DoNotOptimize(lines);
  }
  Finish(state, bytes.size(), Records().size());
}
BENCHMARK(BM_BaselineCsvLines);

}  // namespace

BENCHMARK_MAIN();
