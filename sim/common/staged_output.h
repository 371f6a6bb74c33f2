#pragma once
// Writes one command's output files so that they replace the previous ones together or not at
// all (docs/scenarios.md, "Outputs are replaced whole"). Every file — tables, summary, the plots
// a child process draws — is written under its own name in a staging directory inside the output
// directory, `DIR/.hapnav-staging-PID/`. Commit() moves each into DIR by a rename (same file
// system) once everything has been written, and removes the command's files that this output did
// not produce (a plot not drawn, a marked.png without a label volume), so no file of an earlier
// run stays beside the new ones. An output not committed (an error, an exception, SIGINT, SIGTERM
// or SIGHUP: sim/common/staging_signals.h) removes its staging directory and any output directory it
// created, and leaves DIR as it was. A staging directory left by a hapnav process that no longer
// runs (killed by SIGKILL) is removed by the next output into the same directory.

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace hapnav::sim {

/// Thrown when the output directory cannot be created or written; `what()` names the path and
/// the system's reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StagedOutput {
 public:
  /// `dir`: the output directory, created (with its parents) when missing. `files`: every file
  /// the command may write there; Commit() removes from `dir` those of them not produced this
  /// time. Installs the signal handlers of sim/common/staging_signals.h until Commit() or destruction
  /// (one StagedOutput at a time). Throws OutputError when `dir` cannot be created or written.
  StagedOutput(std::filesystem::path dir, std::vector<std::string> files);
  /// Without Commit(): removes the staging directory and the directories the constructor created.
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  /// A stream for file `name` (one of the constructor's `files`) in the staging directory.
  /// Throws OutputError when it cannot be opened, std::logic_error for a name not declared.
  std::ofstream& Open(const std::string& name);
  /// Flushes and closes the stream of `name` so that another program can read the file, and
  /// returns its staging path. Throws OutputError when writing it failed.
  std::filesystem::path Close(const std::string& name);
  /// A staging path for file `name` that a writer of its own (ITK's, a plot script) fills; moved
  /// into place by Commit() like the streams.
  std::filesystem::path Reserve(const std::string& name);
  /// Drops `name` from this output (a plot that failed): its staging file is removed, and Commit()
  /// removes the previous file of that name as for a file never produced.
  void Discard(const std::string& name);
  /// Closes every stream and moves every produced file into place; SIGINT and SIGTERM are held
  /// during the moves. Throws OutputError (the output left uncommitted) when a file failed.
  void Commit();

  const std::filesystem::path& dir() const { return dir_; }
  const std::filesystem::path& staging_dir() const { return staging_; }
  std::filesystem::path FinalPath(const std::string& name) const { return dir_ / name; }

 private:
  struct File {
    std::string name;
    std::unique_ptr<std::ofstream> stream;  // null for a reserved file or a closed stream
  };
  File* Find(const std::string& name);
  void Add(const std::string& name);
  void RemoveStaleStaging() const;
  void Abort();  // removes the staging directory and the created directories, restores the handlers

  std::filesystem::path dir_;
  std::filesystem::path staging_;
  std::vector<std::string> declared_;
  std::vector<std::filesystem::path> created_;  // deepest first
  std::vector<File> files_;
  bool committed_ = false;
};

}  // namespace hapnav::sim
