// The nearest element of a surface to a point: a bounding-box tree over the elements (median
// split of their centres along the widest axis, up to 4 elements a leaf), searched depth first,
// the nearer child first, a branch dropped when its box is farther than the best distance so far
// (plus a slack against rounding). Ties go to the lower element index, so the answer is the same
// whatever order the branches are searched in, and the same as a scan of every element. A surface
// that deforms keeps its tree and refits it (each node's box recomputed from its elements' new
// boxes, the hierarchy as built): the tree only prunes, so the answers stay exact, and only the
// pruning loosens if the elements move far from where the split put them.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

namespace fish::ib {

class ElementTree {
 public:
  using Point = std::array<double, 3>;
  // Each element's bounding box, lo[i] .. hi[i].
  ElementTree(std::vector<Point> lo, std::vector<Point> hi) : lo_(std::move(lo)), hi_(std::move(hi)), order_(lo_.size()) {
    std::iota(order_.begin(), order_.end(), std::int32_t{0});
    if (order_.empty()) return;
    nodes_.resize(1);
    build(0, 0, static_cast<std::int32_t>(order_.size()), 0);
  }

  // New boxes for the same elements (as many as built with): the nodes' boxes recomputed, children
  // before parents (every node's children sit after it), the splits kept.
  void refit(std::vector<Point> lo, std::vector<Point> hi) {
    if (lo.size() != lo_.size() || hi.size() != hi_.size()) throw std::invalid_argument("refit: as many element boxes as the tree was built with are needed");
    lo_ = std::move(lo), hi_ = std::move(hi);
    for (std::size_t i = nodes_.size(); i-- > 0;) {
      Node& n = nodes_[i];
      n.lo.fill(HUGE_VAL), n.hi.fill(-HUGE_VAL);
      const auto grow = [&](const Point& l, const Point& h) {
        for (int d = 0; d < 3; ++d) n.lo[d] = std::min(n.lo[d], l[d]), n.hi[d] = std::max(n.hi[d], h[d]);
      };
      if (n.count > 0) {
        for (std::int32_t k = n.first; k < n.first + n.count; ++k) {
          const std::size_t e = static_cast<std::size_t>(order_[static_cast<std::size_t>(k)]);
          grow(lo_[e], hi_[e]);
        }
      } else {
        for (std::int32_t c = n.first; c < n.first + 2; ++c) grow(nodes_[static_cast<std::size_t>(c)].lo, nodes_[static_cast<std::size_t>(c)].hi);
      }
    }
  }

  struct Nearest {
    std::int32_t element = -1;  // -1: none nearer than the bound
    double distance;
  };
  // The element e nearest to q of those with distance(e) < bound, distance(e) the exact distance
  // from q to element e (never less than the distance to its box).
  template <class F>
  Nearest nearest(const Point& q, double bound, double slack, F&& distance) const {
    Nearest best{-1, bound};
    if (nodes_.empty()) return best;
    // Nodes to search with their squared distance from q (computed once, when pushed).
    std::pair<std::int32_t, double> stack[128];
    int top = 0;
    stack[top++] = {0, gap(nodes_[0].lo, nodes_[0].hi, q)};
    while (top > 0) {
      const auto [id, far] = stack[--top];
      const Node& n = nodes_[static_cast<std::size_t>(id)];
      if (far > (best.distance + slack) * (best.distance + slack)) continue;
      if (n.count > 0) {
        for (std::int32_t i = n.first; i < n.first + n.count; ++i) {
          const std::int32_t e = order_[static_cast<std::size_t>(i)];
          if (gap(lo_[static_cast<std::size_t>(e)], hi_[static_cast<std::size_t>(e)], q) > (best.distance + slack) * (best.distance + slack)) continue;
          const double d = distance(e);
          if (d < best.distance || (d == best.distance && best.element >= 0 && e < best.element)) best = {e, d};
        }
        continue;
      }
      // The farther child goes on the stack first, so the nearer is searched first.
      const std::int32_t a = n.first, b = n.first + 1;
      const Node &na = nodes_[static_cast<std::size_t>(a)], &nb = nodes_[static_cast<std::size_t>(b)];
      const double ga = gap(na.lo, na.hi, q), gb = gap(nb.lo, nb.hi, q);
      if (ga <= gb) {
        stack[top++] = {b, gb}, stack[top++] = {a, ga};
      } else {
        stack[top++] = {a, ga}, stack[top++] = {b, gb};
      }
    }
    return best;
  }

 private:
  struct Node {
    Point lo, hi;
    std::int32_t first = 0, count = 0;  // a leaf: order_[first ..+ count]; else children first, first + 1
  };
  // The squared distance from q to the box lo .. hi.
  static double gap(const Point& lo, const Point& hi, const Point& q) {
    double s = 0;
    for (int d = 0; d < 3; ++d) {
      const double g = std::max({lo[d] - q[d], 0.0, q[d] - hi[d]});
      s += g * g;
    }
    return s;
  }
  // Builds the subtree of order_[begin, end) into node slot (children go side by side at the end).
  void build(std::size_t slot, std::int32_t begin, std::int32_t end, int depth) {
    Node n;
    n.lo.fill(HUGE_VAL), n.hi.fill(-HUGE_VAL);
    Point clo, chi;
    clo.fill(HUGE_VAL), chi.fill(-HUGE_VAL);
    for (std::int32_t i = begin; i < end; ++i) {
      const std::size_t e = static_cast<std::size_t>(order_[static_cast<std::size_t>(i)]);
      for (int d = 0; d < 3; ++d) {
        n.lo[d] = std::min(n.lo[d], lo_[e][d]), n.hi[d] = std::max(n.hi[d], hi_[e][d]);
        const double c = 0.5 * (lo_[e][d] + hi_[e][d]);
        clo[d] = std::min(clo[d], c), chi[d] = std::max(chi[d], c);
      }
    }
    if (end - begin <= 4 || depth >= 60) {
      n.first = begin, n.count = end - begin;
      nodes_[slot] = n;
      return;
    }
    int axis = 0;
    for (int d = 1; d < 3; ++d)
      if (chi[d] - clo[d] > chi[axis] - clo[axis]) axis = d;
    const std::int32_t mid = begin + (end - begin) / 2;
    const auto centre = [&](std::int32_t e) { return lo_[static_cast<std::size_t>(e)][axis] + hi_[static_cast<std::size_t>(e)][axis]; };
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](std::int32_t x, std::int32_t y) { return centre(x) < centre(y) || (centre(x) == centre(y) && x < y); });
    const std::size_t children = nodes_.size();
    nodes_.resize(children + 2);
    n.first = static_cast<std::int32_t>(children), n.count = 0;
    nodes_[slot] = n;
    build(children, begin, mid, depth + 1);
    build(children + 1, mid, end, depth + 1);
  }

  std::vector<Point> lo_, hi_;
  std::vector<std::int32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace fish::ib
