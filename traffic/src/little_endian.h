// Little-endian field access, as MAVLink sends every field (private to the traffic library).
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace heliguard::traffic {

template <typename T>
T ReadLittleEndian(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= std::uint64_t{p[i]} << (8 * i);
  return static_cast<T>(v);
}

template <typename T>
void WriteLittleEndian(std::uint8_t* p, T value) {
  const auto v = static_cast<std::uint64_t>(static_cast<std::make_unsigned_t<T>>(value));
  for (std::size_t i = 0; i < sizeof(T); ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace heliguard::traffic
