// Monte Carlo safety campaigns: many encounters, each a pure function of (seed, index), flown
// with the full 6-DOF hybrid controller, on threads and (when started by mpirun) MPI ranks.
//
//   campaign --encounters N [--model assumption|rotorcraft] [--out DIR] [--seed S] [--threads T]
//            [--wcert-table FILE.json | --kinematic] [--paper-maneuver] [--model-file FILE]
//            [--ranges "name=lo,hi;..."]
//   campaign --replay I [--out DIR] ...   (the same flags: reruns encounter I with full outputs)
//
// DIR (out/campaign) gets results.csv (one row per encounter, appended as they finish, in any
// order; a killed campaign resumes from it), campaign.json (what the campaign is, checked on
// resume), encounters.csv (the rows by index), summary.json, and PNG plots with their CSV:
// min_separation.png, violations.png, navigation_delay.png. The maneuver compensates drag and
// the reaction time comes from the flight-condition table in campaign/data/wcert unless
// --wcert-table names another; with --paper-maneuver (and no --wcert-table) the campaign
// computes the paper's RI + drag table (at rest) for its grid into DIR once (wcert_table.json).
#include <heliguard/campaign/campaign.h>
#include <heliguard/campaign/statistics.h>
#include <heliguard/safety/wcert_table.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <unistd.h>

#ifdef HELIGUARD_HAVE_MPI
#include <mpi.h>
#endif

#include "support/cli.h"
#include "support/encounter_outputs.h"
#include "support/output.h"

namespace {

namespace hc = heliguard::campaign;
namespace hs = heliguard::safety;
namespace ex = heliguard::examples;
namespace fs = std::filesystem;

// ---- ranks ------------------------------------------------------------------------------------

// The MPI world, or a world of one when the program was not started by an MPI launcher.
class World {
 public:
  World(int& argc, char**& argv) {
#ifdef HELIGUARD_HAVE_MPI
    if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK")) {
      int provided = 0;
      MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
      MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
      MPI_Comm_size(MPI_COMM_WORLD, &size_);
      mpi_ = true;
    }
#else
    (void)argc;
    (void)argv;
    if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK")) {
      // Every process would be a whole campaign of its own, writing the same files.
      std::fprintf(stderr, "campaign: started by an MPI launcher, but built without MPI (install libopenmpi-dev and rebuild)\n");
      std::exit(2);
    }
#endif
  }
  ~World() {
#ifdef HELIGUARD_HAVE_MPI
    if (mpi_) MPI_Finalize();
#endif
  }
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool mpi() const { return mpi_; }

  // A stop from one rank stops all (an error on rank 0 must not leave the others waiting).
  [[noreturn]] void Abort(int code) const {
#ifdef HELIGUARD_HAVE_MPI
    if (mpi_ && size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
    std::exit(code);
  }

  void Barrier() const {
#ifdef HELIGUARD_HAVE_MPI
    if (mpi_) MPI_Barrier(MPI_COMM_WORLD);
#endif
  }

  // Rank 0's list of encounters to fly, to every rank.
  void Broadcast(std::vector<long>& todo) const {
#ifdef HELIGUARD_HAVE_MPI
    if (!mpi_ || size_ == 1) return;
    long n = static_cast<long>(todo.size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    todo.resize(static_cast<std::size_t>(n));
    MPI_Bcast(todo.data(), static_cast<int>(n), MPI_LONG, 0, MPI_COMM_WORLD);
#else
    (void)todo;
#endif
  }

  // Rows travel to rank 0 as text (tag 1); an empty message (tag 2) says a rank is done.
  void Send(const std::string& row) const {
#ifdef HELIGUARD_HAVE_MPI
    MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, row.empty() ? 2 : 1, MPI_COMM_WORLD);
#else
    (void)row;
#endif
  }
  // A row from another rank if one is waiting ("" and done_ranks += 1 for a done message).
  bool Receive(std::string& row, int& done_ranks) const {
#ifdef HELIGUARD_HAVE_MPI
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) return false;
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    row.assign(static_cast<std::size_t>(count), '\0');
    MPI_Recv(row.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (status.MPI_TAG == 2) ++done_ranks;
    return true;
#else
    (void)row;
    (void)done_ranks;
    return false;
#endif
  }

 private:
  int rank_ = 0, size_ = 1;
  bool mpi_ = false;
};

// ---- the campaign's definition ------------------------------------------------------------------

struct Setup {
  hc::CampaignParams params;
  std::string identity;  // what must match to resume
  std::string wcert_source;
};

// FNV-1a of a file's bytes, in hex: what a campaign depends on, by content, not by name.
std::string ContentHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot be read");
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::istreambuf_iterator<char> c(in), end; c != end; ++c) {
    h = (h ^ static_cast<unsigned char>(*c)) * 0x100000001b3ull;
  }
  char text[20];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

// --ranges "name=lo,hi;name=lo,hi": overrides of CampaignParams' ranges. Returns every range
// as it then is, for the campaign's identity.
std::string ApplyRanges(const std::string& text, hc::CampaignParams& p) {
  const std::vector<std::pair<const char*, hc::Range*>> known = {
      {"helicopter_speed", &p.helicopter_speed}, {"relative_course", &p.relative_course},
      {"miss_distance", &p.miss_distance},       {"cpa_time", &p.cpa_time},
      {"quad_speed", &p.quad_speed},             {"latency", &p.latency},
      {"position_sigma", &p.position_sigma},     {"wind_speed", &p.wind_speed},
      {"max_acceleration", &p.max_acceleration}};
  std::vector<hc::Range*> seen;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find(';', at), text.size());
    const std::string item = text.substr(at, end - at);
    at = end + 1;
    if (item.empty()) continue;
    const std::size_t eq = item.find('='), comma = item.find(',');
    hc::Range* target = nullptr;
    for (const auto& [name, range] : known) {
      if (eq != std::string::npos && item.compare(0, eq, name) == 0 && eq == std::strlen(name)) target = range;
    }
    char* stop = nullptr;
    const bool shaped = eq != std::string::npos && comma != std::string::npos && comma > eq + 1 && comma + 1 < item.size();
    const double lo = shaped ? std::strtod(item.c_str() + eq + 1, &stop) : NAN;
    const bool lo_ok = shaped && stop == item.c_str() + comma;
    const double hi = lo_ok ? std::strtod(item.c_str() + comma + 1, &stop) : NAN;
    if (target != nullptr && std::find(seen.begin(), seen.end(), target) != seen.end()) {
      throw ex::UsageError("--ranges: '" + item.substr(0, eq) + "' is given twice");
    }
    seen.push_back(target);
    if (target == nullptr || !lo_ok || stop != item.c_str() + item.size() || !std::isfinite(lo) || !std::isfinite(hi)) {
      std::string names;
      for (const auto& [name, range] : known) names += std::string(names.empty() ? "" : ", ") + name;
      throw ex::UsageError("--ranges: '" + item + "' must be NAME=LO,HI with NAME one of " + names);
    }
    *target = {lo, hi};
  }
  std::string all;
  char number[64];
  for (const auto& [name, range] : known) {
    std::snprintf(number, sizeof number, "=%.17g,%.17g ", range->lo, range->hi);
    all += name + std::string(number);
  }
  return all;
}

Setup MakeSetup(const ex::CommandLine& cli, const fs::path& out, const World& world) {
  Setup s;
  hc::CampaignParams& p = s.params;
  p.model = hc::ParseModel(cli.String("model"));
  p.seed = static_cast<std::uint64_t>(cli.Integer("seed", 0, 1 << 30));
  p.kinematic = cli.Switch("kinematic");
  p.compensate_drag = !cli.Switch("paper-maneuver");
  const std::string ranges = ApplyRanges(cli.String("ranges"), p);
  std::string model_file;
  if (p.model == hc::ModelKind::kRotorcraft) {
    model_file = cli.String("model-file");
    p.rotorcraft = std::make_shared<const hc::EncounterModel>(hc::EncounterModel::Load(model_file));
  }
  if (p.kinematic) {
    if (!cli.String("wcert-table").empty()) throw ex::UsageError("--kinematic and --wcert-table exclude each other");
    s.wcert_source = "none: the purely kinematic boundary (WCERT 0, no inflation)";
  } else if (!cli.String("wcert-table").empty() || p.compensate_drag) {
    // The drag-compensating maneuver: the flight-condition table shipped in campaign/data/wcert
    // (or the one named).
    const std::string table = cli.String("wcert-table").empty() ? HELIGUARD_DEFAULT_WCERT_TABLE : cli.String("wcert-table");
    p.wcert_table = std::make_shared<const hs::WcertTable>(hs::WcertTable::Read(table));
    s.wcert_source = table;
  } else {
    // The paper's maneuver and its table (RI + drag, at rest, head-on) over the campaign's
    // range of a_max and closing speeds, computed once into DIR. It says nothing of cruise: the
    // campaign flies it at the air speed 0 it covers.
    const fs::path json = out / "wcert_table.json";
    if (world.rank() == 0 && !fs::exists(json)) {
      hs::WcertGrid grid;
      grid.v_min = 5.0;
      grid.v_max = 115.0;
      std::fprintf(stderr, "campaign: computing the WCERT table (RI + drag, a_max 5..15, v 5..115 m/s) into %s\n",
                   json.string().c_str());
      const hs::WcertTable t = hs::ComputeWcertTable(hs::WcertConfiguration::kRotationalInertiaDrag, grid, 0.05, 0.0,
                                                     static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
      t.Write(out / "wcert_table.csv.partial", out / "wcert_table.json.partial", "wcert_table.csv");
      fs::rename(out / "wcert_table.csv.partial", out / "wcert_table.csv");
      fs::rename(out / "wcert_table.json.partial", json);
    }
    world.Barrier();
    p.wcert_table = std::make_shared<const hs::WcertTable>(hs::WcertTable::Read(json));
    s.wcert_source = json.string();
  }
  p.Validate();
  std::ostringstream id;
  char settings[256];
  std::snprintf(settings, sizeof settings,
                "; inflation max(%.17g m, %.17g sigma); GPS correlation %.17g s; step %.17g s", p.inflation,
                p.inflation_sigmas, p.gps_correlation_time, p.step);
  id << "heliguard campaign v3; model " << hc::ModelName(p.model)
     << (model_file.empty() ? "" : " (file content " + ContentHash(model_file) + ")") << "; seed " << p.seed << "; "
     << (p.kinematic ? "kinematic" : "wcert table content " + ContentHash(s.wcert_source))
     << (p.compensate_drag ? "; drag-compensating maneuver" : "; the paper's maneuver") << settings << "; ranges "
     << ranges;
  s.identity = id.str();
  return s;
}

// campaign.json: written on the first run, compared on every later one.
void CheckIdentity(const fs::path& out, const std::string& identity) {
  const fs::path file = out / "campaign.json";
  const std::string line = "{\"identity\": \"" + ex::JsonEscape(identity) + "\"}";
  if (fs::exists(file)) {
    std::ifstream in(file);
    std::string existing;
    std::getline(in, existing);
    if (existing != line) {
      throw std::invalid_argument(file.string() + " describes another campaign:\n  " + existing + "\nthis one is:\n  " +
                                  line + "\nuse another --out, or the same flags");
    }
    return;
  }
  std::ofstream(file.string() + ".partial") << line << '\n';
  fs::rename(file.string() + ".partial", file);
}

// ---- results.csv ------------------------------------------------------------------------------

// Reads the rows already flown. A last line cut off by a kill (no newline, or not a whole row)
// is dropped from the file, so that its encounter is flown again; a bad line elsewhere, or a
// header that is not ours, is an error naming the line.
std::map<long, hc::EncounterRow> ReadResults(const fs::path& file, bool repair) {
  std::map<long, hc::EncounterRow> rows;
  if (!fs::exists(file)) return rows;
  std::ifstream in(file, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t at = 0, line_number = 0, good_end = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    ++line_number;
    const bool complete = end != std::string::npos;
    const std::string line = text.substr(at, (complete ? end : text.size()) - at);
    const std::string where = file.string() + ":" + std::to_string(line_number);
    if (line_number == 1) {
      if (!complete && hc::RowHeader().compare(0, line.size(), line) == 0) {
        // Killed while writing the header: start the file again.
        if (repair) std::ofstream(file, std::ios::trunc | std::ios::binary) << hc::RowHeader() << '\n';
        break;
      }
      if (!complete || line != hc::RowHeader()) throw std::invalid_argument(where + ": not a campaign result header");
    } else if (const auto row = complete ? hc::ParseRow(line) : std::nullopt) {
      if (!rows.emplace(row->draw.index, *row).second) {
        throw std::invalid_argument(where + ": encounter " + std::to_string(row->draw.index) + " appears twice");
      }
    } else if (complete && end + 1 < text.size()) {
      throw std::invalid_argument(where + ": not a result row");
    } else {
      // The last line, cut off: drop it, and fly that encounter again.
      if (repair) {
        std::fprintf(stderr, "campaign: %s: the last row is incomplete (a killed run); it is flown again\n", where.c_str());
        fs::resize_file(file, good_end);
      }
      break;
    }
    if (!complete) break;
    at = end + 1;
    good_end = at;
  }
  return rows;
}

// ---- progress ---------------------------------------------------------------------------------

class Progress {
 public:
  Progress(long total, long already) : total_(total), done_(already), start_done_(already) {
    tty_ = isatty(STDERR_FILENO) != 0;
    start_ = last_ = std::chrono::steady_clock::now();
  }
  void Step() {
    ++done_;
    const auto now = std::chrono::steady_clock::now();
    const bool milestone = total_ > 0 && (done_ * 10 / total_) != ((done_ - 1) * 10 / total_);
    if (done_ != total_ && (tty_ ? now - last_ < std::chrono::milliseconds(200) : !milestone)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done_ - start_done_) / elapsed : 0.0;
    const double eta = rate > 0.0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    const int width = 30;
    const int filled = total_ > 0 ? static_cast<int>(width * done_ / total_) : width;
    std::fprintf(stderr, "%s[%s%s] %ld/%ld %5.1f%%  %.1f encounters/s  ETA %dm%02ds%s", tty_ ? "\r" : "",
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done_, total_,
                 total_ > 0 ? 100.0 * done_ / total_ : 100.0, rate, static_cast<int>(eta) / 60, static_cast<int>(eta) % 60,
                 tty_ && done_ != total_ ? "" : "\n");
    std::fflush(stderr);
  }

 private:
  long total_, done_, start_done_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

// ---- flying ---------------------------------------------------------------------------------

// Flies `mine` on `threads` threads; every finished row goes to `sink` on the calling thread.
template <typename Sink>
void FlyAll(const hc::CampaignParams& params, const std::vector<long>& mine, int threads, const World& world,
            Sink&& sink, int remote_ranks) {
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<std::string> finished;
  std::string failure;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  int running = threads;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      while (!stop) {
        const std::size_t j = next++;
        if (j >= mine.size()) break;
        std::string row;
        try {
          row = hc::FormatRow(hc::Fly(hc::MakeEncounter(params, mine[j])));
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(mutex);
          if (failure.empty()) failure = "encounter " + std::to_string(mine[j]) + ": " + e.what();
          stop = true;
          break;
        }
        std::lock_guard<std::mutex> lock(mutex);
        finished.push_back(std::move(row));
        ready.notify_one();
      }
      std::lock_guard<std::mutex> lock(mutex);
      --running;
      ready.notify_one();
    });
  }
  // A failing sink (a full disk) stops the workers before the error leaves.
  struct Joiner {
    std::vector<std::thread>& pool;
    std::atomic<bool>& stop;
    ~Joiner() {
      stop = true;
      for (std::thread& t : pool) {
        if (t.joinable()) t.join();
      }
    }
  } joiner{pool, stop};
  int remote_done = 0;
  for (;;) {
    std::deque<std::string> batch;
    bool local_done = false;
    {
      std::unique_lock<std::mutex> lock(mutex);
      ready.wait_for(lock, std::chrono::milliseconds(remote_ranks > 0 ? 5 : 200),
                     [&] { return !finished.empty() || running == 0; });
      batch.swap(finished);
      local_done = running == 0 && finished.empty();
    }
    for (const std::string& row : batch) sink(row);
    std::string remote;
    while (remote_ranks > 0 && world.Receive(remote, remote_done)) {
      if (!remote.empty()) sink(remote);
    }
    if (local_done && remote_done == remote_ranks) break;
  }
  for (std::thread& t : pool) t.join();
  std::lock_guard<std::mutex> lock(mutex);
  if (!failure.empty()) throw std::runtime_error(failure);
}

// ---- outputs ---------------------------------------------------------------------------------

void WriteOutputs(const fs::path& dir, const Setup& setup, const std::vector<hc::EncounterRow>& rows) {
  const hc::Summary s = hc::Summarize(rows);
  ex::OutputDir out(dir);
  std::ofstream& csv = out.Open("encounters.csv");
  csv << hc::RowHeader() << '\n';
  for (const hc::EncounterRow& r : rows) csv << hc::FormatRow(r) << '\n';
  std::ofstream& js = out.Open("summary.json");
  char text[256];
  auto num = [&text](double v) {
    std::snprintf(text, sizeof text, "%.9g", v);
    return std::string(text);
  };
  js << "{\n  \"campaign\": \"" << ex::JsonEscape(setup.identity) << "\",\n  \"model\": \"" << hc::ModelName(setup.params.model)
     << "\",\n  \"seed\": " << setup.params.seed << ",\n  \"wcert\": \"" << ex::JsonEscape(setup.wcert_source)
     << "\",\n  \"encounters\": " << s.encounters << ",\n  \"violations\": " << s.violations
     << ",\n  \"violation_rate\": " << num(s.violation_rate) << ",\n  \"violation_rate_ci95\": [" << num(s.rate_lower)
     << ", " << num(s.rate_upper) << "],\n  \"with_activation\": " << s.with_activation
     << ",\n  \"min_separation_m\": {\"min\": " << num(s.min_separation_min);
  for (const auto& [q, m] : s.min_separation_quantiles) js << ", \"q" << num(q) << "\": " << num(m);
  js << "},\n  \"mean_navigation_delay_s\": " << num(s.mean_navigation_delay)
     << ",\n  \"mean_navigation_delay_with_activation_s\": " << num(s.mean_navigation_delay_active)
     << ",\n  \"not_arrived\": " << s.not_arrived << "\n}\n";
  out.Commit();

  const double r_min = 20.0;
  std::ofstream& gp = out.Open("plots.gp");
  const std::string data = out.Final("encounters.csv").string();
  gp << "set datafile separator ','\nset terminal pngcairo size 900,600\nset grid\n"
     << "set output '" << out.External("min_separation.png").string() << "'\n"
     << "set title 'Minimum horizontal separation, " << s.encounters << " encounters (" << hc::ModelName(setup.params.model)
     << " model)'\nset xlabel 'minimum separation (m)'\nset ylabel 'encounters'\nbinwidth = 5\n"
     << "bin(x) = binwidth * floor(x / binwidth) + binwidth / 2.0\nset boxwidth binwidth\nset style fill solid 0.5\n"
     << "set arrow 1 from " << r_min << ", graph 0 to " << r_min << ", graph 1 nohead lw 2 lc rgb 'red'\n"
     << "set label 1 'r_min' at " << r_min + 2 << ", graph 0.95 tc rgb 'red' noenhanced\n"
     << "plot '" << data << "' skip 1 u (bin($16)):(1.0) smooth freq w boxes lc rgb '#1f77b4' notitle\n"
     << "unset arrow 1\nunset label 1\n"
     << "set output '" << out.External("violations.png").string() << "'\n"
     << "set title 'Encounters by relative course and closing speed (red: separation below r_min)' noenhanced\n"
     << "set xlabel 'relative course, helicopter minus quadrotor (deg)'\nset ylabel 'closing speed (m/s)'\n"
     << "set key outside right\n"
     << "plot '" << data << "' skip 1 u 7:10 w p pt 7 ps 0.3 lc rgb '#9fb7d0' t 'encounters'";
  // gnuplot refuses a series without a point: the empty ones are left out.
  if (s.violations > 0) gp << ", \\\n     '' skip 1 u 7:($18 > 0 ? $10 : 1/0) w p pt 7 ps 1.0 lc rgb 'red' t 'violations'";
  gp << "\nset output '" << out.External("navigation_delay.png").string() << "'\n"
     << "set title 'Navigation delay of the encounters with an activation (" << s.with_activation << ")'\n"
     << "set xlabel 'extra flight time to the waypoint (s)'\nset ylabel 'encounters'\nunset key\nbinwidth = 1\n"
     << "set boxwidth binwidth\n";
  if (s.with_activation > 0) {
    // Every row is binned (smooth freq needs defined x); only those with an activation count.
    gp << "plot '" << data << "' skip 1 u (bin($22)):($19 > 0 ? 1.0 : 0.0) smooth freq w boxes lc rgb '#2ca02c' notitle\n";
  } else {
    gp << "set label 1 'no encounter used the safety mode' at graph 0.3, graph 0.5\nplot [0:1] [0:1] -1 notitle\n";
  }
  gp.flush();
  ex::RunGnuplot(out.Pending("plots.gp"));
  out.Commit();

  std::printf("heliguard campaign: %ld encounters (%s model), WCERT from %s\n", s.encounters,
              hc::ModelName(setup.params.model), setup.wcert_source.c_str());
  std::printf("  violations %ld: rate %.3g, 95 %% Clopper-Pearson [%.3g, %.3g]\n", s.violations, s.violation_rate,
              s.rate_lower, s.rate_upper);
  std::printf("  minimum separation: min %.1f m", s.min_separation_min);
  for (const auto& [q, m] : s.min_separation_quantiles) std::printf(", q%g %.1f m", q, m);
  std::printf("\n  safety mode used in %ld encounters; mean navigation delay %.2f s (%.2f s when used)\n",
              s.with_activation, s.mean_navigation_delay, s.mean_navigation_delay_active);
  if (s.not_arrived > 0) std::printf("  %ld quadrotors did not reach their waypoint within the run\n", s.not_arrived);
  std::printf("  outputs in %s\n", dir.string().c_str());
}

// ---- main -----------------------------------------------------------------------------------

int Replay(const ex::CommandLine& cli, const Setup& setup) {
  const long index = cli.Integer("replay", 0, 2000000000);
  const hc::Encounter e = hc::MakeEncounter(setup.params, index);
  std::unique_ptr<hs::HybridController> controller;
  const hs::EncounterResult r = hs::RunScenario(e.scenario, controller, true);
  ex::OutputDir out(cli.String("out") + "/replay-" + std::to_string(index));
  ex::WriteEncounterOutputs(out, e.scenario, r, *controller);
  const hc::EncounterRow row = hc::Fly(e);
  std::printf("heliguard campaign --replay %ld (%s model, seed %llu)\n  %s\n  %s\n", index,
              hc::ModelName(setup.params.model), static_cast<unsigned long long>(setup.params.seed),
              hc::RowHeader().c_str(), hc::FormatRow(row).c_str());
  std::printf("  minimum separation %.1f m at %.2f s: %s; outputs in %s/replay-%ld\n", r.min_separation,
              r.min_separation_time, r.separation_violated ? "VIOLATED" : "kept", cli.String("out").c_str(), index);
  return 0;
}

int Run(const ex::CommandLine& cli, const World& world) {
  const fs::path out = cli.String("out");
  if (world.rank() == 0) fs::create_directories(out);
  world.Barrier();
  const Setup setup = MakeSetup(cli, out, world);
  if (!cli.String("replay").empty()) return world.rank() == 0 ? Replay(cli, setup) : 0;
  const long n = cli.Integer("encounters", 1, 2000000000);
  const int threads = cli.String("threads").empty()
                          ? (world.size() > 1 ? 1 : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())))
                          : cli.Integer("threads", 1, 256);
  const fs::path results = out / "results.csv";

  std::vector<long> todo;
  long already = 0;
  if (world.rank() == 0) {
    if (fs::exists(results) && !fs::exists(out / "campaign.json")) {
      throw std::invalid_argument(results.string() + " exists without campaign.json: not known to be this campaign's rows;"
                                  " use another --out");
    }
    CheckIdentity(out, setup.identity);
    const std::map<long, hc::EncounterRow> done = ReadResults(results, true);
    for (const auto& [i, row] : done) {
      if (row.draw.seed != hc::EncounterSeed(setup.params, i)) {
        throw std::invalid_argument(results.string() + ": the row of encounter " + std::to_string(i) +
                                    " has another seed than this campaign gives it");
      }
    }
    for (long i = 0; i < n; ++i) {
      if (!done.count(i)) todo.push_back(i);
    }
    already = n - static_cast<long>(todo.size());
    if (!fs::exists(results) || fs::file_size(results) == 0) std::ofstream(results) << hc::RowHeader() << '\n';
    if (already > 0) std::fprintf(stderr, "campaign: resuming: %ld of %ld encounters already flown\n", already, n);
  }
  world.Broadcast(todo);
  // Rank r flies every size()-th encounter of the list, from the r-th.
  std::vector<long> mine;
  for (std::size_t j = static_cast<std::size_t>(world.rank()); j < todo.size(); j += static_cast<std::size_t>(world.size())) {
    mine.push_back(todo[j]);
  }
  if (world.rank() == 0) {
    std::ofstream file(results, std::ios::app | std::ios::binary);
    Progress progress(n, already);
    FlyAll(setup.params, mine, threads, world,
           [&](const std::string& row) {
             file << row << '\n' << std::flush;  // a whole line at a time: a kill cuts at most the last
             if (!file) throw std::runtime_error("cannot write " + results.string());
             progress.Step();
           },
           world.size() - 1);
    file.close();
    std::vector<hc::EncounterRow> rows;
    for (const auto& [i, row] : ReadResults(results, false)) {
      if (i < n) rows.push_back(row);
    }
    WriteOutputs(out, setup, rows);
  } else {
    FlyAll(setup.params, mine, threads, world, [&](const std::string& row) { world.Send(row); }, 0);
    world.Send("");  // done
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  World world(argc, argv);
  ex::CommandLine cli("campaign");
  cli.AddValue("encounters", "1000", "number of encounters (indices 0 .. N-1)");
  cli.AddValue("model", "assumption", "assumption (constant-velocity helicopters) or rotorcraft (the MIT LL model)");
  cli.AddValue("out", "out/campaign", "output directory (a campaign resumes from its results.csv)");
  cli.AddValue("seed", "1", "campaign seed: encounter i is a function of (seed, i)");
  cli.AddValue("threads", "", "worker threads per rank; empty: all cores (1 per rank under MPI)");
  cli.AddValue("wcert-table", "",
               "WCERT table (.json from wcert_table); empty: the shipped flight-condition table (with "
               "--paper-maneuver: the paper's, computed for the campaign's grid into DIR)");
  cli.AddSwitch("kinematic", "the purely kinematic boundary: WCERT 0 and no inflation");
  cli.AddSwitch("paper-maneuver",
                "fly the paper's maneuver (no drag compensation) with its at-rest table, computed into DIR unless --wcert-table");
  cli.AddValue("ranges", "",
               "overrides of the drawn ranges, \"name=lo,hi;...\": helicopter_speed (10,70 m/s), relative_course "
               "(-180,180 deg), miss_distance (-100,100 m), cpa_time (15,25 s), quad_speed (5,28.3 m/s), latency "
               "(0,2 s), position_sigma (0,5 m), wind_speed (0,10 m/s), max_acceleration (5,15 m/s^2)");
  cli.AddValue("model-file", HELIGUARD_DEFAULT_MODEL_FILE, "the rotorcraft encounter model's parameter file");
  cli.AddValue("replay", "", "rerun encounter I alone with the encounter program's full outputs");
  const int code = ex::RunProgram("campaign", cli, argc, argv, [&world](const ex::CommandLine& c) { return Run(c, world); });
  if (code != 0 && world.size() > 1) world.Abort(code);
  return code;
}
