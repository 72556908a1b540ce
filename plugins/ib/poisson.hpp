// The pressure Poisson equation L p = b on the cell centres of a Grid<D>, L the second-order
// Laplacian (2D + 1 points), solved by geometric multigrid: V-cycles of red-black
// Gauss-Seidel, restriction by the average of the 2^D children, cell-centred (bi/tri)linear
// prolongation (orders 1 + 2 > 2, so the convergence factor does not degrade with the grid).
// Each axis is periodic or has ends of zero gradient (Neumann) or of zero value (homogeneous
// Dirichlet, on the end face: the ghost the source's negative, at every level); with no Dirichlet
// end the problem is singular, b's mean is removed and p's mean kept at zero. Coarsening stops
// when an axis cannot be halved; the coarsest grid is solved by conjugate gradients. With
// variable coefficients the V-cycles precondition conjugate gradients (krylov).
//
// Mixed precision (iterative refinement: the mixed-precision defect correction of Goeddeke,
// Strzodka & Turek, Int. J. Parallel Emergent Distrib. Syst. 22 (2007) 221): the answer, the
// right-hand side and the residual r = b - L p that the stop is judged on are doubles; each
// V-cycle solves for a correction e, L e = r, in single precision (every level's fields, the
// smoother, the transfers, the coarsest solve), and p += e in double. A float V-cycle reduces the
// error by the same factor as a double one while the error is far above float's rounding of it,
// and each cycle starts from the double residual of the double answer, so the answer converges
// to the same tolerance as an all-double solver (1e-10 relative in the tests, in the same number
// of V-cycles), each cycle moving half the bytes: a float sweep of the 3D bench's grid takes half
// the time of a double one (0.38 against 0.77 ns a cell, measured on its own).
//
// Inside, every level's fields are stored with each padded row along x split by the parity of
// its index X = x + ghosts: the even samples first, then the odd ones (Split). A colour's cells
// of a row are then contiguous, and so are their x neighbours (the other half), so the smoother's
// loops run on whole vectors instead of every other sample. solve takes and returns the usual
// layout; the arithmetic per cell is the same, and every sum is taken in the usual order, so the
// answer is the same bits as with the usual layout.
#pragma once

#include <array>
#include <type_traits>
#include <utility>
#include <vector>

#include "grid.hpp"

namespace fish::ib {

// Whether a level of n cells is halved to a coarser one: every axis even and at least 4.
template <int D>
bool halves(const Cell<D>& n) {
  for (int d = 0; d < D; ++d)
    if (n[d] % 2 != 0 || n[d] < 4) return false;
  return true;
}
// The cell counts of the coarsest level a grid of n cells coarsens to.
template <int D>
Cell<D> coarsest_cells(Cell<D> n) {
  while (halves<D>(n))
    for (int d = 0; d < D; ++d) n[d] /= 2;
  return n;
}

// Which ends of each axis hold p = 0 ([axis][0]: low, [1]: high); the others zero gradient.
template <int D>
using FixedEnds = std::array<std::array<bool, 2>, D>;

// A ghost and the sample it takes, times sign (-1 past a fixed end, the product past a corner
// of two: 1 or -1, so the copy is exact).
struct Mirror {
  std::size_t ghost, source;
  double sign;
};
// The first ghost layer of grid g as (ghost, source, sign) under the boundary rule: wrapped on
// periodic axes, mirrored on the others (zero gradient; negated past a fixed end, so that the
// value on the end face is zero); corners too. Usual layout.
template <int D>
std::vector<Mirror> ghost_mirrors(const Grid<D>& g, const std::array<bool, D>& periodic, const FixedEnds<D>& fixed);

template <int D>
class Multigrid {
 public:
  Multigrid(const Grid<D>& g, std::array<bool, D> periodic, FixedEnds<D> fixed = {});
  // Whether some end holds p = 0 (the problem is then not singular).
  bool fixed() const { return !singular_; }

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
  // The last solve's residual over max|b| (its tolerance's unit; 0 when b is 0), and whether it
  // reached its tolerance (false: it stopped above it, at max_cycles or stalled).
  double last_relative_residual() const { return relative_; }
  bool last_converged() const { return converged_; }

 private:
  // The split layout of a grid's samples: the flat index of the usual layout's sample k.
  struct Split {
    std::size_t row, half;  // samples a padded row (stride[1]); even samples in it, (row + 1) / 2
    explicit Split(const Grid<D>& g) : row(static_cast<std::size_t>(g.stride[1])), half((row + 1) / 2) {}
    std::size_t at(std::size_t x_index, std::size_t row_start) const { return row_start + ((x_index & 1) ? half + (x_index >> 1) : (x_index >> 1)); }
    std::size_t operator()(std::size_t k) const { return at(k % row, k - k % row); }
  };
  // The V-cycles' precision.
  using Real = float;
  using Fine = FieldOf<Real>;
  struct Level {
    Grid<D> g;
    Fine p, b, r;  // the level's correction, its right-hand side, its residual
    // (ghost, its source), grouped by the source's plane (the last axis's coordinate) and colour
    // (the red-black ordering's): group 2 m + c is shell[shell_group[2 m + c] .. [2 m + c + 1]).
    std::vector<Mirror> shell;
    std::vector<std::size_t> shell_group;
    std::array<Fine, D> beta;                 // variable coefficients (or empty)
    // Variable coefficients: per cell the sum of its faces' beta (0: a closed cell); per colour
    // of the red-black ordering the cells with a face whose beta is not 1 (the rest take the
    // constant-coefficient stencil), and room for their new values (colour 0's, then colour 1's).
    Fine diag;
    std::array<std::vector<std::size_t>, 2> irregular;
    std::array<std::vector<std::size_t>, 2> irregular_plane;  // plane m: [m] .. [m + 1] of irregular
    std::vector<Real> update;
  };
  // A field of grid g from the usual layout into the split one (split), or back.
  template <bool split, class In, class Out>
  static void reorder(const Grid<D>& g, const In* in, Out* out);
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
  // The first ghost layer of a field of level l's grid (split layout).
  template <class T>
  void refresh(const Level& l, std::vector<T, FieldAllocator<T>>& f) const;
  // The x neighbours (left, right) of the cell at split index s of grid g.
  static std::pair<std::size_t, std::size_t> x_neighbours(const Grid<D>& g, std::size_t s);
  // The shell of grid g grouped as Level::shell is (split indices), and the groups' offsets.
  std::pair<std::vector<Mirror>, std::vector<std::size_t>> grouped_shell(const Grid<D>& g) const;
  // One colour's half-sweep on one plane of level l, then the ghosts its cells are sources of.
  void half_sweep(Level& l, int plane, int colour) const;
  std::vector<Mirror> shell(const Grid<D>& g) const;
  void smooth(Level& l, int sweeps) const;
  // sum_faces beta x_n at cell k (split index) of grid g, in B's or X's precision, whichever is wider.
  template <class B, class X>
  static std::common_type_t<B, X> flux(const Grid<D>& g, const std::array<std::vector<B, FieldAllocator<B>>, D>& beta, const X* x, std::size_t k);
  // A level's r = b - L p on every cell, right after smooth (which leaves p's ghosts filled).
  void compute_residual(Level& l) const;
  // The residual again at level l's cells next to a solid, with coefficients beta and diag (the
  // level's own, or the finest grid's in double).
  template <class B, class Out>
  static void irregular_residual(const Level& l, const std::array<std::vector<B, FieldAllocator<B>>, D>& beta,
                                 const std::vector<B, FieldAllocator<B>>& diag, const B* x, const B* b, Out* r);
  // The finest grid's residual in double, b - L x (b == nullptr: -L x) on every cell into r (the
  // finest level's right-hand side for the next V-cycle, or a double field), x's ghosts filled
  // first; returns max |r| as stored.
  template <class Out>
  double residual(Field& x, const Field* b, std::vector<Out, FieldAllocator<Out>>& r) const;
  // x += the finest level's correction (add; else x = it), which is set back to 0 for the next
  // V-cycle.
  void correct(Field& x, bool add);
  void vcycle(std::size_t k);
  void coarsest(Level& l) const;
  bool open_cell(const Level& l, std::size_t k) const;
  int krylov(double stop, int max_cycles);

  std::array<bool, D> periodic_;
  FixedEnds<D> fixed_;
  bool singular_;
  std::vector<Mirror> usual_shell_;  // the finest grid's, the usual layout
  std::vector<char> open_;                                         // its open cells (usual layout)
  double open_count_ = 0;
  std::vector<Level> levels_;
  double last_ = 0;
  double relative_ = 0;
  bool converged_ = true;
  bool variable_ = false;
  // The finest grid in double (split layout): the answer, the right-hand side, with variable
  // coefficients beta and the sum of a cell's beta; krylov's vectors.
  Field x_, b_;
  std::array<Field, D> beta_;
  Field diag_;
  // set_solid's workspace, kept between calls: the coarse levels' beta and a level's diag in
  // double and the usual layout.
  std::vector<std::array<Field, D>> usual_beta_;
  Field usual_diag_;
  Field r_, z_, d_, nld_;
  Field x_entry_;  // the answer krylov was handed, restored if it ends farther from the solution
};

}  // namespace fish::ib
