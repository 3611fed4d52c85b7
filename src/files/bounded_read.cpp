#include "crumple/files/bounded_read.hpp"
#include "file_kind.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace crumple::files {

namespace {

// Closes the descriptor on every way out.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string escapeControl(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (byte < 0x20 || byte == 0x7f) {
      char code[5];
      std::snprintf(code, sizeof code, "\\x%02x", byte);
      out += code;
    } else {
      out += c;
    }
  }
  return out;
}

bool pathExists(const std::string& path) {
  struct stat info{};
  return ::lstat(path.c_str(), &info) == 0;
}

std::vector<unsigned char> readBounded(const std::string& path, size_t maxBytes, const std::string& what) {
  const auto fail = [&](const std::string& reason) -> FileError {
    return FileError(escapeControl(path) + ": " + reason);
  };
  // O_NONBLOCK: opening a FIFO must not wait for a writer; a regular file ignores the flag.
  Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
  if (file.fd < 0) {
    if (errno == ENOENT) throw fail("cannot read the " + what + ": no such file");
    throw fail("cannot open the " + what + ": " + std::strerror(errno));
  }
  struct stat info{};
  if (::fstat(file.fd, &info) != 0) throw fail("cannot read the " + what + ": " + std::strerror(errno));
  if (!S_ISREG(info.st_mode)) throw fail("the " + what + " is " + fileKind(info.st_mode) + ", not a regular file");
  if (static_cast<unsigned long long>(info.st_size) > maxBytes) {
    throw fail("the " + what + " is " + std::to_string(info.st_size) + " bytes, over the limit of " +
               std::to_string(maxBytes));
  }
  // Read to the limit and one byte past it: a file that grows while it is read is refused too.
  std::vector<unsigned char> bytes(static_cast<size_t>(info.st_size) + 1);
  size_t have = 0;
  while (true) {
    if (have == bytes.size()) {
      if (bytes.size() > maxBytes) throw fail("the " + what + " grew past the limit of " + std::to_string(maxBytes) + " bytes");
      bytes.resize(std::min(maxBytes + 1, bytes.size() * 2));
    }
    const ssize_t got = ::read(file.fd, bytes.data() + have, bytes.size() - have);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw fail("cannot read the " + what + ": " + std::strerror(errno));
    if (got == 0) break;
    have += static_cast<size_t>(got);
  }
  if (have > maxBytes) throw fail("the " + what + " grew past the limit of " + std::to_string(maxBytes) + " bytes");
  bytes.resize(have);
  return bytes;
}

std::string readTextBounded(const std::string& path, size_t maxBytes, const std::string& what) {
  const std::vector<unsigned char> bytes = readBounded(path, maxBytes, what);
  return {bytes.begin(), bytes.end()};
}

}  // namespace crumple::files
