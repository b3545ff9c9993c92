// Where every UAV of a whole plan is, coarsely and cheaply updated, for the
// resolution by parts (solver/decompose.hpp) and the plan index
// (detectors/plan_index.hpp): the horizontal box each UAV's
// reference point covers during each time slice, hashed by (slice, x cell,
// y cell). Two UAVs whose envelopes overlap at some instant have pieces in a
// common cell of that instant's slice (times outside the layout's horizon
// fall in its first or last slice), so a query with no margin and no slop
// misses no conflict; margin and slop widen it.
#pragma once

#include "core/scenario.hpp"
#include "core/solution.hpp"
#include "detectors/cell_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace deconflict {

class NearIndex {
 public:
  // `reach`: the largest margin queries will use (m); a cell is never narrower.
  NearIndex(const Scenario& scenario, const Solution& plan, double reach);

  // UAV `uav` now flies `trajectory`.
  void replace(int uav, const Trajectory4D& trajectory);
  // Every UAV now flies its trajectory of `plan`, on the same cells and
  // slices: what replace() of each UAV that moved gives, in one build (for
  // a change of a large share of the plan, which the index's own layer of
  // moved UAVs would hold beside the stale pieces).
  void rebuild(const Solution& plan);

  // Appends every UAV with a piece in a cell that some piece of `trajectory`
  // (flown with `envelope`, grown by `margin` horizontally) covers, in the
  // same slice or up to `slop` slices either side.
  void near(const Trajectory4D& trajectory, const Envelope& envelope, double margin, int slop,
            std::vector<int>& out) const;

  // near() a cell at a time, for callers that remember cells: cell (ix, iy)
  // during slices from..to and, for one slice (from == to), a number that
  // no other cell and slice has.
  struct QueryCell {
    int from;
    int to;
    int ix;
    int iy;
    std::uint64_t key;
  };
  // Appends the cells near() looks at for the same arguments.
  void query_cells(const Trajectory4D& trajectory, const Envelope& envelope, double margin, int slop,
                   std::vector<QueryCell>& out) const;
  // Appends the UAVs near() finds in one of them.
  void append_cell(const QueryCell& cell, std::vector<int>& out) const;

 private:
  // A UAV parked at a point over slices k0..k1 (the hovers of
  // Presence::always): one entry per cell instead of one per slice, since a
  // hover may span every slice of the horizon.
  struct Hover {
    int uav;
    int k0;
    int k1;
  };

 public:
  // The pieces of a few UAVs on an index's cells and slices, kept apart from
  // it: the UAVs an index's owner moved, or those a caller places on
  // trajectories of its own while threads share the index unchanged (a
  // planner placing a part's UAVs one by one, detectors/plan_overlay.hpp).
  // It costs what those UAVs' pieces do (about two words a piece, in a
  // CellTable), not the plan's size. The index must outlive it.
  class Layer {
   public:
    explicit Layer(const NearIndex& layout) : layout_(&layout) {}

    // `uav` (of the index's scenario) flies `trajectory`, whatever it flew here before.
    void put(int uav, const Trajectory4D& trajectory) { put_on(*layout_, uav, trajectory); }
    void erase(int uav) { erase_on(*layout_, uav); }
    bool empty() const { return flown_.empty(); }
    // NearIndex::near over this layer's UAVs only.
    void near(const Trajectory4D& trajectory, const Envelope& envelope, double margin, int slop,
              std::vector<int>& out) const;
    // NearIndex::append_cell over them.
    void append_cell(const QueryCell& cell, std::vector<int>& out) const { append(*layout_, cell, out); }

   private:
    friend class NearIndex;
    // The index's own layer of moved UAVs holds no pointer to it (an index
    // may be copied or moved): it passes itself.
    Layer() = default;
    void put_on(const NearIndex& layout, int uav, const Trajectory4D& trajectory);
    void erase_on(const NearIndex& layout, int uav);
    // Appends this layer's UAVs in the cell.
    void append(const NearIndex& layout, const QueryCell& cell, std::vector<int>& out) const;

    const NearIndex* layout_ = nullptr;
    CellTable cells_;                                               // by (slice, cell)
    std::unordered_map<std::uint64_t, std::vector<Hover>> hovers_;  // by cell (slice 0)
    // What each UAV in the layer flies: its pieces are found again from it
    // when it goes (a trajectory is a few points, its pieces hundreds).
    std::unordered_map<int, Trajectory4D> flown_;
  };

 private:
  // At most 4096 cells along each axis and 4096 slices: a (slice, cell) key
  // stays below 2^36 (CellTable::kKeyBits).
  static int cells_along(double extent, double cell) {
    const double n = std::ceil(extent / cell);
    if (!(n >= 1.0)) return 1;
    return static_cast<int>(std::min(n, 4096.0));
  }
  static int clamp_index(double f, int n) {
    if (!(f > 0.0)) return 0;
    if (f >= n - 1) return n - 1;
    return static_cast<int>(f);
  }
  int slice_of(double t) const { return clamp_index((t - h0_) / slice_, slices_); }
  // Slice k covers [begin, end]; the first and last reach out to infinity.
  double slice_begin(int k) const { return k == 0 ? -std::numeric_limits<double>::infinity() : h0_ + k * slice_; }
  double slice_end(int k) const {
    return k + 1 >= slices_ ? std::numeric_limits<double>::infinity() : h0_ + (k + 1) * slice_;
  }
  std::uint64_t key(int k, int ix, int iy) const {
    return (static_cast<std::uint64_t>(k) * static_cast<std::uint64_t>(ny_) + static_cast<std::uint64_t>(iy)) *
               static_cast<std::uint64_t>(nx_) +
           static_cast<std::uint64_t>(ix);
  }

  // Calls f(k0, k1, lo, hi) with the box of the reference point's positions
  // during slices k0..k1: one call per slice of flight, one per hover of
  // Presence::always over all the slices it spans; only for those that
  // reach into slices first..last.
  template <class F>
  void for_each_piece(const Trajectory4D& traj, F&& f, int first = 0,
                      int last = std::numeric_limits<int>::max()) const;

  template <class F>
  void for_each_cell(const Trajectory4D& traj, const Envelope& envelope, double margin, F&& f, int first = 0,
                     int last = std::numeric_limits<int>::max()) const;

  // Calls f(cell) for every cell a query covers, with the slices it looks
  // at there.
  template <class F>
  void for_each_query_cell(const Trajectory4D& traj, const Envelope& envelope, double margin, int slop,
                           F&& f) const;

  // The plan's pieces, sorted once: per (slice, cell) key, the UAVs flying
  // there. A flat layout, since a dense plan has tens of millions of pieces
  // and a node and a vector each made building and freeing the index the
  // larger part of a run; built a window of slices at a time, so that it
  // never holds more than a window's pieces beside the layout.
  void build(const Solution& plan);
  // Appends the UAVs of the base layout in cell (ix, iy) of the slice that
  // have not moved since.
  void append_base(int slice, int ix, int iy, std::vector<int>& out) const;

  const Scenario* scenario_;
  double cell_ = 1.0;
  double x0_ = 0.0;
  double y0_ = 0.0;
  int nx_ = 1;
  int ny_ = 1;
  double h0_ = 0.0;
  double slice_ = 1.0;
  int slices_ = 1;
  // The plan's pieces, CellTable::pack((slice, cell) key, UAV), sorted and
  // unique: one word each.
  std::vector<std::uint64_t> base_;
  // The pieces of row iy of slice k are base_[row_first_[r], row_first_[r + 1]),
  // r = k * ny_ + iy: a lookup searches a row, not a slice.
  std::vector<std::size_t> row_first_;
  std::unordered_map<std::uint64_t, std::vector<Hover>> base_hovers_;  // by cell (slice 0): UAVs parked there
  std::vector<char> moved_;  // per UAV: its base pieces are stale, its pieces are in moved_layer_
  Layer moved_layer_;
};

}  // namespace deconflict
