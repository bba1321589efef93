#pragma once
/// FNV-1a 64, a fast non-cryptographic hash: the study's content hash and
/// the study store's per-row checksum. It detects changed content, not a
/// deliberate forgery.
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <string>

namespace dribble {

/// FNV-1a 64-bit hash of `text`, as 16 lower-case hex digits.
inline std::string Fnv1aHex(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ULL;  // FNV-1a 64 offset basis
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ULL;  // FNV-1a 64 prime
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, hash);
  return hex;
}

}  // namespace dribble
