#include "epobvh/experiments/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>

namespace epobvh {

namespace {

std::string format_duration(double s) {
  if (!std::isfinite(s)) return "?";
  const long t = std::lround(s);
  if (t < 60) return fmt::format("{}s", t);
  if (t < 3600) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}h{:02}m", t / 3600, (t % 3600) / 60);
}

}  // namespace

Progress::Progress(std::FILE* out, std::size_t total, std::size_t skipped)
    : out_(out),
      terminal_(out && ::isatty(::fileno(out))),
      total_(total),
      skipped_(skipped),
      start_(std::chrono::steady_clock::now()) {
  if (out_ && skipped_)
    fmt::print(out_, "epobvh: {} of {} cells already finished, {} to compute\n", skipped_, total_,
               total_ - skipped_);
}

Progress::~Progress() {
  if (out_ && bar_shown_) fmt::print(out_, "\n");
}

std::string Progress::eta() const {
  const std::size_t left = total_ - skipped_ - computed_;
  if (computed_ == 0) return "?";
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return format_duration(elapsed / double(computed_) * double(left));
}

void Progress::cell_done(const std::string& what, double seconds) {
  ++computed_;
  if (!out_) return;
  const std::size_t done = skipped_ + computed_;
  if (!terminal_) {
    fmt::print(out_, "epobvh: [{}/{}] {} ({:.2f} s), ETA {}\n", done, total_, what, seconds, eta());
    return;
  }
  constexpr int width = 30;
  const int filled = int(double(width) * double(done) / double(total_));
  std::string label = what.size() > 40 ? what.substr(0, 37) + "..." : what;
  fmt::print(out_, "\r\033[K[{}{}] {}/{} ETA {}  {}", std::string(filled, '#'),
             std::string(width - filled, ' '), done, total_, eta(), label);
  std::fflush(out_);
  bar_shown_ = true;
}

void Progress::note(const std::string& line) {
  if (!out_) return;
  fmt::print(out_, "{}epobvh: {}\n", bar_shown_ ? "\r\033[K" : "", line);
  bar_shown_ = false;
}

void Progress::finish() {
  if (!out_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (bar_shown_) fmt::print(out_, "\n");
  bar_shown_ = false;
  fmt::print(out_, "epobvh: {} cells computed, {} already finished, in {}\n", computed_, skipped_,
             format_duration(elapsed));
}

}  // namespace epobvh
