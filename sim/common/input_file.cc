#include "sim/common/input_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

namespace hapnav::sim {

std::optional<std::string> InputFileProblem(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int error = errno;
    if (error == ELOOP) return "is a symbolic link loop (too many levels of symbolic links)";
    if (error == ENOENT) {
      struct stat link {};
      if (::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) return "is a symbolic link to a missing file";
      return "no such file";
    }
    if (error == ENOTDIR) return "no such file (a component of the path is not a directory)";
    return std::string("cannot be accessed: ") + std::strerror(error);
  }
  if (S_ISREG(st.st_mode)) return std::nullopt;
  if (S_ISDIR(st.st_mode)) return "is a directory, not a file";
  if (S_ISFIFO(st.st_mode)) return "is a FIFO (named pipe), not a regular file";
  if (S_ISCHR(st.st_mode)) return "is a character device, not a regular file";
  if (S_ISBLK(st.st_mode)) return "is a block device, not a regular file";
  if (S_ISSOCK(st.st_mode)) return "is a socket, not a regular file";
  return "is not a regular file";
}

}  // namespace hapnav::sim
