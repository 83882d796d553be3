// A StreamDecoder over one of the shipped decoders (Feed, Finish, a Take...() of its messages,
// decoded(), skipped()), its messages turned into TrafficRecords by their ToRecord().
#pragma once

#include <heliguard/traffic/wire_format.h>

namespace heliguard::traffic {

template <typename Decoder, auto Take>
class RecordDecoder : public StreamDecoder {
 public:
  void Feed(std::span<const std::uint8_t> bytes) override { decoder_.Feed(bytes); }
  void Finish() override { decoder_.Finish(); }
  void TakeRecords(std::vector<TrafficRecord>& out) override {
    const auto messages = (decoder_.*Take)();
    out.reserve(out.size() + messages.size());
    for (const auto& m : messages) {
      if (!HasPosition(m)) {
        no_position_.Add(SkipReason::kNoPosition);
        continue;
      }
      out.push_back(ToRecord(m));
    }
  }
  long decoded() const override { return decoder_.decoded(); }
  SkipCounts skipped() const override {
    SkipCounts all = no_position_;
    all += decoder_.skipped();
    return all;
  }

 protected:
  Decoder decoder_;

 private:
  SkipCounts no_position_;
};

}  // namespace heliguard::traffic
