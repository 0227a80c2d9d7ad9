#pragma once
// Progress of a run on a stream (stderr): a bar redrawn with \r when the stream is a terminal,
// otherwise one line per finished cell (logs and CI stay readable). The ETA is the mean wall time
// of the cells computed so far in this run times the cells left; skipped cells take no time.

#include <chrono>
#include <cstdio>
#include <string>

namespace epobvh {

class Progress {
 public:
  // `out` may be null (silent). `skipped` cells were already finished by an earlier run.
  Progress(std::FILE* out, std::size_t total, std::size_t skipped);
  ~Progress();

  // A cell finished; `what` names it ("room / sah max_leaf=4").
  void cell_done(const std::string& what, double seconds);
  // A line that is not a cell (loading a scene); on a terminal it does not break the bar.
  void note(const std::string& line);
  // The final line: cells computed, skipped, the total time.
  void finish();

 private:
  std::string eta() const;

  std::FILE* out_;
  bool terminal_;
  std::size_t total_, skipped_, computed_ = 0;
  std::chrono::steady_clock::time_point start_;
  bool bar_shown_ = false;
};

}  // namespace epobvh
