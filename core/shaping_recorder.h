#pragma once
// The samples and frames of a shaping run, from the integrator's polynomial of each step.
//
// A sample is the RMS error at the actuation points, the area and boundary error of the boundary
// polygon, the contact forces and the object's pose; a frame adds every node, every tension and the arm
// angles. They come from the step's polynomial (Taylor coefficients of the whole state, taken once per
// step), evaluated by Horner: far cheaper than CVodeGetDky at every sample. Its components are ordered
// so that the ones a sample reads come first (the boundary positions and what the contact forces need);
// a frame evaluates all of them.
//
// A long step (after Set 1's first seconds, up to 2 s and 200 samples each) takes its samples from a fit
// instead (core/step_fit.h): the sample's quantities exactly at 2 q + 1 points of a step of order q,
// and the polynomial of degree 2 q through them at every sample. The distances of the boundary nodes that
// keep to one side of a segment of the desired polygon are fitted as one sum, which saves a square root
// for each at every sample. Why that is exact but for rounding, and where it is not used, is in
// shaping_recorder.cpp. EngineChecks::exactSamples turns it off (for
// comparisons).
#include "core/recording.h"
#include "core/simulation.h"
#include "core/step_fit.h"
#include "core/stiff_integrator.h"

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

namespace rheo {

class BoundaryDistance;
class CoupledDynamics;

class ShapingRecorder {
public:
  using Vec2 = Eigen::Vector2d;
  struct SampleTime {
    double t;    // s
    bool frame;  // a frame too
  };

  /// Everything referred to must outlive the recorder; samples and frames are appended to `out`.
  /// samplePeriod (s) decides which steps are long enough for a fit; fitLongSteps false evaluates
  /// every sample exactly (for comparisons).
  ShapingRecorder(const Mesh& mesh, const std::vector<Contact>& contacts, const CoupledDynamics& dynamics,
                  const std::vector<Vec2>& desiredPolygon, double desiredArea, double nodeMass,
                  double samplePeriod, Recording& out, bool fitLongSteps = true);
  ~ShapingRecorder();
  ShapingRecorder(const ShapingRecorder&) = delete;
  ShapingRecorder& operator=(const ShapingRecorder&) = delete;

  /// The state components of a step's polynomial, in row order (LocalPolynomial::components).
  const std::vector<int>& components() const { return components_; }
  /// How the samples of a fitted step get a boundary node's distance to the desired polygon, from its
  /// features (BoundaryDistance) at the step's exact points and its squared distances (m^2) at the fit's
  /// nodes, in time order: its squared distance is Exact at each sample (its feature changes, or there are
  /// no points), or from the fit (Squared: it keeps a vertex, or a segment's line but not one side of it,
  /// or comes closer to the line than twice the largest change of its distance between two neighbouring
  /// nodes), or its distance is part of the fitted sum (Interior).
  enum class DistanceFit { Exact, Squared, Interior };
  static DistanceFit distanceFit(const std::vector<int>& features, const std::vector<double>& squared);

  /// The sample (and frame) at t = 0, before any step: the rest state y and its rate ydot.
  void recordRest(const Eigen::VectorXd& y, const Eigen::VectorXd& ydot, bool frame);
  /// The samples (and frames) at `times`, all within the step whose polynomial p is.
  void recordStep(const StiffIntegrator::LocalPolynomial& p, const std::vector<SampleTime>& times);

private:
  template <class Position>
  std::array<double, 4> poseSumsOf(const Position& position) const;  // position(n): node n, m
  // A sample's quantities that a step's fit interpolates, in this order: the squared RMS error (m^2),
  // the area (m^2), the squared distance of each boundary node to the desired polygon (m^2), then x and y
  // of each contact force (N, from forcesBegin_).
  enum Field { kRmsSquared, kArea, kSquaredDistances };
  // What the samples' fit (sampleFit_) interpolates: the squared RMS error and the area, the sum of
  // interiorNodes_' distances (m), then the squared distances of fittedSquaredNodes_ and the forces.
  enum SampleField { kSampleRmsSquared, kSampleArea, kSampleInteriorDistances, kSampleSquaredDistances };
  /// The fields from the state's components in row order (the first sampleRows_) and heldAcceleration_;
  /// feature (or nullptr): each boundary node's closest feature of the desired polygon (BoundaryDistance).
  void fieldsOf(const double* values, double* fields, int* feature);
  void heldAccelerationsAt(double dt);  // heldAcceleration_ at t = tn + dt of the current step
  /// The fields at t within the step of p, evaluated exactly.
  void exactFields(const StiffIntegrator::LocalPolynomial& p, double t, double* fields, int* feature);
  /// Fits the fields over the step of p with a polynomial of the given degree; false where the fit misses the
  /// exact forces at a check point by more than kRelativeForceTolerance of the largest. Then builds the
  /// samples' fit, with each boundary node's distance as distanceFit() says.
  bool fitStep(const StiffIntegrator::LocalPolynomial& p, int degree);
  /// Appends the sample; distances: the sum over boundary nodes (m); force: x and y of each contact (N);
  /// frameValues: all of the state's components in row order, for a frame.
  void record(double t, double rmsSquared, double area, double distances, const double* force,
              const std::array<double, 4>& pose, const double* frameValues);
  void recordFields(double t, const double* fields, const std::array<double, 4>& pose,
                    const double* frameValues);  // record() from exact fields

  const Mesh& mesh_;
  const std::vector<Contact>& contacts_;
  const CoupledDynamics& dynamics_;
  double desiredArea_;
  double nodeMass_;      // kg, the plant's
  double samplePeriod_;  // s
  Recording& out_;
  std::unique_ptr<BoundaryDistance> boundaryDistance_;

  std::vector<int> components_;
  int sampleRows_ = 0;                // polynomial rows a sample evaluates (a prefix)
  std::vector<int> rowOf_;            // per state component: its polynomial row
  std::vector<int> heldVelocityRow_;  // per contact: polynomial row of its node's x velocity

  // The pose (centroid and the rotation of the best rigid fit of rest to current positions) needs
  // the sums x_c, y_c, sum a.(y - c), sum a x (y - c), a = rest - rest centroid: linear in the
  // positions, so their polynomials are formed once per step.
  std::vector<Vec2> restOffsets_;   // m, per node: a - (sum of a) / N, so that the sums need not subtract c
  Eigen::MatrixXd posePolynomial_;  // per sum, Taylor coefficients about tn
  // The held nodes' accelerations (for the contact forces): the derivative of their velocity rows,
  // x and y per contact, formed once per step (cheaper than LocalPolynomial::rate at every sample).
  Eigen::MatrixXd accelerationPolynomial_;

  // The fit of the current step (fitTn_: its end, s; NaN for none) and whether it is used.
  bool fitAllowed_;    // fitLongSteps
  StepFit fit_;        // every field, for the checks
  StepFit sampleFit_;  // what the samples need (SampleField)
  double fitTn_;
  bool fitUsed_ = false;

  int forcesBegin_ = 0;  // the first force in the fields

  // Scratch.
  std::vector<double> fields_, checkFields_;
  std::vector<int> pointFeatures_;   // per exact point of the step being fitted, per boundary node
  std::vector<int> nodeFeatures_;    // one node's, per exact point
  std::vector<double> nodeSquared_;  // one node's squared distances (m^2), per node of the fit
  // Indices into mesh_.boundary, by how a fitted step's samples get their distances.
  std::vector<int> exactDistanceNodes_, interiorNodes_, fittedSquaredNodes_;
  std::vector<double> sampleFields_;
  Eigen::VectorXd rowValues_;            // the polynomial's rows at the sample
  Eigen::VectorXd sampleAccelerations_;  // m/s^2, x y per contact
  std::vector<Vec2> heldAcceleration_;   // m/s^2, per contact, at the sample
  std::vector<Vec2> boundary_;           // m
  Eigen::VectorXd frameState_;           // the whole state at a frame
  std::vector<Vec2> frameTips_;          // m, per contact: its node at the last frame (NaN before)
  std::vector<Vec2> frameAngles_;        // rad, per contact: the arm's angles there
};

}  // namespace rheo
