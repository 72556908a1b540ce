// The ib backend's nearest-element search (plugins/ib/nearest.hpp) against a scan of every
// element: random segments and points (seeded), the bound, ties going to the lower index, and a refitted tree.
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "nearest.hpp"

using fish::ib::ElementTree;
using Point = ElementTree::Point;

namespace {

double segment_distance(const Point& p, const Point& a, const Point& b) {
  double ab2 = 0, t = 0;
  for (int d = 0; d < 3; ++d) ab2 += (b[d] - a[d]) * (b[d] - a[d]), t += (p[d] - a[d]) * (b[d] - a[d]);
  t = ab2 > 0 ? std::clamp(t / ab2, 0.0, 1.0) : 0.0;
  double s = 0;
  for (int d = 0; d < 3; ++d) s += std::pow(p[d] - (a[d] + t * (b[d] - a[d])), 2);
  return std::sqrt(s);
}

// Each segment's bounding box.
void boxes_of(const std::vector<Point>& a, const std::vector<Point>& b, std::vector<Point>& lo, std::vector<Point>& hi) {
  lo.clear(), hi.clear();
  for (std::size_t i = 0; i < a.size(); ++i) {
    Point l, h;
    for (int d = 0; d < 3; ++d) l[d] = std::min(a[i][d], b[i][d]), h[d] = std::max(a[i][d], b[i][d]);
    lo.push_back(l), hi.push_back(h);
  }
}

// 2,000 random points in [low, low + span]^3, half searched unbounded and half within 0.05: the
// tree finds the element a scan of the segments a[i] b[i] finds (ties to the lower index), at
// the same distance. Returns how many searches found one.
int expect_finds_what_a_scan_finds(const ElementTree& tree, const std::vector<Point>& a, const std::vector<Point>& b, std::mt19937& rng,
                                   double low, double span) {
  std::uniform_real_distribution<double> u(0, 1);
  int found = 0;
  for (int n = 0; n < 2000; ++n) {
    const Point p{low + span * u(rng), low + span * u(rng), low + span * u(rng)};
    const double bound = n % 2 ? 0.05 : HUGE_VAL;
    std::int32_t best = -1;
    double best_d = bound;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double d = segment_distance(p, a[i], b[i]);
      if (d < best_d) best = static_cast<std::int32_t>(i), best_d = d;
    }
    const auto got = tree.nearest(p, bound, 1e-12, [&](std::int32_t e) {
      return segment_distance(p, a[static_cast<std::size_t>(e)], b[static_cast<std::size_t>(e)]);
    });
    EXPECT_EQ(got.element, best) << "point " << n;
    if (best >= 0) {
      EXPECT_EQ(got.distance, best_d);
      ++found;
    }
  }
  return found;
}

}  // namespace

TEST(IbNearest, FindsWhatAScanFinds) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1), step(-0.05, 0.05);
  std::vector<Point> a, b, lo, hi;
  for (int i = 0; i < 500; ++i) {
    const Point p{u(rng), u(rng), u(rng)}, q{p[0] + step(rng), p[1] + step(rng), p[2] + step(rng)};
    a.push_back(p), b.push_back(q);
  }
  // Repeats of earlier segments: equal distances, which the lower index must win.
  for (int i = 0; i < 50; ++i) a.push_back(a[static_cast<std::size_t>(10 * i)]), b.push_back(b[static_cast<std::size_t>(10 * i)]);
  boxes_of(a, b, lo, hi);
  const ElementTree tree(lo, hi);
  const int found = expect_finds_what_a_scan_finds(tree, a, b, rng, -0.1, 1.2);
  EXPECT_GT(found, 1000);  // every unbounded search and some bounded ones
  // No elements: nothing found.
  const ElementTree empty({}, {});
  EXPECT_EQ(empty.nearest({0, 0, 0}, HUGE_VAL, 0, [](std::int32_t) { return 0.0; }).element, -1);
}

// A deforming surface keeps its tree and refits it (plugins/ib/body.cpp): after the elements have
// moved far from where the tree's splits put them (each shifted by up to half the unit box, so
// the splits no longer separate them), the refitted tree still finds what a scan finds.
TEST(IbNearest, ARefittedTreeFindsWhatAScanFinds) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1), step(-0.05, 0.05), move(-0.5, 0.5);
  std::vector<Point> a, b;
  for (int i = 0; i < 400; ++i) {
    const Point p{u(rng), u(rng), u(rng)}, q{p[0] + step(rng), p[1] + step(rng), p[2] + step(rng)};
    a.push_back(p), b.push_back(q);
  }
  std::vector<Point> lo, hi;
  boxes_of(a, b, lo, hi);
  ElementTree tree(lo, hi);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Point shift{move(rng), move(rng), move(rng)};
    for (int d = 0; d < 3; ++d) a[i][d] += shift[d], b[i][d] += shift[d];
  }
  boxes_of(a, b, lo, hi);
  tree.refit(lo, hi);
  EXPECT_GT(expect_finds_what_a_scan_finds(tree, a, b, rng, -0.5, 2), 1000);
  // A refit with another number of elements is refused.
  lo.pop_back(), hi.pop_back();
  EXPECT_THROW(tree.refit(lo, hi), std::invalid_argument);
}
