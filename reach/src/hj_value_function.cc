// Value functions: multilinear queries, and the strict file format they are kept in.
#include <heliguard/reach/hj/value_function.h>

#include <heliguard/common/hash.h>
#include <heliguard/common/validate.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

namespace heliguard::reach::hj {

namespace {

constexpr const char* kFormat = "heliguard-value-function 1";

std::uint64_t Fnv1a(const unsigned char* bytes, std::size_t count) {
  return common::Fnv1a64({reinterpret_cast<const char*>(bytes), count});
}

std::string Hex(std::uint64_t h) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

std::string Exact(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

bool HasLineBreak(const std::string& s) { return s.find_first_of("\r\n") != std::string::npos; }

// Little-endian float64, whatever the host's byte order.
void EncodeValues(const std::vector<double>& values, std::vector<unsigned char>& bytes) {
  bytes.resize(values.size() * 8);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto bits = std::bit_cast<std::uint64_t>(values[i]);
    for (int b = 0; b < 8; ++b)
      bytes[i * 8 + static_cast<std::size_t>(b)] = static_cast<unsigned char>(bits >> (8 * b));
  }
}

}  // namespace

ValueFunction::ValueFunction(Grid grid, std::vector<double> values, double horizon, std::string description,
                             std::string scheme)
    : grid_(std::move(grid)),
      values_(std::move(values)),
      horizon_(horizon),
      description_(std::move(description)),
      scheme_(std::move(scheme)) {
  if (values_.size() != grid_.size() || grid_.size() == 0) {
    throw std::invalid_argument("hj::ValueFunction: " + std::to_string(values_.size()) + " values for a grid of " +
                                std::to_string(grid_.size()) + " nodes");
  }
  common::RequireFinite("hj::ValueFunction", "horizon", horizon_, "");
  for (double v : values_) {
    if (!std::isfinite(v)) throw std::invalid_argument("hj::ValueFunction: a value is not finite");
  }
  if (HasLineBreak(description_) || HasLineBreak(scheme_)) {
    throw std::invalid_argument("hj::ValueFunction: the description and scheme must be one line each");
  }
}

bool ValueFunction::Covers(const double* x) const {
  for (int d = 0; d < grid_.dimensions(); ++d) {
    const Axis& a = grid_.axis(d);
    if (!std::isfinite(x[d])) return false;
    if (!a.periodic && (x[d] < a.lo || x[d] > a.hi)) return false;
  }
  return true;
}

double ValueFunction::CentralDifference(int d, std::size_t i, int j) const {
  const int n = grid_.nodes(d);
  const auto stride = static_cast<std::ptrdiff_t>(grid_.stride(d));
  const double* at = values_.data() + i;
  if (grid_.axis(d).periodic) {
    const std::ptrdiff_t up = (j == n - 1 ? -(n - 1) : 1) * stride;
    const std::ptrdiff_t down = (j == 0 ? n - 1 : -1) * stride;
    return (at[up] - at[down]) / (2.0 * grid_.spacing(d));
  }
  if (j == 0) return (at[stride] - at[0]) / grid_.spacing(d);
  if (j == n - 1) return (at[0] - at[-stride]) / grid_.spacing(d);
  return (at[stride] - at[-stride]) / (2.0 * grid_.spacing(d));
}

double ValueFunction::ValueAt(const double* x) const { return GradientAt(x, nullptr); }

double ValueFunction::GradientAt(const double* x, double* gradient) const {
  const int dims = grid_.dimensions();
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  if (!Covers(x)) {
    if (gradient != nullptr) {
      for (int d = 0; d < dims; ++d) gradient[d] = kNan;
    }
    return kNan;
  }
  int lo[kMaxDimensions], hi[kMaxDimensions];
  double frac[kMaxDimensions];
  for (int d = 0; d < dims; ++d) {
    const Axis& a = grid_.axis(d);
    const int n = a.nodes;
    double u = (x[d] - a.lo) / grid_.spacing(d);
    if (a.periodic) {
      u -= n * std::floor(u / n);
      int i = static_cast<int>(u);
      if (i >= n) i = n - 1;  // u within rounding of n
      lo[d] = i;
      hi[d] = i + 1 == n ? 0 : i + 1;
      frac[d] = u - i;
    } else {
      int i = std::min(static_cast<int>(u), n - 2);
      lo[d] = i;
      hi[d] = i + 1;
      frac[d] = u - i;
    }
  }
  double value = 0.0;
  if (gradient != nullptr) {
    for (int d = 0; d < dims; ++d) gradient[d] = 0.0;
  }
  for (unsigned corner = 0; corner < (1u << dims); ++corner) {
    double w = 1.0;
    std::size_t index = 0;
    int j[kMaxDimensions];
    for (int d = 0; d < dims; ++d) {
      const bool up = (corner >> d) & 1u;
      j[d] = up ? hi[d] : lo[d];
      w *= up ? frac[d] : 1.0 - frac[d];
      index += static_cast<std::size_t>(j[d]) * grid_.stride(d);
    }
    value += w * values_[index];
    if (gradient != nullptr) {
      for (int d = 0; d < dims; ++d) gradient[d] += w * CentralDifference(d, index, j[d]);
    }
  }
  return value;
}

void ValueFunction::Save(const std::filesystem::path& path) const {
  std::vector<unsigned char> bytes;
  EncodeValues(values_, bytes);
  std::ostringstream header;
  header << kFormat << '\n'
         << "description: " << description_ << '\n'
         << "horizon: " << Exact(horizon_) << '\n'
         << "scheme: " << scheme_ << '\n'
         << "axes: " << grid_.dimensions() << '\n';
  for (const Axis& a : grid_.axes()) {
    header << "axis: " << Exact(a.lo) << ' ' << Exact(a.hi) << ' ' << a.nodes << ' '
           << (a.periodic ? "periodic" : "bounded") << '\n';
  }
  header << "nodes: " << grid_.size() << '\n'
         << "fnv1a64: " << Hex(Fnv1a(bytes.data(), bytes.size())) << '\n'
         << "data:\n";
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    const std::string text = header.str();
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw std::runtime_error("hj::ValueFunction::Save: cannot write " + temporary.string());
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw std::runtime_error("hj::ValueFunction::Save: cannot rename into " + path.string());
  }
}

namespace {

// Reads "key: rest" lines in order, failing with the file's name and the line's.
class HeaderReader {
 public:
  HeaderReader(std::istream& in, std::string file) : in_(in), file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& what) const {
    throw ValueFunctionError("hj::ValueFunction::Load: " + file_ + ", line " + std::to_string(line_) + ": " + what);
  }
  std::string Line() {
    std::string text;
    ++line_;
    if (!std::getline(in_, text)) Fail("the file ends inside its header");
    if (text.size() > 4096) Fail("a header line longer than 4096 characters");
    return text;
  }
  // The text after "key: " (key and the space required).
  std::string Field(const std::string& key) {
    const std::string text = Line();
    const std::string lead = key + ":";
    if (text.rfind(lead, 0) != 0) Fail("expected \"" + lead + "\", found \"" + text.substr(0, 40) + "\"");
    if (text.size() == lead.size()) return "";
    if (text[lead.size()] != ' ') Fail("expected a space after \"" + lead + "\"");
    return text.substr(lead.size() + 1);
  }
  double Number(const std::string& text, const char* what) const {
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) {
      Fail(std::string(what) + " \"" + text + "\" is not a finite number");
    }
    return v;
  }
  long long Integer(const std::string& text, const char* what) const {
    long long v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size())
      Fail(std::string(what) + " \"" + text + "\" is not an integer");
    return v;
  }

 private:
  std::istream& in_;
  std::string file_;
  int line_ = 0;
};

std::vector<std::string> Words(const std::string& text) {
  std::vector<std::string> words;
  std::istringstream in(text);
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

}  // namespace

ValueFunction ValueFunction::Load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ValueFunctionError("hj::ValueFunction::Load: cannot open " + path.string());
  HeaderReader r(in, path.string());
  if (r.Line() != kFormat) r.Fail(std::string("not a value-function file (expected \"") + kFormat + "\")");
  std::string description = r.Field("description");
  const double horizon = r.Number(r.Field("horizon"), "horizon");
  std::string scheme = r.Field("scheme");
  const long long dims = r.Integer(r.Field("axes"), "axes");
  if (dims < 2 || dims > kMaxDimensions) r.Fail("axes " + std::to_string(dims) + " is not in [2, 5]");
  std::vector<Axis> axes;
  for (long long d = 0; d < dims; ++d) {
    const std::vector<std::string> w = Words(r.Field("axis"));
    if (w.size() != 4) r.Fail("an axis is \"lo hi nodes bounded|periodic\"");
    Axis a;
    a.lo = r.Number(w[0], "lo");
    a.hi = r.Number(w[1], "hi");
    const long long nodes = r.Integer(w[2], "nodes");
    if (nodes < 4 || nodes > (1 << 20)) r.Fail("nodes " + w[2] + " is not in [4, 2^20]");
    a.nodes = static_cast<int>(nodes);
    if (w[3] != "bounded" && w[3] != "periodic") r.Fail("\"" + w[3] + "\" is neither bounded nor periodic");
    a.periodic = w[3] == "periodic";
    axes.push_back(a);
  }
  Grid grid;
  try {
    grid = Grid(std::move(axes));
  } catch (const std::invalid_argument& e) {
    r.Fail(e.what());
  }
  const long long nodes = r.Integer(r.Field("nodes"), "nodes");
  if (nodes != static_cast<long long>(grid.size())) {
    r.Fail("nodes " + std::to_string(nodes) + " is not the axes' product " + std::to_string(grid.size()));
  }
  const std::string checksum = r.Field("fnv1a64");
  if (r.Field("data") != "") r.Fail("\"data:\" ends the header");
  std::vector<unsigned char> bytes(grid.size() * 8);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<std::size_t>(in.gcount()) != bytes.size()) {
    throw ValueFunctionError("hj::ValueFunction::Load: " + path.string() + " is truncated: " +
                             std::to_string(in.gcount()) + " of " + std::to_string(bytes.size()) + " data bytes");
  }
  if (in.peek() != std::char_traits<char>::eof()) {
    throw ValueFunctionError("hj::ValueFunction::Load: " + path.string() + " has bytes after its data");
  }
  if (Hex(Fnv1a(bytes.data(), bytes.size())) != checksum) {
    throw ValueFunctionError("hj::ValueFunction::Load: " + path.string() +
                             " does not match its checksum (truncated or edited)");
  }
  std::vector<double> values(grid.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::uint64_t bits = 0;
    for (int b = 0; b < 8; ++b)
      bits |= static_cast<std::uint64_t>(bytes[i * 8 + static_cast<std::size_t>(b)]) << (8 * b);
    values[i] = std::bit_cast<double>(bits);
  }
  try {
    return ValueFunction(std::move(grid), std::move(values), horizon, std::move(description), std::move(scheme));
  } catch (const std::invalid_argument& e) {
    throw ValueFunctionError("hj::ValueFunction::Load: " + path.string() + ": " + e.what());
  }
}

}  // namespace heliguard::reach::hj
