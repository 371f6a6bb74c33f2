#include "sim/common/staged_output.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "sim/common/staging_signals.h"

namespace hapnav::sim {
namespace fs = std::filesystem;
namespace {

constexpr const char* kStagingPrefix = ".hapnav-staging-";

// `path` without a trailing separator ("out/" → "out"), so that parent_path() climbs.
fs::path WithoutTrailingSeparator(fs::path path) {
  if (path.has_parent_path() && path.filename().empty()) path = path.parent_path();
  return path;
}

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() != fs::file_type::not_found ||
         (ec && ec != std::errc::no_such_file_or_directory);
}

}  // namespace

StagedOutput::StagedOutput(fs::path dir, std::vector<std::string> files)
    : dir_(WithoutTrailingSeparator(std::move(dir))), declared_(std::move(files)) {
  if (dir_.empty()) throw OutputError("the output directory is an empty path");
  staging_ = dir_ / (kStagingPrefix + std::to_string(getpid()));
  for (fs::path p = dir_; !p.empty() && !Exists(p); p = p.parent_path()) {
    created_.push_back(p);
    if (p == p.parent_path()) break;
  }
  // Watched before anything is created, so that a signal from here on removes what follows.
  staging_signals::Watch(staging_, created_);
  try {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) throw OutputError("cannot create output directory " + dir_.string() + ": " + ec.message());
    if (!fs::is_directory(dir_)) throw OutputError("output path " + dir_.string() + " is not a directory");
    RemoveStaleStaging();
    fs::remove_all(staging_, ec);  // a left-over of an earlier process with this id
    if (!fs::create_directory(staging_, ec) || ec) {
      throw OutputError("cannot write in output directory " + dir_.string() + ": " +
                        (ec ? ec.message() : std::string("cannot create ") + staging_.string()));
    }
  } catch (...) {
    Abort();
    throw;
  }
}

void StagedOutput::Abort() {
  for (File& f : files_) {
    if (f.stream) f.stream->close();
  }
  std::error_code ec;
  fs::remove_all(staging_, ec);
  for (const fs::path& p : created_) fs::remove(p, ec);  // only when empty
  staging_signals::Unwatch();
}

StagedOutput::~StagedOutput() {
  if (!committed_) Abort();
}

void StagedOutput::RemoveStaleStaging() const {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
    const std::string name = e.path().filename().string();
    const std::string prefix = kStagingPrefix;
    if (name.compare(0, prefix.size(), prefix) == 0) {
      const std::string id = name.substr(prefix.size());
      if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos || id.size() > 9) continue;
      const pid_t pid = static_cast<pid_t>(std::stol(id));
      if (pid != getpid() && kill(pid, 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
    }
  }
  // What older hapnav versions left when interrupted: `.NAME.partial` beside the output.
  for (const std::string& name : declared_) fs::remove(dir_ / ("." + name + ".partial"), ec);
}

StagedOutput::File* StagedOutput::Find(const std::string& name) {
  for (File& f : files_) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

void StagedOutput::Add(const std::string& name) {
  if (std::find(declared_.begin(), declared_.end(), name) == declared_.end()) {
    throw std::logic_error("StagedOutput: file '" + name + "' is not one of the command's declared outputs");
  }
  if (Find(name)) throw std::logic_error("StagedOutput: file '" + name + "' written twice");
  staging_signals::AddFile(staging_ / name);  // before it exists: a signal removes it
  files_.push_back(File{name, nullptr});
}

std::ofstream& StagedOutput::Open(const std::string& name) {
  Add(name);
  const fs::path path = staging_ / name;
  File& f = files_.back();
  f.stream = std::make_unique<std::ofstream>(path, std::ios::binary | std::ios::trunc);
  if (!*f.stream) throw OutputError("cannot open " + path.string() + " for writing: " + std::strerror(errno));
  return *f.stream;
}

fs::path StagedOutput::Close(const std::string& name) {
  File* f = Find(name);
  if (!f) throw std::logic_error("StagedOutput::Close: file '" + name + "' was not opened");
  const fs::path path = staging_ / name;
  if (f->stream) {
    f->stream->flush();
    const bool ok = static_cast<bool>(*f->stream);
    f->stream->close();
    const bool closed = !f->stream->fail();
    f->stream.reset();
    if (!ok || !closed) throw OutputError("writing " + path.string() + " failed");
  }
  return path;
}

fs::path StagedOutput::Reserve(const std::string& name) {
  Add(name);
  return staging_ / name;
}

void StagedOutput::Discard(const std::string& name) {
  const auto it = std::find_if(files_.begin(), files_.end(), [&](const File& f) { return f.name == name; });
  if (it == files_.end()) return;
  if (it->stream) it->stream->close();
  std::error_code ec;
  fs::remove(staging_ / name, ec);
  files_.erase(it);
}

void StagedOutput::Commit() {
  for (File& f : files_) {
    if (f.stream) {
      Close(f.name);
    } else if (!fs::exists(staging_ / f.name)) {
      throw OutputError("nothing was written to " + (staging_ / f.name).string());
    }
  }
  if (!staging_signals::BeginSwap()) {
    // A signal is being handled on another thread: it removes the staging files and ends hapnav.
    for (;;) pause();
  }
  std::string failure;
  for (const File& f : files_) {
    std::error_code ec;
    fs::rename(staging_ / f.name, dir_ / f.name, ec);
    if (ec && failure.empty()) failure = "cannot move " + (staging_ / f.name).string() + " into place: " + ec.message();
  }
  for (const std::string& name : declared_) {
    if (Find(name)) continue;
    // The previous output's file that this one does not have; never a directory of the user's.
    std::error_code ec;
    const fs::file_type type = fs::symlink_status(dir_ / name, ec).type();
    if (type != fs::file_type::regular && type != fs::file_type::symlink) continue;
    fs::remove(dir_ / name, ec);
    if (ec && failure.empty()) failure = "cannot remove the previous " + (dir_ / name).string() + ": " + ec.message();
  }
  std::error_code ec;
  fs::remove_all(staging_, ec);
  committed_ = true;
  staging_signals::EndSwap();  // a signal held during the moves acts now
  if (!failure.empty()) throw OutputError(failure);
}

}  // namespace hapnav::sim
