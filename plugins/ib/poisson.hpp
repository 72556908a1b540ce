// The pressure Poisson equation L p = b on the cell centres of a Grid<D>, L the second-order
// Laplacian (2D + 1 points), solved by geometric multigrid: V-cycles of red-black
// Gauss-Seidel, restriction by the average of the 2^D children, cell-centred (bi/tri)linear
// prolongation (orders 1 + 2 > 2, so the convergence factor does not degrade with the grid).
// Each axis is periodic or has zero-gradient (Neumann) ends; with no other boundary the problem
// is singular, b's mean is removed and p's mean kept at zero. Coarsening stops when an axis cannot
// be halved; the coarsest grid is solved by conjugate gradients. With variable coefficients the
// V-cycles precondition conjugate gradients (krylov).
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
  int solve(std::vector<double>& p, const std::vector<double>& b, double tolerance, int max_cycles);


  void fill_ghosts(const Grid<D>& g, std::vector<double>& f) const;
  // Variable coefficients: div(beta grad p) = b with beta = 1 - chi per face (chi: a solid
  // fraction per face, the finest grid's layout), coarse faces the mean of their fine faces;
  // nullptr: beta = 1. Cells with no open face (all beta 0) are left at 0 with no residual.
  void set_solid(const std::array<std::vector<double>, D>* chi);
  double last_residual() const { return last_; }

 private:
  struct Level {
    Grid<D> g;
    std::vector<double> p, b, r;
    // (ghost, its source), grouped by the source's plane (the last axis's coordinate) and colour
    // (the red-black ordering's): group 2 m + c is shell[shell_group[2 m + c] .. [2 m + c + 1]).
    std::vector<std::pair<std::size_t, std::size_t>> shell;
    std::vector<std::size_t> shell_group;
    std::array<std::vector<double>, D> beta;                 // variable coefficients (or empty)
    // Variable coefficients: per cell the sum of its faces' beta (0: a closed cell); per colour
    // of the red-black ordering the cells with a face whose beta is not 1 (the rest take the
    // constant-coefficient stencil), and room for their new values.
    std::vector<double> diag;
    std::array<std::vector<std::size_t>, 2> irregular;
    std::array<std::vector<std::size_t>, 2> irregular_plane;  // plane m: [m] .. [m + 1] of irregular
    std::vector<double> update;
  };
  // The shell of grid g grouped as Level::shell is, and the groups' offsets.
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
  std::vector<Level> levels_;
  double last_ = 0;
  bool variable_ = false;
  std::vector<double> x_, r_, z_, d_, nld_, b_;  // krylov's vectors (the finest grid's layout)
};

}  // namespace fish::ib
