#pragma once
// Writes a run's output files so that a failed run leaves nothing half-written: every file is
// written beside its final name as `.NAME.partial` and renamed into place only by Commit().

#include <filesystem>
#include <fstream>
#include <memory>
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
  /// Creates `dir` (and parents) when missing and checks that it is writable. Throws OutputError.
  explicit StagedOutput(std::filesystem::path dir);
  /// Removes the partial files of an uncommitted output.
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  /// A stream for file `name` inside the directory. Throws OutputError when it cannot be opened.
  std::ofstream& Open(const std::string& name);
  /// A path for file `name` that a writer of its own (e.g. ITK's) fills; renamed into place by
  /// Commit() like the streams.
  std::filesystem::path Reserve(const std::string& name);
  /// Flushes, closes and renames every opened file into place. Throws OutputError on failure.
  void Commit();

  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path FinalPath(const std::string& name) const { return dir_ / name; }

 private:
  struct File {
    std::string name;
    std::filesystem::path partial;
    std::unique_ptr<std::ofstream> stream;
  };
  std::filesystem::path dir_;
  std::vector<File> files_;
  bool committed_ = false;
};

}  // namespace hapnav::sim
