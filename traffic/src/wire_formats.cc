// The registry of wire formats: the shipped ones (one line each), then the programs' own.
#include "wire_formats.h"

#include <deque>
#include <mutex>
#include <stdexcept>

namespace heliguard::traffic {
namespace {

struct Registry {
  std::mutex mutex;
  std::deque<WireFormat> formats;  // a deque: references to its entries stay valid as it grows
};

Registry& TheRegistry() {
  static Registry* registry = [] {
    auto* r = new Registry;  // never destroyed: formats may be looked up during static destruction
    r->formats.push_back(Gdl90Format());
    r->formats.push_back(MavlinkFormat());
    r->formats.push_back(OpenSkyFormat());
    r->formats.push_back(DaaFormat());
    return r;
  }();
  return *registry;
}

std::string Names(const std::deque<WireFormat>& formats) {
  std::string names;
  for (std::size_t i = 0; i < formats.size(); ++i) {
    names += (i == 0 ? "" : (i + 1 == formats.size() ? " or " : ", ")) + formats[i].name;
  }
  return names;
}

}  // namespace

void RegisterWireFormat(WireFormat format) {
  if (format.name.empty()) throw std::invalid_argument("RegisterWireFormat: a format needs a name");
  if (!format.make_decoder) throw std::invalid_argument("RegisterWireFormat('" + format.name + "'): no decoder");
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const WireFormat& f : r.formats) {
    if (f.name == format.name) throw std::invalid_argument("RegisterWireFormat: '" + format.name + "' is taken");
  }
  r.formats.push_back(std::move(format));
}

const WireFormat& FindWireFormat(Format format) {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const WireFormat& f : r.formats) {
    if (f.name == format.name()) return f;
  }
  throw std::invalid_argument("traffic format '" + std::string(format.name()) + "' is not known: must be " +
                              Names(r.formats));
}

std::vector<std::string> WireFormatNames() {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const WireFormat& f : r.formats) names.push_back(f.name);
  return names;
}

const char* FormatName(Format f) { return f.name().data(); }

Format ParseFormat(const std::string& name) { return Format(FindWireFormat(Format(name)).name); }

}  // namespace heliguard::traffic
