#include "apps/progress_bar.h"

#include <unistd.h>

#include <cstdio>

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

}  // namespace hapnav::apps
