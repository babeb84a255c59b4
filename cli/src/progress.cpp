#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace swarm::cli {

ProgressLine::ProgressLine(std::string label)
    : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) == 1) {}

ProgressLine::~ProgressLine() {
  if (shown_) std::fputc('\n', stderr);
}

void ProgressLine::Update(std::int64_t done, std::int64_t total) {
  if (!enabled_) return;
  const auto now = Clock::now();
  if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(200)) {
    if (done != total || !shown_) return;
  }
  last_ = now;
  shown_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double pct =
      total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0;
  std::fprintf(stderr, "\r%s: %lld/%lld ticks (%5.1f%%), %.1f s", label_.c_str(),
               static_cast<long long>(done), static_cast<long long>(total), pct, elapsed);
  std::fflush(stderr);
}

}  // namespace swarm::cli
