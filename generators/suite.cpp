#include "generators/suite.hpp"

#include "core/error.hpp"
#include "generators/families.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace deconflict {

namespace {

constexpr const char* kSuiteV1 = "deconflict-v1";
constexpr const char* kSuiteV2 = "deconflict-v2";
constexpr int kInstancesPerCell = 3;
// Batch seed of the random families (the paper's year).
constexpr double kSeedV1 = 2014.0;

// One family of a suite: its name, the generator that builds it, its UAV
// counts and the options of instance k at N UAVs.
struct SuiteFamily {
  std::string name;
  std::string generator;
  std::vector<int> uavs;
  std::map<std::string, double> (*options)(int uavs, int k);
};

// Instance k of a structured family flies at one of its common speeds in a
// square grown by one of these factors: the cell's instances differ in
// timing and density, not only in name.
constexpr double kGrowth[kInstancesPerCell] = {1.0, 1.15, 1.3};
constexpr double kSpeeds[kInstancesPerCell] = {1.0, 0.8, 1.25};
// The sphere's UAVs nearest the poles fly a fraction of the common speed:
// it must stay high for them to keep above the lowest speed.
constexpr double kSphereSpeeds[kInstancesPerCell] = {1.6, 1.8, 2.0};

// The options of instance k at N UAVs in a square of side `base` (m) before
// growth, rounded up to a whole metre.
std::map<std::string, double> structured(int uavs, int k, double base, const double (&speeds)[kInstancesPerCell]) {
  return {{"uavs", uavs}, {"size", std::ceil(base * kGrowth[k])}, {"speed", speeds[k]}};
}

const std::vector<int> kGraded = {5, 10, 20, 40, 80};

const std::vector<SuiteFamily>& families_v1() {
  static const std::vector<SuiteFamily> table = {
      // The paper's density: the generator's own size, 10 m up to 5 UAVs, 2 N m beyond.
      {"random", "random", kGraded,
       [](int n, int) { return std::map<std::string, double>{{"uavs", n}, {"seed", kSeedV1}}; }},
      {"random-dense", "random", kGraded,
       [](int n, int) {
         return std::map<std::string, double>{{"uavs", n}, {"seed", kSeedV1}, {"size", std::max(5.0, n / 2.0)}};
       }},
      {"loops", "loops", kGraded,
       [](int n, int) {
         return std::map<std::string, double>{
             {"uavs", n}, {"seed", kSeedV1}, {"size", std::ceil(10.0 * std::sqrt(n / 5.0))}};
       }},
      // Sides from each family's packing: neighbours on the circle (and the
      // crossing's route ends on the square's sides) at least a diagonal
      // envelope clearance apart; the grid's lanes and trains; one head-on
      // lane per pair; the sphere spreads its UAVs over the height too.
      {"circle", "circle", kGraded, [](int n, int k) { return structured(n, k, std::max(10.0, 0.6 * n), kSpeeds); }},
      {"sphere", "sphere", kGraded,
       [](int n, int k) { return structured(n, k, std::max(10.0, 0.2 * n), kSphereSpeeds); }},
      {"crossing", "crossing", kGraded,
       [](int n, int k) { return structured(n, k, std::max(10.0, 1.0 * n), kSpeeds); }},
      {"grid", "grid", kGraded, [](int n, int k) { return structured(n, k, 5.0 + 5.2 * std::sqrt(n), kSpeeds); }},
      {"head-on", "head-on", {6, 10, 20, 40, 80},
       [](int n, int k) { return structured(n, k, std::max(10.0, 0.7 * n), kSpeeds); }},
  };
  return table;
}

// v1's instances unchanged, then outdoor delivery traffic over a city: an
// hour of 1,000 and of 10,000 flights with the family's defaults.
const std::vector<SuiteFamily>& families_v2() {
  static const std::vector<SuiteFamily> table = [] {
    std::vector<SuiteFamily> families = families_v1();
    families.push_back({"urban", "urban", {1000, 10000}, [](int n, int) {
                          return std::map<std::string, double>{{"uavs", n}, {"seed", kSeedV1}};
                        }});
    return families;
  }();
  return table;
}

const std::vector<SuiteFamily>& families_of(const std::string& suite) {
  if (suite == kSuiteV1) return families_v1();
  if (suite == kSuiteV2) return families_v2();
  std::string known;
  for (const std::string& s : suite_names()) known += (known.empty() ? "" : ", ") + s;
  throw InputError("unknown suite '" + suite + "' (known: " + known + ")");
}

std::string instance_name(const std::string& family, int uavs, int k) {
  return family + "-" + std::to_string(uavs) + "u-i" + std::to_string(k);
}

// "5, 6, 10, 20, 40, 80": every UAV count some family of the suite has.
std::string uav_counts(const std::string& suite) {
  std::set<int> counts;
  for (const SuiteFamily& f : families_of(suite)) counts.insert(f.uavs.begin(), f.uavs.end());
  std::string text;
  for (const int n : counts) text += (text.empty() ? "" : ", ") + std::to_string(n);
  return text;
}

}  // namespace

std::vector<std::string> suite_names() { return {kSuiteV1, kSuiteV2}; }

std::string suite_description(const std::string& suite) {
  families_of(suite);
  const std::string v1 =
      "eight families (random, random-dense, loops, circle, sphere, crossing, grid, head-on) at 5-80 UAVs, three "
      "instances each";
  if (suite == kSuiteV1) return v1;
  return v1 + ", and outdoor city traffic (urban) at 1,000 and 10,000 flights over an hour, three instances each";
}

std::vector<SuiteInstance> suite_instances(const std::string& suite) {
  std::vector<SuiteInstance> out;
  for (const SuiteFamily& f : families_of(suite))
    for (const int n : f.uavs)
      for (int k = 0; k < kInstancesPerCell; ++k)
        out.push_back(SuiteInstance{instance_name(f.name, n, k), f.name, f.generator, n, k, f.options(n, k)});
  return out;
}

std::vector<std::string> suite_families(const std::string& suite) {
  std::vector<std::string> names;
  for (const SuiteFamily& f : families_of(suite)) names.push_back(f.name);
  return names;
}

std::vector<SuiteInstance> suite_instances(const std::string& suite, const SuiteSubset& subset) {
  const std::vector<SuiteInstance> all = suite_instances(suite);
  const std::vector<std::string> families = suite_families(suite);
  for (const std::string& f : subset.families)
    if (std::find(families.begin(), families.end(), f) == families.end()) {
      std::string known;
      for (const std::string& name : families) known += (known.empty() ? "" : ", ") + name;
      throw InputError("suite " + suite + " has no family '" + f + "' (it has: " + known + ")");
    }
  for (const int n : subset.uavs)
    if (std::none_of(all.begin(), all.end(), [&](const SuiteInstance& i) {
          return i.uavs == n && (subset.families.empty() || std::find(subset.families.begin(), subset.families.end(),
                                                                      i.family) != subset.families.end());
        }))
      throw InputError("suite " + suite + " has no instance with " + std::to_string(n) +
                       " UAVs in the families asked for (its counts: " + uav_counts(suite) + ")");
  std::vector<SuiteInstance> out;
  for (const SuiteInstance& i : all) {
    const bool family = subset.families.empty() ||
                        std::find(subset.families.begin(), subset.families.end(), i.family) != subset.families.end();
    const bool uavs = subset.uavs.empty() || std::find(subset.uavs.begin(), subset.uavs.end(), i.uavs) != subset.uavs.end();
    if (family && uavs) out.push_back(i);
  }
  return out;
}

Scenario suite_scenario(const SuiteInstance& instance) {
  Scenario scenario =
      generate_scenario(instance.generator, family_options(instance.generator, instance.options), instance.index);
  scenario.name = instance.name;
  return scenario;
}

}  // namespace deconflict
