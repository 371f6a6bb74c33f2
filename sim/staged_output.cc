#include "sim/staged_output.h"

#include <cerrno>
#include <cstring>
#include <system_error>

namespace hapnav::sim {
namespace fs = std::filesystem;

StagedOutput::StagedOutput(fs::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw OutputError("cannot create output directory " + dir_.string() + ": " + ec.message());
  if (!fs::is_directory(dir_)) throw OutputError("output path " + dir_.string() + " is not a directory");
  // Probe writability now, before any work is done.
  const fs::path probe = dir_ / ".hapnav-write-probe";
  {
    std::ofstream test(probe);
    if (!test) throw OutputError("cannot write in output directory " + dir_.string() + ": " + std::strerror(errno));
  }
  fs::remove(probe, ec);
}

StagedOutput::~StagedOutput() {
  if (committed_) return;
  for (File& f : files_) {
    if (f.stream) f.stream->close();
    std::error_code ec;
    fs::remove(f.partial, ec);
  }
}

std::ofstream& StagedOutput::Open(const std::string& name) {
  File f{name, dir_ / ("." + name + ".partial"), nullptr};
  f.stream = std::make_unique<std::ofstream>(f.partial, std::ios::binary | std::ios::trunc);
  if (!*f.stream) throw OutputError("cannot open " + f.partial.string() + " for writing: " + std::strerror(errno));
  files_.push_back(std::move(f));
  return *files_.back().stream;
}

std::filesystem::path StagedOutput::Reserve(const std::string& name) {
  files_.push_back(File{name, dir_ / ("." + name + ".partial"), nullptr});
  return files_.back().partial;
}

void StagedOutput::Commit() {
  for (File& f : files_) {
    if (!f.stream) {
      if (!fs::exists(f.partial)) throw OutputError("nothing was written to " + f.partial.string());
      continue;
    }
    f.stream->flush();
    if (!*f.stream) throw OutputError("writing " + f.partial.string() + " failed");
    f.stream->close();
  }
  for (File& f : files_) {
    std::error_code ec;
    fs::rename(f.partial, dir_ / f.name, ec);
    if (ec) throw OutputError("cannot move " + f.partial.string() + " into place: " + ec.message());
  }
  committed_ = true;
}

}  // namespace hapnav::sim
