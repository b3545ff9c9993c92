// A plan index's plan with some of its UAVs (the free ones) taken out and
// placed again, one by one, on trajectories of the caller's own: what a
// planner placing a part's UAVs against every other UAV of a large plan
// sees (seeders/priority_planner.hpp). A free UAV not placed yet is seen by
// no query; once placed, queries see it where it was placed, and every
// other UAV where the index's plan has it.
//
// The index is not changed, so threads may share it, each placing with an
// overlay of its own (an overlay is for one thread at a time: its queries
// remember what they found); the overlay holds only what its free UAVs fly
// and a sparse grid of them on the index's cells (NearIndex::Layer), so it
// costs what the free UAVs do, not what the plan's size does. Its answers are
// pairwise: a pair is judged as the scenario of the two alone would judge
// it (over the pair's own horizon), as the planner's pairwise checks are.
// Only for an index whose detector is the exact one.
#pragma once

#include "core/conflict.hpp"
#include "core/scenario.hpp"
#include "core/trajectory.hpp"
#include "detectors/exact_pair.hpp"
#include "detectors/near_index.hpp"
#include "detectors/plan_index.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace deconflict {

class PlanOverlay {
 public:
  // `free`: UAVs of the index's scenario, none placed yet. The index must
  // outlive the overlay.
  PlanOverlay(const PlanIndex& index, std::vector<int> free);

  const PlanIndex& index() const { return *index_; }
  // The free UAVs, ascending.
  const std::vector<int>& free() const { return free_; }
  bool is_free(int uav) const { return slot(uav).has_value(); }
  bool is_placed(int uav) const;
  // What the UAV flies here: where it was placed, or (not free, or free
  // and not placed) its trajectory in the index's plan.
  const Trajectory4D& trajectory(int uav) const;

  // Free UAV `uav` flies `trajectory` from now on (placed again if it was).
  void place(int uav, const Trajectory4D& trajectory);
  // Free UAV `uav` is not placed any more.
  void lift(int uav);
  // Every free UAV not placed.
  void lift_all();

  // The UAVs seen, but `uav` and those in `skip`, that `trajectory` flown by
  // `uav` conflicts with, in increasing index order; stops after more than
  // `limit` are found.
  std::vector<int> blockers(int uav, const Trajectory4D& trajectory, std::span<const int> skip,
                            std::size_t limit) const;
  // The conflicts of `trajectory` flown by `uav` with every UAV seen but
  // itself, pair by pair, in increasing order of the other UAV.
  std::vector<Conflict> conflicts(int uav, const Trajectory4D& trajectory) const;
  // Whether UAV `other` (seen) and `trajectory` flown by `uav` conflict.
  bool conflicts_with(int other, int uav, const Trajectory4D& trajectory) const;

 private:
  struct Own {
    Trajectory4D trajectory;
    std::vector<Vec3> velocity;
    detail::Aabb swept;
  };
  // The position of a free UAV among free_.
  std::optional<std::size_t> slot(int uav) const;
  detail::SweptFlight seen_flight(int uav) const;
  detail::SweptFlight flight_of(int uav, const Trajectory4D& trajectory, const std::vector<Vec3>& velocity) const;
  // The UAVs seen near `trajectory` flown by `uav`, ascending, without it.
  std::vector<int> seen_near(int uav, const Trajectory4D& trajectory) const;
  // Appends the UAVs seen in one cell of the index's grid.
  void seen_in(const NearIndex::QueryCell& cell, std::vector<int>& out) const;

  // The UAVs seen in each cell of one slice that queries looked at since
  // the overlay last changed: the candidates of one UAV look at mostly the
  // same cells (at other heights, a little earlier or later), so each is
  // looked up in the index and the layer once.
  class SeenCells {
   public:
    // Appends what cell `key` holds, which fill(out) appends the first time.
    template <class Fill>
    void append(std::uint64_t key, std::vector<int>& out, Fill&& fill);
    // Every cell forgotten.
    void clear();

   private:
    struct Slot {
      std::uint64_t key = 0;
      std::uint32_t stamp = 0;  // the slot holds a cell when it is stamp_
      std::uint32_t count = 0;
      std::size_t begin = 0;  // the cell's UAVs are uavs_[begin, begin + count)
    };
    static std::size_t home(std::uint64_t key, std::size_t mask) {
      return static_cast<std::size_t>(key * 0x9E3779B97F4A7C15ULL >> 32) & mask;
    }
    void grow();
    std::vector<Slot> slots_;  // a power of two of them, or none
    std::vector<int> uavs_;
    std::uint32_t stamp_ = 1;
    std::size_t cells_ = 0;
  };

  const PlanIndex* index_;
  std::vector<int> free_;
  std::vector<std::optional<Own>> own_;  // by slot
  NearIndex::Layer placed_;
  mutable SeenCells seen_cells_;
  mutable std::vector<NearIndex::QueryCell> query_;  // a query's cells, kept for its allocation
};

}  // namespace deconflict
