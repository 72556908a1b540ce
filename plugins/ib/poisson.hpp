// The pressure Poisson equation L p = b on the cell centres of a Grid<D>, L the second-order
// Laplacian (2D + 1 points), solved by geometric multigrid: V-cycles of red-black
// Gauss-Seidel, restriction by the average of the 2^D children, cell-centred (bi/tri)linear
// prolongation (orders 1 + 2 > 2, so the convergence factor does not degrade with the grid).
// Each axis is periodic or has zero-gradient (Neumann) ends; with no other boundary the problem
// is singular, b's mean is removed and p's mean kept at zero. Coarsening stops when an axis cannot
// be halved; the coarsest grid is solved by conjugate gradients. With variable coefficients the
// V-cycles precondition conjugate gradients (krylov).
//
// Inside, every level's fields are stored with each padded row along x split by the parity of
// its index X = x + ghosts: the even samples first, then the odd ones (Split). A colour's cells
// of a row are then contiguous, and so are their x neighbours (the other half), so the smoother's
// loops run on whole vectors instead of every other sample. solve takes and returns the usual
// layout; the arithmetic per cell is the same, and every sum is taken in the usual order, so the
// answer is the same bits as with the usual layout.
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "grid.hpp"

namespace fish::ib {

template <int D>
class Multigrid {
 public:
  Multigrid(const Grid<D>& g, std::array<bool, D> periodic);

  // Solves until the residual's max norm is below tolerance x max|b| (or max_cycles V-cycles);
  // p holds the first guess and the answer (interior; ghosts filled). Returns the cycles taken.
  int solve(Field& p, const Field& b, double tolerance, int max_cycles);


  // Fills the first ghost layer of f (the usual layout) by the boundary rule (for the finest
  // grid from the pairs listed once).
  void fill_ghosts(const Grid<D>& g, Field& f) const;
  // Variable coefficients: div(beta grad p) = b with beta = 1 - chi per face (chi: a solid
  // fraction per face, the finest grid's layout), coarse faces the mean of their fine faces;
  // nullptr: beta = 1. Cells with no open face (all beta 0) are left at 0 with no residual.
  void set_solid(const std::array<Field, D>* chi);
  double last_residual() const { return last_; }

 private:
  // The split layout of a grid's samples: the flat index of the usual layout's sample k.
  struct Split {
    std::size_t row, half;  // samples a padded row (stride[1]); even samples in it, (row + 1) / 2
    explicit Split(const Grid<D>& g) : row(static_cast<std::size_t>(g.stride[1])), half((row + 1) / 2) {}
    std::size_t at(std::size_t x_index, std::size_t row_start) const { return row_start + ((x_index & 1) ? half + (x_index >> 1) : (x_index >> 1)); }
    std::size_t operator()(std::size_t k) const { return at(k % row, k - k % row); }
  };
  struct Level {
    Grid<D> g;
    Field p, b, r;
    // (ghost, its source), grouped by the source's plane (the last axis's coordinate) and colour
    // (the red-black ordering's): group 2 m + c is shell[shell_group[2 m + c] .. [2 m + c + 1]).
    std::vector<std::pair<std::size_t, std::size_t>> shell;
    std::vector<std::size_t> shell_group;
    std::array<Field, D> beta;                 // variable coefficients (or empty)
    // Variable coefficients: per cell the sum of its faces' beta (0: a closed cell); per colour
    // of the red-black ordering the cells with a face whose beta is not 1 (the rest take the
    // constant-coefficient stencil), and room for their new values.
    Field diag;
    std::array<std::vector<std::size_t>, 2> irregular;
    std::array<std::vector<std::size_t>, 2> irregular_plane;  // plane m: [m] .. [m + 1] of irregular
    std::vector<double> update;
  };
  // A field of grid g from the usual layout into the split one (split), or back.
  template <bool split>
  static void reorder(const Grid<D>& g, const double* in, double* out);
  // f(k, s) for every interior cell, k its index in the usual layout and s in the split one; and
  // a reduction in parallel_reduce's order (so the same bits).
  template <class F>
  static void split_cells(const Grid<D>& g, F&& f);
  template <class F, class Combine>
  static double split_reduce(const Grid<D>& g, double identity, Combine combine, F&& f);
  template <class F>
  static double split_sum(const Grid<D>& g, F&& f);
  template <class F>
  static double split_max(const Grid<D>& g, F&& f);
  // The first ghost layer of a level's field (split layout).
  void refresh(const Level& l, Field& f) const;
  // The x neighbours (left, right) of the cell at split index s of level l.
  static std::pair<std::size_t, std::size_t> x_neighbours(const Level& l, std::size_t s);
  // The shell of grid g grouped as Level::shell is (split indices), and the groups' offsets.
  std::pair<std::vector<std::pair<std::size_t, std::size_t>>, std::vector<std::size_t>> grouped_shell(const Grid<D>& g) const;
  // One colour's half-sweep on one plane of level l, then the ghosts its cells are sources of.
  void half_sweep(Level& l, int plane, int colour) const;
  std::vector<std::pair<std::size_t, std::size_t>> shell(const Grid<D>& g) const;
  void smooth(Level& l, int sweeps) const;
  double flux(const Level& l, const double* x, std::size_t k) const;
  // r = b - L p on every cell; returns max |r| (0 unless want_max).
  // fill: the ghosts of l.p first (not needed right after smooth, which leaves them filled).
  double compute_residual(Level& l, bool want_max = true, bool fill = true) const;
  void vcycle(std::size_t k);
  void coarsest(Level& l) const;
  bool open_cell(const Level& l, std::size_t k) const;
  int krylov(double stop, int max_cycles);

  std::array<bool, D> periodic_;
  std::vector<std::pair<std::size_t, std::size_t>> usual_shell_;  // the finest grid's, the usual layout
  std::vector<char> open_;                                         // its open cells (usual layout)
  double open_count_ = 0;
  std::vector<Level> levels_;
  double last_ = 0;
  bool variable_ = false;
  Field x_, r_, z_, d_, nld_, b_;  // krylov's vectors (the finest grid's layout)
};

}  // namespace fish::ib
