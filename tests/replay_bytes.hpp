#pragma once
// Editing a replay file's bytes as an attacker would: change its set-up, then make its checksum
// (FNV-1a 64 of every byte before it, docs/CONTRACT.md) right again, so only the reader's own
// checks stand between the file and the game.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <string>

namespace crumple::testing_support {

inline uint64_t fnv1a(const std::string& bytes) {
  uint64_t hash = 1469598103934665603ULL;
  for (const char c : bytes) hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  return hash;
}

inline std::string withChecksum(const std::string& body) {
  const uint64_t hash = fnv1a(body);
  return body + std::string(reinterpret_cast<const char*>(&hash), 8);
}

inline uint32_t setUpSize(const std::string& replay) {
  uint32_t size = 0;
  std::memcpy(&size, replay.data() + 12, 4);  // after the magic (8) and the version (4)
  return size;
}

// The replay with one set-up field replaced by `value` and a checksum that matches.
inline std::string withSetUpField(const std::string& replay, const std::string& field, const nlohmann::json& value) {
  const uint32_t size = setUpSize(replay);
  nlohmann::json setUp = nlohmann::json::parse(replay.substr(16, size));
  setUp[field] = value;
  const std::string text = setUp.dump();
  const auto newSize = static_cast<uint32_t>(text.size());
  return withChecksum(replay.substr(0, 12) + std::string(reinterpret_cast<const char*>(&newSize), 4) + text +
                      replay.substr(16 + size, replay.size() - 16 - size - 8));
}

}  // namespace crumple::testing_support
