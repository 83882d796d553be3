// heliguard_daa: the detect-and-avoid service for a companion computer beside the autopilot.
//
//   heliguard_daa CONFIG.toml [--log FILE] [--duration S]
//
// Hears traffic (GDL90 from a receiver, ADSB_VEHICLE from the autopilot) and the ownship (the
// autopilot's GLOBAL_POSITION_INT, LOCAL_POSITION_NED and ATTITUDE, or the receiver's Ownship
// Report) over UDP; flies the simulation's safety logic on them (heliguard::live::DetectAndAvoid);
// sends the autopilot its HEARTBEAT, a COLLISION for each threat and, while avoiding, the
// acceleration setpoint. Writes a JSON-lines log (stdout unless --log) of every mode change and
// fail-safe, and a status line each status period. SIGINT or SIGTERM stops it, the log flushed.
// Exit status: 0 after a stop, 2 for a configuration or command-line error, 1 for another error.
#include <heliguard/service/config.h>

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <system_error>

namespace {

std::atomic<bool> stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler may only touch a lock-free atomic");

extern "C" void OnSignal(int /*signal*/) { stop_requested.store(true); }

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("heliguard_daa: the detect-and-avoid service beside an autopilot (ADS-B In over UDP, MAVLink 2)");
  std::string config, log_path;
  double duration = 0.0;
  app.add_option("CONFIG", config,
                 "the service's TOML configuration (service/daa.toml is an example; "
                 "service/include/heliguard/service/config.h lists every key)")
      ->required();
  app.add_option("--log", log_path, "JSON-lines log file, appended to; default: stdout");
  app.add_option("--duration", duration, "stop after this many seconds (> 0); default: run until SIGINT or SIGTERM")
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    const heliguard::live::ServiceParams params = heliguard::service::LoadConfig(config);
    std::unique_ptr<std::FILE, FileCloser> file;
    if (!log_path.empty()) {
      file.reset(std::fopen(log_path.c_str(), "a"));
      if (!file) {
        std::fprintf(stderr, "heliguard_daa: --log %s: cannot be opened for appending\n", log_path.c_str());
        return 2;
      }
    }
    heliguard::live::Service service(params, file ? file.get() : stdout);
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    service.Run(stop_requested, duration > 0.0 ? std::optional<double>(duration) : std::nullopt);
    return 0;
  } catch (const heliguard::service::ConfigError& e) {
    std::fprintf(stderr, "heliguard_daa: %s\n", e.what());
    return 2;
  } catch (const std::system_error& e) {
    std::fprintf(stderr, "heliguard_daa: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "heliguard_daa: %s\n", e.what());
    return 1;
  }
}
