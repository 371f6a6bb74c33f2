#include "apps/progress_bar.h"

#include <unistd.h>

#include <cstdio>
#include <string>

#include "sim/common/setup_progress.h"

namespace hapnav::apps {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), enabled_(::isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() {
  if (enabled_ && drawn_) std::fputc('\n', stderr);
}

void ProgressBar::operator()(double fraction, const std::string& detail) {
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth + 0.5);
  std::fprintf(stderr, "\r%s [%s%s] %3d%%  ETA %5.1f s %s", label_.c_str(), std::string(filled, '#').c_str(),
               std::string(kWidth - filled, ' ').c_str(), static_cast<int>(fraction * 100 + 0.5), eta, detail.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

SetupProgressLine::SetupProgressLine(std::string label, sim::SetupListener also)
    : label_(std::move(label)),
      enabled_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      also_(std::move(also)) {
  if (!enabled_ && !also_) return;
  sim::SetSetupListener([this](const std::string& step, int index, int count) {
    if (also_) also_(step, index, count);
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    // "\r\033[K": back to the line's start and clear it (VT100, every terminal hapnav runs in).
    std::fprintf(stderr, "\r\033[K%s: setup %d/%d: %s (%.1f s)", label_.c_str(), index, count, step.c_str(), elapsed);
    std::fflush(stderr);
    drawn_ = true;
  });
}

SetupProgressLine::~SetupProgressLine() { Finish(); }

void SetupProgressLine::Finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_ && !also_) return;
  sim::SetSetupListener({});
  if (!enabled_) return;
  if (drawn_) {
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
  }
}

}  // namespace hapnav::apps
