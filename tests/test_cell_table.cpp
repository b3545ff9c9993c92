// The compact layout of a near-index layer: CellTable (detectors/cell_table.hpp)
// holds what a set of (cell, UAV) pairs holds through random inserts and
// erases, across its rehashes; and a NearIndex::Layer, through random puts
// and erases, answers every query as an index built afresh on the plan its
// UAVs fly does, restricted to them.
#include "detectors/cell_table.hpp"
#include "detectors/near_index.hpp"
#include "generators/families.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace deconflict {
namespace {

std::multiset<int> cell_of(const CellTable& table, std::uint64_t key) {
  std::vector<int> out;
  table.append(key, out);
  return {out.begin(), out.end()};
}

std::multiset<int> cell_of(const std::set<std::pair<std::uint64_t, int>>& model, std::uint64_t key) {
  std::multiset<int> out;
  for (auto it = model.lower_bound({key, 0}); it != model.end() && it->first == key; ++it) out.insert(it->second);
  return out;
}

TEST(CellTable, HoldsWhatASetOfPairsHolds) {
  std::mt19937_64 rng(7);
  // Few keys, so that cells hold several UAVs and probes run long; the
  // largest key and UAV, so that packing loses nothing.
  const std::uint64_t top = (std::uint64_t{1} << CellTable::kKeyBits) - 1;
  const int last_uav = (1 << CellTable::kUavBits) - 1;
  const auto random_key = [&] {
    const std::uint64_t k = rng() % 3000;
    return k == 0 ? top : k * 977;
  };
  const auto random_uav = [&] { return rng() % 50 == 0 ? last_uav : static_cast<int>(rng() % 40); };
  CellTable table;
  std::set<std::pair<std::uint64_t, int>> model;
  for (int round = 0; round < 40; ++round) {
    // Growing rounds, then shrinking ones, so that erased marks pile up and are cleared.
    const bool growing = round % 10 < 6;
    for (int op = 0; op < 4000; ++op) {
      const std::uint64_t key = random_key();
      const int uav = random_uav();
      if (rng() % 100 < (growing ? 70u : 25u)) {
        table.insert(key, uav);
        model.emplace(key, uav);
      } else {
        table.erase(key, uav);
        model.erase({key, uav});
      }
    }
    ASSERT_EQ(table.size(), model.size()) << "round " << round;
    ASSERT_EQ(table.empty(), model.empty());
    for (int q = 0; q < 500; ++q) {
      const std::uint64_t key = random_key();
      ASSERT_EQ(cell_of(table, key), cell_of(model, key)) << "round " << round << ", key " << key;
    }
  }
  for (const auto& [key, uav] : std::vector<std::pair<std::uint64_t, int>>(model.begin(), model.end()))
    table.erase(key, uav);
  EXPECT_TRUE(table.empty());
  EXPECT_TRUE(cell_of(table, top).empty());
}

Scenario dense_scenario(Presence presence) {
  Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 60}, {"seed", 5}, {"size", 30}}), 0);
  sc.presence = presence;
  return sc;
}

// `t` moved by (dx, dy), its times kept.
Trajectory4D shifted(const Trajectory4D& t, double dx, double dy) {
  Trajectory4D out = t;
  for (Point4D& p : out.points()) {
    p.p.x() += dx;
    p.p.y() += dy;
  }
  return out;
}

std::set<int> near_set(const NearIndex& index, const Trajectory4D& t, const Envelope& e, double margin, int slop) {
  std::vector<int> out;
  index.near(t, e, margin, slop, out);
  return {out.begin(), out.end()};
}

std::set<int> layer_set(const NearIndex::Layer& layer, const Trajectory4D& t, const Envelope& e, double margin,
                        int slop) {
  std::vector<int> out;
  layer.near(t, e, margin, slop, out);
  return {out.begin(), out.end()};
}

TEST(NearIndexLayer, AnswersAsAFreshIndexOfItsUavs) {
  for (const Presence presence : {Presence::in_flight, Presence::always}) {
    const Scenario sc = dense_scenario(presence);
    const Solution nominal = nominal_plan(sc);
    const NearIndex layout(sc, nominal, 0.0);
    NearIndex::Layer layer(layout);
    std::map<int, Trajectory4D> flown;  // what the layer's UAVs fly
    std::mt19937_64 rng(11);
    const auto offset = [&] { return static_cast<double>(rng() % 21) - 10.0; };
    for (int round = 0; round < 30; ++round) {
      for (int op = 0; op < 12; ++op) {
        const int uav = static_cast<int>(rng() % static_cast<std::uint64_t>(sc.size()));
        if (rng() % 4 == 0) {
          layer.erase(uav);
          flown.erase(uav);
        } else {
          // Times kept: the plan's horizon, and so the slices, stay those of the layout.
          const Trajectory4D t = shifted(nominal.trajectories[static_cast<std::size_t>(uav)], offset(), offset());
          layer.put(uav, t);
          flown.insert_or_assign(uav, t);
        }
      }
      ASSERT_EQ(layer.empty(), flown.empty());
      Solution plan = nominal;
      for (const auto& [uav, t] : flown) plan.trajectories[static_cast<std::size_t>(uav)] = t;
      const NearIndex fresh(sc, plan, 0.0);
      for (int q = 0; q < sc.size(); ++q) {
        const Trajectory4D t = shifted(nominal.trajectories[static_cast<std::size_t>(q)], offset(), offset());
        const Envelope& e = sc.uavs[static_cast<std::size_t>(q)].envelope;
        const double margin = q % 3 == 0 ? 2.0 : 0.0;
        const int slop = q % 2;
        std::set<int> expected;
        for (const int j : near_set(fresh, t, e, margin, slop))
          if (flown.contains(j)) expected.insert(j);
        ASSERT_EQ(layer_set(layer, t, e, margin, slop), expected) << "round " << round << ", query " << q;
      }
    }
  }
}

}  // namespace
}  // namespace deconflict
