// A watch on the loads a backend returns, step by step, for the signature of a coupling
// instability: a load that oscillates over a few steps, far faster than any flow the step
// resolves, with a growing amplitude. Explicit coupling of a body that the fluid's added mass
// outweighs (a light body; a thin fin immersed several cells thick on a coarse grid) diverges
// that way (issue 8): each step's load answers the previous step's acceleration with the wrong
// sign, too strongly, and the answer grows.
//
// The measure, per body over the last `windows` windows of `window` accepted steps each (at every
// step): J, the root sum of squares of the loads' second differences x_n - 2 x_(n-1) + x_(n-2)
// (all six components), against S, that of the loads themselves. A motion sampled N steps a period has J / S = (2 pi / N)^2 (1.6e-4 at the
// 500 steps a period of the examples), an oscillation over 4 steps 2, over 2 steps 4. A body is
// found unstable when, in `windows` windows in a row, J >= share S and J grows by at least
// `growth` from each window to the next, and S grows by `size_growth` (2) from the first window
// to the last: a start from rest (one jump, then smooth) or bounded jitter (a pressure solve's
// noise, the spikes of an immersed surface crossing grid lines) do not grow so, a physical
// oscillation is not that fast. Each of the two guards keeps one stretch of the shipped Carling
// eel's loads from being taken for an instability: four windows of 6 rather than three of 8 the
// stretch at step 1102, the load's own growth the one at step 2412 (fsi_jitter_test).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "fish/backend.h"

namespace fish::fsi {

struct Jitter {
  std::size_t body = 0;  // model order
  double share = 0;      // J / S in the last window
  double growth = 0;     // J's growth over the windows (last / first)
  int steps = 0;         // the steps the windows cover
};

class JitterWatch {
 public:
  explicit JitterWatch(std::size_t bodies, int window = 6, int windows = 4, double share = 0.5, double growth = 1.5,
                       double size_growth = 2);
  // The loads after an accepted step, one per body. Returns what it found the first time a body
  // shows the signature (the worst such body of that step); nothing before or after.
  std::optional<Jitter> add(const std::vector<fish_wrench>& loads);
  int steps() const { return window_ * windows_; }  // the steps its windows cover

 private:
  int window_, windows_;
  double share_, growth_, size_growth_;
  long count_ = 0;
  bool told_ = false;
  std::vector<std::vector<double>> history_;  // per body, 6 components per step, the last steps
};

}  // namespace fish::fsi
