#include "crumple/files/atomic_output.hpp"

#include "crumple/files/bounded_read.hpp"
#include "file_kind.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace crumple::files {

namespace {

namespace fs = std::filesystem;

std::string folderOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

// A regular file behind a link is written where the link points, so the link stays a link.
std::string finalPath(const std::string& path) {
  struct stat link{};
  if (::lstat(path.c_str(), &link) != 0 || !S_ISLNK(link.st_mode)) return path;
  std::error_code error;
  const fs::path target = fs::canonical(path, error);
  return error ? path : target.string();
}

// A name beside the output that no other process picks at the same time.
std::string temporaryName(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  // (Appended piecewise: "literal" + std::string trips a false -Wrestrict in GCC 12.)
  std::string name = ".";
  name += fs::path(path).filename().string();
  name += '.';
  name += std::to_string(::getpid());
  name += '.';
  name += std::to_string(counter++);
  name += ".tmp";
  return (fs::path(folderOf(path)) / name).string();
}

mode_t creationMode() {
  const mode_t mask = ::umask(022);
  ::umask(mask);
  return 0666 & ~mask;
}

}  // namespace

void checkOutputPath(const std::string& path, const std::string& what) {
  if (path.empty()) return;
  const auto fail = [&](const std::string& reason) { return OutputError(escapeControl(path) + ": " + reason); };
  struct stat info{};
  if (::stat(path.c_str(), &info) == 0) {
    if (!S_ISREG(info.st_mode)) throw fail("cannot write " + what + " there: it is " + fileKind(info.st_mode) + ", not a regular file");
  } else if (errno != ENOENT) {
    throw fail("cannot write " + what + ": " + std::strerror(errno));
  }
  // The new file is made in the folder of the file itself (a link's target), so that folder must take files.
  const std::string folderPath = folderOf(finalPath(path));
  struct stat folder{};
  if (::stat(folderPath.c_str(), &folder) != 0 || !S_ISDIR(folder.st_mode))
    throw fail("cannot write " + what + ": the folder " + escapeControl(folderPath) + " does not exist");
  if (::access(folderPath.c_str(), W_OK | X_OK) != 0) throw fail("cannot write " + what + ": " + std::strerror(errno));
}

AtomicOutput::AtomicOutput(const std::string& path, const std::string& what) : path_(finalPath(path)), what_(what) {
  checkOutputPath(path_, what_);
  fd_ = ::open(folderOf(path_).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, creationMode());
  if (fd_ < 0) {  // a file system without unnamed files: a named one, removed unless committed
    namedTemporary_ = temporaryName(path_);
    fd_ = ::open(namedTemporary_.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, creationMode());
    if (fd_ < 0) {
      namedTemporary_.clear();
      fail("cannot write " + what_ + " in its folder: " + std::strerror(errno));
    }
  }
}

AtomicOutput::~AtomicOutput() {
  if (fd_ < 0) return;
  ::close(fd_);
  if (!namedTemporary_.empty()) ::unlink(namedTemporary_.c_str());
}

void AtomicOutput::fail(const std::string& reason) const { throw OutputError(escapeControl(path_) + ": " + reason); }

void AtomicOutput::write(const void* data, size_t bytes) {
  const auto* at = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t wrote = ::write(fd_, at, bytes);
    if (wrote < 0 && errno == EINTR) continue;
    if (wrote <= 0) fail("cannot write " + what_ + ": " + std::strerror(wrote < 0 ? errno : EIO));
    at += wrote;
    bytes -= size_t(wrote);
  }
}

void AtomicOutput::writeAt(size_t offset, const void* data, size_t bytes) {
  const auto* at = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t wrote = ::pwrite(fd_, at, bytes, off_t(offset));
    if (wrote < 0 && errno == EINTR) continue;
    if (wrote <= 0) fail("cannot write " + what_ + ": " + std::strerror(wrote < 0 ? errno : EIO));
    at += wrote;
    offset += size_t(wrote);
    bytes -= size_t(wrote);
  }
}

void AtomicOutput::commit() {
  if (fd_ < 0) fail("cannot write " + what_ + ": already committed");
  if (::fsync(fd_) != 0) fail("cannot write " + what_ + ": " + std::strerror(errno));
  std::string placed = namedTemporary_;
  if (placed.empty()) {
    // An unnamed file gets a name beside the output first: a link cannot replace an existing file.
    const std::string self = "/proc/self/fd/" + std::to_string(fd_);
    placed = temporaryName(path_);
    if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, placed.c_str(), AT_SYMLINK_FOLLOW) != 0)
      fail("cannot write " + what_ + ": " + std::strerror(errno));
  }
  const int closed = ::close(fd_);
  fd_ = -1;
  namedTemporary_.clear();
  if (closed != 0 || ::rename(placed.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    ::unlink(placed.c_str());
    fail("cannot write " + what_ + ": " + std::strerror(error));
  }
}

void writeFileAtomically(const std::string& path, const std::string& bytes, const std::string& what) {
  AtomicOutput out(path, what);
  out.write(bytes.data(), bytes.size());
  out.commit();
}

}  // namespace crumple::files
