#include "fish/fsi/jitter.hpp"

#include <cmath>
#include <stdexcept>

namespace fish::fsi {

JitterWatch::JitterWatch(std::size_t bodies, int window, int windows, double share, double growth, double size_growth)
    : window_(window), windows_(windows), share_(share), growth_(growth), size_growth_(size_growth), history_(bodies) {
  if (window < 2 || windows < 2 || !(share > 0) || !(growth > 1) || !(size_growth >= 0))
    throw std::invalid_argument("JitterWatch: window >= 2, windows >= 2, share > 0, growth > 1 and size_growth >= 0 expected");
}

std::optional<Jitter> JitterWatch::add(const std::vector<fish_wrench>& loads) {
  if (loads.size() != history_.size()) throw std::invalid_argument("JitterWatch: one load per body expected");
  // The samples the windows need: windows x window steps, and the two before for the differences.
  const std::size_t kept = static_cast<std::size_t>(window_ * windows_ + 2) * 6;
  for (std::size_t b = 0; b < loads.size(); ++b) {
    std::vector<double>& h = history_[b];
    h.insert(h.end(), loads[b].force, loads[b].force + 3);
    h.insert(h.end(), loads[b].moment, loads[b].moment + 3);
    if (h.size() > kept) h.erase(h.begin(), h.begin() + static_cast<std::ptrdiff_t>(h.size() - kept));
  }
  ++count_;
  if (told_ || count_ < window_ * windows_ + 2) return std::nullopt;
  std::optional<Jitter> worst;
  for (std::size_t b = 0; b < history_.size(); ++b) {
    const std::vector<double>& h = history_[b];
    std::vector<double> jitter(static_cast<std::size_t>(windows_)), size(static_cast<std::size_t>(windows_));
    bool fast = true;
    for (int w = 0; w < windows_ && fast; ++w) {
      double j = 0, s = 0;
      for (int k = 0; k < window_; ++k) {
        const std::size_t n = static_cast<std::size_t>(2 + w * window_ + k);  // step index in the history
        for (int c = 0; c < 6; ++c) {
          const double x = h[6 * n + c], x1 = h[6 * (n - 1) + c], x2 = h[6 * (n - 2) + c];
          const double d2 = x - 2 * x1 + x2;
          j += d2 * d2, s += x * x;
        }
      }
      j = std::sqrt(j), s = std::sqrt(s);
      jitter[static_cast<std::size_t>(w)] = j, size[static_cast<std::size_t>(w)] = s;
      fast = s > 0 && j >= share_ * s && (w == 0 || j >= growth_ * jitter[static_cast<std::size_t>(w - 1)]);
      // The load itself grows too: a burst of jitter on a load that passes through zero, or
      // spikes as a body's surface crosses grid lines, do not.
      if (fast && w == windows_ - 1 && size[static_cast<std::size_t>(w)] < size_growth_ * size[0]) fast = false;
      if (fast && w == windows_ - 1) {
        const Jitter found{b, j / s, j / jitter[0], window_ * windows_};
        if (!worst || found.growth > worst->growth) worst = found;
      }
    }
  }
  if (worst) told_ = true;
  return worst;
}

}  // namespace fish::fsi
