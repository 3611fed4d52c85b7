#pragma once
// What the file decoders' fuzz targets share: each input is written to a file of this process
// (the decoders read files, bounded), and a broken promise of the decoder aborts as a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#include <unistd.h>

namespace crumple::fuzz {

// $TMPDIR/crumple-fuzz-PID-<name>: one file per process and target, rewritten for every input.
inline const std::string& inputFile(const std::string& name) {
  static const std::string path = [&] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/crumple-fuzz-" + std::to_string(getpid()) + "-" + name;
  }();
  return path;
}

[[noreturn]] inline void finding(const char* target, const std::string& what) {
  std::fprintf(stderr, "%s: %s\n", target, what.c_str());
  std::abort();
}

inline void writeInput(const char* target, const std::string& path, const uint8_t* data, size_t size) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!file) finding(target, "cannot write the input file " + path);
}

// A refusal is one line naming the file first, as docs/CONTRACT.md promises.
inline void checkRefusal(const char* target, const std::string& path, const std::string& message) {
  if (message.rfind(path + ": ", 0) != 0) finding(target, "refusal does not name the file first: " + message);
  for (const char c : message) {
    if (static_cast<unsigned char>(c) < 0x20) finding(target, "refusal is not one printable line: " + message);
  }
}

// Writes the input to `path` and decodes it with `read`: what was read, or nothing when `read`
// refused it with an Error, whose message checkRefusal has then checked.
template <class Error, class Read>
auto readOrRefuse(const char* target, const std::string& path, const uint8_t* data, size_t size, Read read)
    -> std::optional<decltype(read())> {
  writeInput(target, path, data, size);
  try {
    return read();
  } catch (const Error& e) {
    checkRefusal(target, path, e.what());
    return std::nullopt;
  }
}

}  // namespace crumple::fuzz
