// Geometry the whole project speaks: points as Eigen vectors, axis-aligned
// boxes, and a UAV's envelope (the union of its boxes, with their bounding box
// cached because every detector prefilters with it).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace deconflict {

using Vec3 = Eigen::Vector3d;

// An axis-aligned box given by its centre and half sizes (all >= 0).
struct Box {
  Vec3 center = Vec3::Zero();
  Vec3 half_size = Vec3::Zero();

  Vec3 lo() const { return center - half_size; }
  Vec3 hi() const { return center + half_size; }
};

// The smallest box holding both a and b.
Box bounding_box(const Box& a, const Box& b);

// Boxes relative to a UAV's position. Value type: the bounding box is
// recomputed on construction, so it can never go stale.
class Envelope {
 public:
  Envelope() = default;
  explicit Envelope(std::vector<Box> boxes);

  const std::vector<Box>& boxes() const { return boxes_; }
  const Box& bounds() const { return bounds_; }
  bool empty() const { return boxes_.empty(); }

 private:
  std::vector<Box> boxes_;
  Box bounds_;
};

// The two-box quadrotor of the paper's indoor experiment (docs/FORMATS.md): a wide flat
// airframe box and a narrow tall arm box below it; 1.0 m horizontal and 0.45 m
// vertical minimum separation between two of them.
Envelope quadrotor_envelope();

}  // namespace deconflict
