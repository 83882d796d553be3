// FNV-1a, 64 bits: the content hash of the tables and value functions heliguard writes and of
// the inputs a campaign's identity names. A checksum against accidents, not an adversary.
#pragma once

#include <cstdint>
#include <string_view>

namespace heliguard::common {

inline constexpr std::uint64_t kFnv1a64Basis = 0xcbf29ce484222325ull;  ///< FNV's offset basis

/// FNV-1a (64 bits) of `bytes`, from `basis`.
constexpr std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t basis = kFnv1a64Basis) {
  std::uint64_t h = basis;
  for (const char c : bytes) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;  // FNV's prime
  return h;
}

}  // namespace heliguard::common
