// Named, versioned benchmark suites: fixed lists of generated scenarios,
// graded by family and UAV count, that a comparison and a table of
// best-known costs can name. An instance is a family, its options and an
// index, so it is the same scenario bit for bit on every run; changing any
// instance of a suite means a new suite version (a new name), never an edit,
// so that best-known costs stay attached to the scenarios they were found on.
//
// deconflict-v1: eight families at 5, 10, 20, 40 and 80 UAVs (head-on at 6
// instead of 5: it needs pairs), three instances per (family, UAV count):
//   random        the paper's side-to-side test set, its density (N/S = 0.5)
//   random-dense  the same traffic four times as dense (S = N/2, at least 5 m)
//   loops         closed 15- or 19-waypoint circuits through shared corridors
//   circle, sphere, crossing, grid, head-on   the structured families, each
//                 instance at another common speed and workspace size
// Random families draw instance k from their batch seed; the structured ones
// are fixed by their options, which differ between a cell's instances.
//
// deconflict-v2: every instance of deconflict-v1, unchanged and with the
// same names, then `urban` (outdoor delivery traffic over a 20 km city, an
// hour of departures, presence in_flight) at 1,000 and 10,000 flights, three
// instances each, drawn from the batch seed 2014.
#pragma once

#include "core/scenario.hpp"

#include <map>
#include <string>
#include <vector>

namespace deconflict {

struct SuiteInstance {
  std::string name;       // "<suite family>-<N>u-i<k>", e.g. "circle-20u-i1"; unique in its suite
  std::string family;     // the suite's family (random-dense is one)
  std::string generator;  // the generator family that builds it (random for random-dense)
  int uavs = 0;
  int index = 0;                          // k, within its (family, UAV count) cell
  std::map<std::string, double> options;  // every generator option given (uavs included)
};

struct SuiteSubset {
  std::vector<std::string> families;  // empty: all
  std::vector<int> uavs;              // empty: all
};

// The suites this build knows, newest last.
std::vector<std::string> suite_names();
// One line saying what a suite is for.
std::string suite_description(const std::string& suite);

// Every instance of `suite`, family by family, then by UAV count, then index.
// InputError naming the known suites for an unknown one.
std::vector<SuiteInstance> suite_instances(const std::string& suite);

// The instances of `suite` in `subset`. InputError for a family or a UAV
// count the suite does not have (naming those it has).
std::vector<SuiteInstance> suite_instances(const std::string& suite, const SuiteSubset& subset);

// The families of a suite, in its order.
std::vector<std::string> suite_families(const std::string& suite);

// The scenario of an instance, named after it.
Scenario suite_scenario(const SuiteInstance& instance);

}  // namespace deconflict
