#pragma once
// Reading a file the game was given: only a regular file, only up to a limit, never blocking.
// A FIFO, a device, a directory or a file over the limit is refused at once, before any byte is
// read, so a hostile path costs nothing (no hang on a FIFO, no endless read of /dev/zero).
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace crumple::files {

// "<path>: <reason>", one line (control characters in the path escaped).
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The whole file, at most maxBytes. Throws FileError naming the file and the reason: missing,
// not a regular file (FIFO, device, directory, socket), larger than maxBytes, or a read error.
// `what` names the file's role in the message ("replay", "sidecar", ...).
std::vector<unsigned char> readBounded(const std::string& path, size_t maxBytes, const std::string& what);
std::string readTextBounded(const std::string& path, size_t maxBytes, const std::string& what);

// The file exists as anything at all (a dangling link counts: it is the user's, to be refused).
bool pathExists(const std::string& path);

// The text with control characters (and DEL) written as \n, \t, \xNN, so that echoing a value
// can never split a message into two lines or drive the terminal.
std::string escapeControl(const std::string& text);

}  // namespace crumple::files
