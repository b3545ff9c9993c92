// The UAVs of the `ceres` stage's surrogate (optimizers/ceres/module.cpp):
// how each UAV's trajectory follows from its block of x, run on double or
// on the Jets Ceres differentiates with. Part of the module deconflict_ceres.so.
#pragma once

#include "core/scenario.hpp"
#include "problems/problem.hpp"
#include "problems/uav_decoder.hpp"

#include <ceres/jet.h>

#include <optional>
#include <span>
#include <vector>

namespace deconflict {

// A Jet's value, for the branches of the decoders and of the surrogate
// (problems/scalar_path.hpp).
template <int N>
struct ScalarValue<ceres::Jet<double, N>> {
  static double of(const ceres::Jet<double, N>& v) { return v.a; }
};

namespace ceres_stage {

// A place, an offset or a velocity (the decoders' Place).
template <class T>
using Vec = Place<T>;

// A UAV's trajectory from its block of x: the encoding's own decoder
// (problems/uav_decoder.hpp) for a variable UAV; its nominal trajectory for
// any other.
struct UavModel {
  std::optional<UavDecoder> decoder;  // none: the UAV is fixed
  std::size_t offset = 0;             // first index of its block in x
  std::size_t size = 0;               // length of its block (0 when fixed)
  double eta = 0.0;
  double nominal_speed = 0.0;
  double speed_min = 0.0;
  double speed_max = 0.0;
  Trajectory4D nominal;
  std::size_t max_segments = 0;
  std::vector<Box> boxes;
};

// block: the UAV's block of x (unused for a fixed UAV).
template <class T>
void decode_path(const UavModel& u, const T* block, Path<T>& out) {
  out.clear();
  if (u.decoder) {
    PathSink<T> sink(out);
    decode_uav(*u.decoder, block, sink);
    return;
  }
  for (const Point4D& q : u.nominal.points()) out.push_back({T(q.t), lift<T>(q.p)});
}

using Models = std::vector<UavModel>;

inline UavModel base_model(const UavSpec& uav, const Trajectory4D& nominal) {
  UavModel u;
  u.eta = uav.eta;
  u.nominal_speed = uav.nominal_speed();
  u.speed_min = uav.speed_min;
  u.speed_max = uav.speed_max;
  u.boxes = uav.envelope.boxes();
  u.nominal = nominal;
  u.max_segments = nominal.segment_count();
  return u;
}

// Nothing when the encoding's decode is not templated on the scalar.
inline std::optional<Models> build_models(const Problem& problem) {
  const Scenario& sc = problem.scenario();
  const Solution nominal = nominal_plan(sc);
  Models models;
  for (std::size_t i = 0; i < sc.uavs.size(); ++i) models.push_back(base_model(sc.uavs[i], nominal.trajectories[i]));
  std::size_t dimension = 0;
  for (const UavDecoder& d : problem.encoding().uav_decoders()) {
    UavModel& u = models[static_cast<std::size_t>(d.uav)];
    u.offset = d.offset;
    u.size = d.size();
    u.max_segments = d.max_segments();
    u.decoder = d;
    dimension += u.size;
  }
  if (dimension != problem.dimension()) return std::nullopt;
  return models;
}

inline std::vector<Path<double>> decode_all(const Models& models, std::span<const double> x) {
  std::vector<Path<double>> paths(models.size());
  for (std::size_t i = 0; i < models.size(); ++i) decode_path(models[i], x.data() + models[i].offset, paths[i]);
  return paths;
}

}  // namespace ceres_stage

}  // namespace deconflict
