#pragma once
// What a run records: time series at the scenario's sample period and whole-mesh frames for replay.
#include <Eigen/Core>
#include <vector>

namespace rheo {

struct Sample {
  double t = 0.0;              // s
  double rmsError = 0.0;       // m, RMS over actuation points of |p_i - p_d,i| (paper Figs. 9-10)
  double area = 0.0;           // m^2, area of the boundary polygon
  double areaError = 0.0;      // m^2, |area - area of the desired curve| (paper Fig. 11)
  double boundaryError = 0.0;  // m, mean distance of the boundary nodes to the desired curve
  std::vector<Eigen::Vector2d> contactForce;  // N, force each contact exerts on the object
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  // object centroid x, y (m) and rotation (rad)
};

/// One picture of the whole object, for replay and drawing. Floats keep long runs small.
struct Frame {
  double t = 0.0;                           // s
  std::vector<float> nodes;                 // m, x0 y0 x1 y1 ...
  std::vector<float> tension;               // N, one per element, > 0 stretched
  std::vector<float> armAngles;             // rad, q1 q2 per arm
};

struct Recording {
  std::vector<Sample> samples;
  std::vector<Frame> frames;
  void clear() { samples.clear(); frames.clear(); }
};

}  // namespace rheo
