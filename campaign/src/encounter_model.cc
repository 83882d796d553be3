// The encounter-model parameter file and the track sampler.
#include <heliguard/campaign/encounter_model.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <numbers>
#include <sstream>

namespace heliguard::campaign {
namespace {

struct Line {
  int number = 0;
  std::string_view text;
};

struct Section {
  int header_line = 0;
  std::vector<Line> lines;
};

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

class Parser {
 public:
  Parser(std::string_view text, std::string source) : source_(std::move(source)) {
    int number = 0;
    std::string current;
    while (!text.empty()) {
      const std::size_t end = text.find('\n');
      std::string_view line = text.substr(0, end);
      text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
      ++number;
      line = Trim(line);
      if (line.empty()) continue;
      if (line.front() == '#') {
        current = std::string(Trim(line.substr(1)));
        if (!kKnown.count(current)) Fail(number, "unknown section '" + current + "'");
        if (sections_.count(current)) Fail(number, "section '" + current + "' appears twice");
        sections_[current].header_line = number;
        continue;
      }
      if (current.empty()) Fail(number, "data before the first '# section' line");
      sections_[current].lines.push_back({number, line});
    }
    last_line_ = number;
  }

  [[noreturn]] void Fail(int line, const std::string& why) const {
    throw ModelError(source_ + ":" + std::to_string(line) + ": " + why);
  }

  const Section& Get(const std::string& name) const {
    const auto it = sections_.find(name);
    if (it == sections_.end()) Fail(last_line_, "missing section '" + name + "'");
    if (it->second.lines.empty()) Fail(it->second.header_line, "section '" + name + "' is empty");
    return it->second;
  }

  std::vector<double> Numbers(const Line& line, const std::string& what) const {
    std::vector<double> out;
    std::string_view rest = line.text;
    while (true) {
      rest = Trim(rest);
      if (rest.empty()) break;
      std::size_t end = 0;
      while (end < rest.size() && !std::isspace(static_cast<unsigned char>(rest[end]))) ++end;
      const std::string_view token = rest.substr(0, end);
      double v = 0.0;
      const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
      if (ec != std::errc() || ptr != token.data() + token.size() || !std::isfinite(v)) {
        Fail(line.number, what + ": '" + std::string(token) + "' is not a finite number");
      }
      out.push_back(v);
      rest.remove_prefix(end);
    }
    return out;
  }

  BayesianNetwork Network(const std::string& suffix, int sampled_from) const {
    BayesianNetwork net;
    const Section& labels = Get("labels_" + suffix);
    if (labels.lines.size() != 1) Fail(labels.lines[1].number, "labels_" + suffix + " must be one line");
    std::string_view rest = labels.lines[0].text;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      std::string_view label = Trim(rest.substr(0, comma));
      if (label.size() >= 2 && label.front() == '"' && label.back() == '"') label = label.substr(1, label.size() - 2);
      if (label.empty()) Fail(labels.lines[0].number, "an empty label");
      net.labels.emplace_back(label);
      rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    }
    const int n = net.size();
    const Section& g = Get("G_" + suffix);
    if (static_cast<int>(g.lines.size()) != n) {
      Fail(g.header_line, "G_" + suffix + " has " + std::to_string(g.lines.size()) + " rows, the labels need " +
                              std::to_string(n));
    }
    net.parents.assign(static_cast<std::size_t>(n), {});
    for (int i = 0; i < n; ++i) {
      const std::vector<double> row = Numbers(g.lines[static_cast<std::size_t>(i)], "G_" + suffix);
      if (static_cast<int>(row.size()) != n) {
        Fail(g.lines[static_cast<std::size_t>(i)].number,
             "G_" + suffix + " row has " + std::to_string(row.size()) + " entries, expected " + std::to_string(n));
      }
      for (int j = 0; j < n; ++j) {
        const double e = row[static_cast<std::size_t>(j)];
        if (e != 0.0 && e != 1.0) Fail(g.lines[static_cast<std::size_t>(i)].number, "G_" + suffix + " entries must be 0 or 1");
        if (e == 1.0) net.parents[static_cast<std::size_t>(j)].push_back(i);  // G(i, j) = 1: i is a parent of j
      }
    }
    // Kahn's algorithm, taking the lowest ready index first.
    std::vector<int> indegree(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) indegree[static_cast<std::size_t>(j)] = static_cast<int>(net.parents[static_cast<std::size_t>(j)].size());
    for (int placed = 0; placed < n; ++placed) {
      int next = -1;
      for (int j = 0; j < n && next < 0; ++j) {
        if (indegree[static_cast<std::size_t>(j)] == 0) next = j;
      }
      if (next < 0) Fail(g.header_line, "G_" + suffix + " has a cycle");
      net.order.push_back(next);
      indegree[static_cast<std::size_t>(next)] = -1;
      for (int j = 0; j < n; ++j) {
        const auto& p = net.parents[static_cast<std::size_t>(j)];
        if (std::find(p.begin(), p.end(), next) != p.end()) --indegree[static_cast<std::size_t>(j)];
      }
    }
    const Section& r = Get("r_" + suffix);
    const std::vector<double> bins = Numbers(r.lines[0], "r_" + suffix);
    if (r.lines.size() != 1 || static_cast<int>(bins.size()) != n) {
      Fail(r.lines[0].number, "r_" + suffix + " must be one line of " + std::to_string(n) + " bin counts");
    }
    for (double b : bins) {
      if (b < 1.0 || b != std::floor(b) || b > 1e6) Fail(r.lines[0].number, "r_" + suffix + " bin counts must be integers >= 1");
      net.bins.push_back(static_cast<int>(b));
    }
    // Counts: one block per sampled variable (index >= sampled_from), in index order.
    const Section& counts = Get("N_" + suffix);
    std::vector<double> all;
    for (const Line& line : counts.lines) {
      const std::vector<double> v = Numbers(line, "N_" + suffix);
      all.insert(all.end(), v.begin(), v.end());
    }
    std::size_t at = 0;
    net.counts.assign(static_cast<std::size_t>(n), {});
    for (int j = sampled_from; j < n; ++j) {
      std::size_t size = static_cast<std::size_t>(net.bins[static_cast<std::size_t>(j)]);
      for (int p : net.parents[static_cast<std::size_t>(j)]) size *= static_cast<std::size_t>(net.bins[static_cast<std::size_t>(p)]);
      if (at + size > all.size()) {
        Fail(counts.header_line, "N_" + suffix + " has " + std::to_string(all.size()) + " counts, the network needs more (" +
                                     "variable '" + net.labels[static_cast<std::size_t>(j)] + "' alone needs " + std::to_string(size) + ")");
      }
      net.counts[static_cast<std::size_t>(j)].assign(all.begin() + static_cast<std::ptrdiff_t>(at),
                                                     all.begin() + static_cast<std::ptrdiff_t>(at + size));
      at += size;
    }
    if (at != all.size()) {
      Fail(counts.header_line, "N_" + suffix + " has " + std::to_string(all.size()) + " counts, the network needs " +
                                   std::to_string(at));
    }
    for (double c : all) {
      if (c < 0.0) Fail(counts.header_line, "N_" + suffix + " has a negative count");
    }
    return net;
  }

  const std::string& source() const { return source_; }

 private:
  inline static const std::set<std::string> kKnown = {
      "labels_initial", "G_initial", "r_initial", "N_initial", "labels_transition", "G_transition",
      "r_transition",   "N_transition", "boundaries", "resample_rates"};
  std::string source_;
  std::map<std::string, Section> sections_;
  int last_line_ = 0;
};

}  // namespace

int BayesianNetwork::Find(std::string_view label) const {
  for (int i = 0; i < size(); ++i) {
    if (labels[static_cast<std::size_t>(i)] == label) return i;
  }
  return -1;
}

long BayesianNetwork::Configuration(int j, const std::vector<int>& values) const {
  long config = 0, stride = 1;
  for (int p : parents[static_cast<std::size_t>(j)]) {
    config += stride * values[static_cast<std::size_t>(p)];
    stride *= bins[static_cast<std::size_t>(p)];
  }
  return config;
}

int BayesianNetwork::Sample(int j, const std::vector<int>& values, dynamics::GaussianNoise& rng) const {
  const int r = bins[static_cast<std::size_t>(j)];
  const double* column = counts[static_cast<std::size_t>(j)].data() + Configuration(j, values) * r;
  double total = 0.0;
  for (int k = 0; k < r; ++k) total += column[k];
  const double u = rng.Uniform();
  if (total <= 0.0) return std::min(r - 1, static_cast<int>(u * r));
  double threshold = u * total, sum = 0.0;
  for (int k = 0; k < r; ++k) {
    sum += column[k];
    if (threshold < sum) return k;
  }
  return r - 1;  // rounding at the top end
}

EncounterModel EncounterModel::Parse(std::string_view text, const std::string& source) {
  const Parser p(text, source);
  EncounterModel m;
  m.initial_ = p.Network("initial", 0);
  const int n = m.initial_.size();
  // The transition network's first n variables are the current state (not sampled).
  const Section& tl = p.Get("labels_transition");
  m.transition_ = p.Network("transition", n);
  const BayesianNetwork& t = m.transition_;
  if (t.size() <= n) p.Fail(tl.lines[0].number, "the transition network has no variable to sample");
  for (int i = 0; i < n; ++i) {
    const std::string& label = t.labels[static_cast<std::size_t>(i)];
    const std::string& want = m.initial_.labels[static_cast<std::size_t>(i)];
    if (label != want && label != want + "(t)") {
      p.Fail(tl.lines[0].number, "transition variable " + std::to_string(i + 1) + " is '" + label +
                                     "', expected the initial network's '" + want + "' (or '" + want + "(t)')");
    }
    if (t.bins[static_cast<std::size_t>(i)] != m.initial_.bins[static_cast<std::size_t>(i)]) {
      p.Fail(tl.lines[0].number, "transition variable '" + label + "' has other bins than in the initial network");
    }
  }
  for (int j = n; j < t.size(); ++j) {
    const std::string& label = t.labels[static_cast<std::size_t>(j)];
    const std::size_t at = label.rfind("(t+1)");
    const int current = at == std::string::npos ? -1 : t.Find(label.substr(0, at) + "(t)");
    if (current < 0 || current >= n) {
      p.Fail(tl.lines[0].number, "transition variable '" + label + "' has no '(t)' counterpart");
    }
    if (t.bins[static_cast<std::size_t>(j)] != t.bins[static_cast<std::size_t>(current)]) {
      p.Fail(tl.lines[0].number, "'" + label + "' and its '(t)' variable have different bins");
    }
    m.steps_.push_back({j, current, current});
  }
  // Sampled in the network's topological order, in case a "(t+1)" variable has another as a parent.
  std::stable_sort(m.steps_.begin(), m.steps_.end(), [&t](const Step& a, const Step& b) {
    const auto pos = [&t](int v) { return std::find(t.order.begin(), t.order.end(), v) - t.order.begin(); };
    return pos(a.next) < pos(b.next);
  });
  const Section& b = p.Get("boundaries");
  if (static_cast<int>(b.lines.size()) != n) {
    p.Fail(b.header_line, "boundaries has " + std::to_string(b.lines.size()) + " lines, expected one per initial variable (" +
                              std::to_string(n) + ")");
  }
  for (int i = 0; i < n; ++i) {
    const Line& line = b.lines[static_cast<std::size_t>(i)];
    if (line.text == "*") {
      m.boundaries_.emplace_back();
      continue;
    }
    std::vector<double> edges = p.Numbers(line, "boundaries");
    if (static_cast<int>(edges.size()) != m.initial_.bins[static_cast<std::size_t>(i)] + 1) {
      p.Fail(line.number, "variable '" + m.initial_.labels[static_cast<std::size_t>(i)] + "' has " +
                              std::to_string(m.initial_.bins[static_cast<std::size_t>(i)]) + " bins, so " +
                              std::to_string(m.initial_.bins[static_cast<std::size_t>(i)] + 1) + " boundaries, not " +
                              std::to_string(edges.size()));
    }
    for (std::size_t k = 1; k < edges.size(); ++k) {
      if (!(edges[k] > edges[k - 1])) p.Fail(line.number, "boundaries must increase");
    }
    m.boundaries_.push_back(std::move(edges));
  }
  const Section& rr = p.Get("resample_rates");
  m.resample_rates_ = p.Numbers(rr.lines[0], "resample_rates");
  if (rr.lines.size() != 1 || static_cast<int>(m.resample_rates_.size()) != n) {
    p.Fail(rr.lines[0].number, "resample_rates must be one line of " + std::to_string(n) + " probabilities");
  }
  for (double r : m.resample_rates_) {
    if (!(r >= 0.0 && r <= 1.0)) p.Fail(rr.lines[0].number, "resample rates must be in [0, 1]");
  }
  const Line& labels = p.Get("labels_initial").lines[0];
  auto need = [&](const char* label, int& index) {
    index = m.initial_.Find(label);
    if (index < 0) p.Fail(labels.number, std::string("the initial network has no '") + label + "' variable");
    if (m.boundaries_[static_cast<std::size_t>(index)].empty()) {
      p.Fail(labels.number, std::string("variable '") + label + "' needs boundaries (it is continuous)");
    }
  };
  need("L", m.altitude_);
  need("v", m.speed_);
  need("\\dot v", m.acceleration_);
  need("\\dot h", m.vertical_);
  need("\\dot \\psi", m.turn_);
  return m;
}

EncounterModel EncounterModel::Load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path.string());
}

double EncounterModel::Dediscretize(int i, int bin, dynamics::GaussianNoise& rng) const {
  const std::vector<double>& edges = boundaries_[static_cast<std::size_t>(i)];
  if (edges.empty()) return bin;
  const double lo = edges[static_cast<std::size_t>(bin)], hi = edges[static_cast<std::size_t>(bin) + 1];
  if (edges.size() > 2 && lo < 0.0 && hi > 0.0) return 0.0;
  return lo + (hi - lo) * rng.Uniform();
}

SampledTrack EncounterModel::SampleTrack(double duration, dynamics::GaussianNoise& rng, double max_speed_kt) const {
  constexpr double kKnot = 1852.0 / 3600.0, kFoot = 0.3048, kDeg = std::numbers::pi / 180.0;
  const int steps = std::max(1, static_cast<int>(std::ceil(duration)));
  const int n = initial_.size();
  for (int attempt = 1; attempt <= 1000; ++attempt) {
    std::vector<int> bins(static_cast<std::size_t>(n));
    for (int i : initial_.order) bins[static_cast<std::size_t>(i)] = initial_.Sample(i, bins, rng);
    std::vector<double> value(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) value[static_cast<std::size_t>(i)] = Dediscretize(i, bins[static_cast<std::size_t>(i)], rng);
    SampledTrack s;
    s.attempts = attempt;
    double north = 0.0, east = 0.0, up = value[static_cast<std::size_t>(altitude_)] * kFoot;
    double speed_kt = value[static_cast<std::size_t>(speed_)], heading = 0.0;
    std::vector<int> state = bins;  // the transition network's current variables
    state.resize(static_cast<std::size_t>(transition_.size()));
    bool ok = true;
    for (int k = 0; k <= steps && ok; ++k) {
      if (!(speed_kt > 0.0 && speed_kt < max_speed_kt)) {
        ok = false;
        break;
      }
      s.north_m.push_back(north);
      s.east_m.push_back(east);
      s.up_m.push_back(up);
      s.speed_mps.push_back(speed_kt * kKnot);
      s.heading_rad.push_back(heading);
      const double vdot = value[static_cast<std::size_t>(acceleration_)], hdot = value[static_cast<std::size_t>(vertical_)],
                   turn = value[static_cast<std::size_t>(turn_)];
      s.acceleration_kts.push_back(vdot);
      s.vertical_rate_fpm.push_back(hdot);
      s.turn_rate_dps.push_back(turn);
      // Explicit Euler over 1 s, as the model's sample2track.
      north += speed_kt * kKnot * std::cos(heading);
      east += speed_kt * kKnot * std::sin(heading);
      up += hdot / 60.0 * kFoot;
      speed_kt += vdot;
      heading += turn * kDeg;
      // The next second's rates.
      for (const Step& st : steps_) state[static_cast<std::size_t>(st.next)] = transition_.Sample(st.next, state, rng);
      for (const Step& st : steps_) {
        const int old_bin = state[static_cast<std::size_t>(st.current)], new_bin = state[static_cast<std::size_t>(st.next)];
        double& v = value[static_cast<std::size_t>(st.initial)];
        if (new_bin != old_bin || rng.Uniform() < resample_rates_[static_cast<std::size_t>(st.initial)]) {
          v = Dediscretize(st.initial, new_bin, rng);
        }
        state[static_cast<std::size_t>(st.current)] = new_bin;
      }
    }
    if (ok) return s;
  }
  throw std::runtime_error("EncounterModel::SampleTrack: no sample with a speed in (0, " + std::to_string(max_speed_kt) +
                           ") kt in 1000 attempts");
}

}  // namespace heliguard::campaign
