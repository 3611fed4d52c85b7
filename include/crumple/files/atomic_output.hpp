#pragma once
// Writing an output file so that it is either the old file, or the complete new one: the bytes go
// to an unnamed temporary file in the same folder (O_TMPFILE; a named one where the file system has
// none) that is renamed over the path only by commit(). A run that fails, or is killed, leaves the
// old file untouched and no half-written one beside it.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace crumple::files {

// An output that cannot be written: exit status 1 ("the machine cannot run it").
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Checks, before a run, that `path` can take an output: it does not exist, or it is a regular file
// (through links), and its folder exists. Throws OutputError "<path>: <reason>" (`what` names the
// output, e.g. "the report"). An empty path is no output and passes.
void checkOutputPath(const std::string& path, const std::string& what);

class AtomicOutput {
 public:
  // Checks the path (checkOutputPath) and opens the temporary file. Throws OutputError.
  AtomicOutput(const std::string& path, const std::string& what);
  ~AtomicOutput();  // without commit(): the temporary file goes, the old file stays
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  // Throw OutputError naming the file and the system's reason (ENOSPC: "No space left on device").
  void write(const void* data, size_t bytes);
  void writeAt(size_t offset, const void* data, size_t bytes);
  // Flushes to the disk and puts the file in place of `path`.
  void commit();

  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const std::string& reason) const;

  std::string path_;
  std::string what_;
  std::string namedTemporary_;  // empty: an O_TMPFILE file, linked into place by commit()
  int fd_ = -1;
};

// The whole file at once.
void writeFileAtomically(const std::string& path, const std::string& bytes, const std::string& what);

}  // namespace crumple::files
