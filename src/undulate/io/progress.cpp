#include "undulate/io/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace undulate::io {
namespace {
constexpr auto kTerminalInterval = std::chrono::milliseconds(100);
constexpr auto kLogInterval = std::chrono::seconds(5);
}  // namespace

Progress::Progress(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled && total > 0),
      stride_(std::max<std::size_t>(1, total / 1000)),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  finish();
}

void Progress::advance(std::size_t count) {
  if (!enabled_) return;
  const std::size_t done = done_.fetch_add(count, std::memory_order_relaxed) + count;
  // The clock only each time another thousandth of the work is done.
  if (done / stride_ == (done - count) / stride_) return;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < (terminal_ ? kTerminalInterval : kLogInterval)) return;
  last_draw_ = now;
  draw(done, false);
}

void Progress::finish() {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (terminal_) draw(done_.load(), true);
}

void Progress::draw(std::size_t done, bool final) {
  const double fraction = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (terminal_) {
    constexpr int width = 30;
    const int filled = static_cast<int>(fraction * width);
    std::fprintf(stderr, "\r%s [%-*s] %3.0f%% %.1fs", label_.c_str(), width,
                 std::string(static_cast<std::size_t>(filled), '#').c_str(), 100.0 * fraction,
                 elapsed);
    if (!final && fraction > 0.0) {
      std::fprintf(stderr, ", %.0fs left ", elapsed * (1.0 - fraction) / fraction);
    }
    if (final) std::fputs("          \n", stderr);
  } else {
    std::fprintf(stderr, "%s: %.0f%% (%zu/%zu) after %.0f s", label_.c_str(), 100.0 * fraction,
                 done, total_, elapsed);
    if (fraction > 0.0 && fraction < 1.0) {
      std::fprintf(stderr, ", about %.0f s left", elapsed * (1.0 - fraction) / fraction);
    }
    std::fputc('\n', stderr);
  }
  std::fflush(stderr);
}

}  // namespace undulate::io
