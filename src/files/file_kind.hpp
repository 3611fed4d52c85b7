#pragma once
// What a path is when it is not a regular file, as a refusal names it.
#include <sys/stat.h>

#include <string>

namespace crumple::files {

inline std::string fileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

}  // namespace crumple::files
