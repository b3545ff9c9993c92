// Where the broad phase (detectors/broad_phase.cpp) finds the pieces that may
// meet: the candidate pairs it gathers, the moving pieces of one slice by
// cell, and the index of the still pieces.
#pragma once

#include "detectors/broad_phase_pieces.hpp"

#include <cstdint>
#include <vector>

namespace deconflict::broad_phase_detail {

// Candidate pairs as (a << 32 | b) keys, a < b, in any order and repeated.
using PairKeys = std::vector<std::uint64_t>;

inline void add_pair(PairKeys& keys, int a, int b) {
  if (a > b) std::swap(a, b);
  keys.push_back((static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b));
}

struct Counts {
  std::size_t pieces = 0;
  std::size_t piece_pairs = 0;
  std::size_t motion_tests = 0;
};

// What one worker gathers over the slices it takes during one call.
struct SliceScratch {
  PairKeys keys;
  Counts counts;
};

// Two pieces whose boxes and times meet: a candidate pair when their
// motion says they may meet too.
inline void consider(const Piece& p, const Piece& q, PairKeys& keys, std::size_t& motion_tests) {
  if (p.uav == q.uav) return;
  ++motion_tests;
  if (may_meet(p, q)) add_pair(keys, p.uav, q.uav);
}

// The moving pieces of one slice by the cell of their low corner: cell c
// holds piece[begin[c], begin[c + 1]), with their boxes side by side in
// box[] for the scan. A piece spans at most two cells along x and y, so two
// whose boxes overlap are in the same cell or in neighbouring ones.
struct SliceGrid {
  struct Bounds {
    Float4 lo;
    Float4 hi;
    // Closed tests of box and time, without branches: their outcome is
    // close to a coin toss, so evaluating everything beats mispredicting.
    bool meets(const Bounds& o) const {
      return static_cast<bool>(static_cast<int>(all_less_equal(lo, o.hi)) & static_cast<int>(all_less_equal(o.lo, hi)));
    }
  };
  std::vector<std::uint32_t> begin;
  std::vector<Piece> piece;
  std::vector<Bounds> box;

  void build(const std::vector<Piece>& pieces, const Layout& layout) {
    const std::size_t cells = layout.plane();
    begin.assign(cells + 1, 0);
    for (const Piece& p : pieces) ++begin[layout.xy(p.ix0, p.iy0) + 1];
    for (std::size_t c = 0; c < cells; ++c) begin[c + 1] += begin[c];
    piece.resize(pieces.size());
    box.resize(pieces.size());
    for (const Piece& p : pieces) {
      const std::uint32_t at = begin[layout.xy(p.ix0, p.iy0)]++;
      piece[at] = p;
      box[at] = Bounds{p.lo, p.hi};
    }
    for (std::size_t c = cells; c > 0; --c) begin[c] = begin[c - 1];
    begin[0] = 0;
  }
};

// Still pieces by (x, y) cell, each in every cell its box spans, and each
// cell's sorted by the low end of their boxes along the axis on which the
// cell's stills spread most (the side of the square along which UAVs wait
// at their starts and goals, say), with the box around them all: a moving
// piece is cut to the time it spends in that box, and what it can meet
// there is one stretch of the sorted pieces.
class StillIndex {
 public:
  StillIndex(const std::vector<Piece>& still, const Layout& layout) : layout_(layout) {
    std::vector<std::uint32_t> begin(layout.plane() + 1, 0);
    for (const Piece& p : still)
      for (int iy = p.iy0; iy <= p.iy1; ++iy)
        for (int ix = p.ix0; ix <= p.ix1; ++ix) ++begin[layout.xy(ix, iy) + 1];
    for (std::size_t c = 0; c < layout.plane(); ++c) begin[c + 1] += begin[c];
    piece_.resize(begin.back());
    std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
    for (const Piece& p : still)
      for (int iy = p.iy0; iy <= p.iy1; ++iy)
        for (int ix = p.ix0; ix <= p.ix1; ++ix) piece_[fill[layout.xy(ix, iy)]++] = p;
    cell_.assign(layout.plane(), -1);
    for (std::size_t c = 0; c < layout.plane(); ++c)
      if (begin[c] < begin[c + 1]) add_cell(c, begin[c], begin[c + 1]);
  }

  // Calls f(still) for every still piece of cell (ix, iy) that may meet
  // moving piece p while p is within the cell's box of stills.
  template <class F>
  void near(const Piece& p, int ix, int iy, F&& f) const {
    const std::int32_t id = cell_[layout_.xy(ix, iy)];
    if (id < 0) return;
    const Cell& cell = cells_[static_cast<std::size_t>(id)];
    float lo = 0.0f;
    float hi = 0.0f;
    if (!reach_along(p, cell, lo, hi)) return;
    const int axis = cell.axis;
    const auto begin = piece_.begin() + cell.first;
    const auto end = piece_.begin() + cell.last;
    auto it =
        std::lower_bound(begin, end, lo - cell.widest, [axis](const Piece& s, float x) { return s.lo[axis] < x; });
    for (; it != end && it->lo[axis] <= hi; ++it) f(*it);
  }

  // Calls f(a, b, ix, iy) for every two still pieces of cell (ix, iy) whose
  // boxes overlap along the cell's axis.
  template <class F>
  void for_each_close_pair(F&& f) const {
    for (const Cell& cell : cells_) {
      const int axis = cell.axis;
      for (std::uint32_t a = cell.first; a + 1 < cell.last; ++a)
        for (std::uint32_t b = a + 1; b < cell.last && piece_[b].lo[axis] <= piece_[a].hi[axis]; ++b)
          f(piece_[a], piece_[b], cell.ix, cell.iy);
    }
  }

 private:
  struct Cell {
    std::uint32_t first = 0;
    std::uint32_t last = 0;
    Float4 lo{};  // the box of its pieces' boxes and times
    Float4 hi{};
    int ix = 0;
    int iy = 0;
    int axis = 0;
    float widest = 0.0f;  // the widest piece along axis
  };

  void add_cell(std::size_t c, std::uint32_t first, std::uint32_t last) {
    Cell cell;
    cell.ix = static_cast<int>(c % static_cast<std::size_t>(layout_.nx));
    cell.iy = static_cast<int>(c / static_cast<std::size_t>(layout_.nx));
    cell.first = first;
    cell.last = last;
    cell.lo = piece_[first].lo;
    cell.hi = piece_[first].hi;
    for (std::uint32_t e = first + 1; e < last; ++e) {
      cell.lo = cell.lo < piece_[e].lo ? cell.lo : piece_[e].lo;
      cell.hi = cell.hi > piece_[e].hi ? cell.hi : piece_[e].hi;
    }
    cell.axis = cell.hi[1] - cell.lo[1] > cell.hi[0] - cell.lo[0] ? 1 : 0;
    const int axis = cell.axis;
    std::sort(piece_.begin() + first, piece_.begin() + last,
              [axis](const Piece& p, const Piece& q) { return p.lo[axis] < q.lo[axis]; });
    for (std::uint32_t e = first; e < last; ++e)
      cell.widest = std::max(cell.widest, piece_[e].hi[axis] - piece_[e].lo[axis]);
    cell_[c] = static_cast<std::int32_t>(cells_.size());
    cells_.push_back(cell);
  }

  // Where along the cell's axis p's box can be while it is inside the
  // cell's box of stills: p's reference point moves in a straight line, so
  // on each axis p's box is within reach during one closed time range.
  // False when it never is. Rounding moves the ends by far less than the
  // prefilter slack they are widened by.
  static bool reach_along(const Piece& p, const Cell& cell, float& lo, float& hi) {
    double t0 = std::max(p.t0(), cell.lo[3]);
    double t1 = std::min(p.t1(), cell.hi[3]);
    if (t0 > t1) return false;
    const double slack = 2.0 * detail::kPrefilterSlack;
    for (int k = 0; k < 3; ++k) {
      // p's box on axis k at time t: c0 + v (t - p.t0) -+ (half + slack);
      // it reaches the cell's [lo, hi] while v (t - p.t0) lies in [below, above].
      const double reach = static_cast<double>(p.half[k]) + slack;
      const double below = static_cast<double>(cell.lo[k]) - reach - p.c0[k];
      const double above = static_cast<double>(cell.hi[k]) + reach - p.c0[k];
      if (p.v[k] == 0.0) {
        if (above < 0.0 || below > 0.0) return false;
        continue;
      }
      double x = p.t0() + below / p.v[k];
      double y = p.t0() + above / p.v[k];
      if (x > y) std::swap(x, y);
      t0 = std::max(t0, x);
      t1 = std::min(t1, y);
      if (t0 > t1) return false;
    }
    const int axis = cell.axis;
    const double a = p.c0[axis] + p.v[axis] * (t0 - p.t0());
    const double b = p.c0[axis] + p.v[axis] * (t1 - p.t0());
    const double reach = static_cast<double>(p.half[axis]) + 2.0 * slack;
    lo = down(std::min(a, b) - reach);
    hi = up(std::max(a, b) + reach);
    return true;
  }

  const Layout& layout_;
  std::vector<Piece> piece_;
  std::vector<std::int32_t> cell_;  // per (x, y) cell, its index in cells_, -1 without stills
  std::vector<Cell> cells_;
};

}  // namespace deconflict::broad_phase_detail
