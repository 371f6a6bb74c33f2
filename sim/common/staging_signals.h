#pragma once
// What SIGINT, SIGTERM and SIGHUP do while a StagedOutput (sim/common/staged_output.h) is open: the
// handler kills and reaps the child process writing into the staging directory (a plot), removes
// every file registered here, the staging directory and the output directories hapnav created
// for it, then lets the signal terminate hapnav as it would have (status 128 + signal in a
// shell). The previous output is never touched. While the staged files are being moved into
// place (BeginSwap … EndSwap) a signal is held and delivered after the swap, so an output is
// replaced whole or not at all.
//
// The handler uses only async-signal-safe calls (kill, waitpid, unlink, rmdir, signal, raise) on
// paths stored before it can run. One staging directory per process at a time.

#include <sys/types.h>

#include <filesystem>
#include <vector>

namespace hapnav::sim::staging_signals {

/// Installs the handlers for `staging_dir`; `created_dirs` (deepest first) are the output
/// directories created for it, removed on a signal when empty. Throws std::logic_error when a
/// staging directory is already watched, OutputError (sim/common/staged_output.h) for a path too long.
void Watch(const std::filesystem::path& staging_dir, const std::vector<std::filesystem::path>& created_dirs);

/// A file that may appear in the staging directory: removed on a signal. Throws OutputError when
/// there are too many or the path is too long.
void AddFile(const std::filesystem::path& file);

/// A child process writing into the staging directory: killed (SIGKILL) and reaped on a signal.
void SetChild(pid_t pid);
/// Forgets the child and returns whether it was still ours to reap (false when the handler took
/// it: hapnav is then terminating).
bool ClearChild();

/// From here until EndSwap a signal is held, not acted on. Returns false when a signal is already
/// being handled on another thread (hapnav is terminating; do not swap).
bool BeginSwap();
/// Ends the swap and restores the previous handlers; a signal held during the swap is then
/// raised with its default action.
void EndSwap();

/// Restores the previous handlers without a swap (the staging directory is already removed).
void Unwatch();

}  // namespace hapnav::sim::staging_signals
