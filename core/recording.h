#pragma once
// What a run records: time series at the scenario's sample period and whole-mesh frames for replay.
#include <Eigen/Core>
#include <vector>

namespace rheo {

/// One fingertip of the pick-and-place gripper at one sample (empty for shaping runs).
struct FingerSample {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, fingertip centre
  Eigen::Vector2d force = Eigen::Vector2d::Zero();     // N, in-plane force the finger exerts on the object
  double normal = 0.0;                                 // N, normal (squeeze) force on the object
  double tangential = 0.0;  // N, friction the fingertip transmits: in-plane part and its share of the weight
  bool slip = false;        // the friction cone mu * normal could not carry the tangential load
};

struct Sample {
  double t = 0.0;              // s
  double rmsError = 0.0;       // m, RMS over actuation points of |p_i - p_d,i| (paper Figs. 9-10)
  double area = 0.0;           // m^2, area of the boundary polygon
  double areaError = 0.0;      // m^2, |area - area of the desired curve| (paper Fig. 11)
  double boundaryError = 0.0;  // m, mean distance of the boundary nodes to the desired curve
  std::vector<Eigen::Vector2d> contactForce;       // N, force each contact exerts on the object
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  // object centroid x, y (m) and rotation (rad)
  std::vector<FingerSample> fingers;               // pick and place only
};

/// One picture of the whole object, for replay and drawing. Floats keep long runs small.
struct Frame {
  double t = 0.0;                // s
  std::vector<float> nodes;      // m, x0 y0 x1 y1 ...
  std::vector<float> tension;    // N, one per element, > 0 stretched
  std::vector<float> armAngles;  // rad, q1 q2 per arm
  std::vector<float> fingers;    // m, x y per fingertip (pick and place only)
};

struct Recording {
  std::vector<Sample> samples;
  std::vector<Frame> frames;
  void clear() {
    samples.clear();
    frames.clear();
  }
};

}  // namespace rheo
