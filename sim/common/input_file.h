#pragma once
// The one check every input path passes before hapnav opens it (scenario, study, URDF, meshes,
// volumes, label tables): it must be a regular file. A FIFO would block the reader, a directory or
// a device would give a library's confusing message, a symbolic-link loop none at all.

#include <filesystem>
#include <optional>
#include <string>

namespace hapnav::sim {

/// Why `path` cannot be read as an input file, or nullopt when it names a regular file (symbolic
/// links followed). Asked of stat(2) without opening the path, so nothing blocks. The reason is a
/// short phrase for "PATH: reason" messages: "no such file", "is a directory, not a file",
/// "is a FIFO (named pipe), not a regular file", "is a character device, not a regular file",
/// "is a block device, …", "is a socket, …", "is a symbolic link loop (too many levels of
/// symbolic links)", "is a symbolic link to a missing file", or "cannot be accessed: <errno text>".
std::optional<std::string> InputFileProblem(const std::filesystem::path& path);

}  // namespace hapnav::sim
