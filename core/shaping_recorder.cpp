#include "core/shaping_recorder.h"

#include "core/boundary_distance.h"
#include "core/coupled_dynamics.h"
#include "core/shape.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rheo {

// How far a step's fit may miss the exact contact forces at its check points, relative to the largest
// force at its nodes. The forces are smooth over a long step, not polynomial: where the fit passes, it
// meets them to 3.5e-15 of the largest force at most over the paper's runs (1.6e-13 N). The other fields need
// no test. Within a step the positions are polynomials of the step's order q <= 5 (CVODE's BDF), so the
// squared RMS error, the area and the squared distance of a boundary node to one segment or vertex of
// the desired polygon are polynomials of degree 2 q <= 10 in t, which the fit reproduces; so is the
// distance itself to one side of a segment's interior (degree q), and the samples' fit sums those
// (distanceFit says which nodes). A node whose closest feature changes within the step (as seen at the
// fit's n + 3 exact points) gets its distance evaluated at every sample instead; one that leaves its
// feature and comes back between two of those points is missed.
namespace {
constexpr double kRelativeForceTolerance = 1e-12;
}  // namespace

ShapingRecorder::ShapingRecorder(const Mesh& mesh, const std::vector<Contact>& contacts,
                                 const CoupledDynamics& dynamics, const std::vector<Vec2>& desiredPolygon,
                                 double desiredArea, double nodeMass, double samplePeriod, Recording& out,
                                 bool fitLongSteps)
    : mesh_(mesh),
      contacts_(contacts),
      dynamics_(dynamics),
      desiredArea_(desiredArea),
      nodeMass_(nodeMass),
      samplePeriod_(samplePeriod),
      out_(out),
      boundaryDistance_(std::make_unique<BoundaryDistance>(desiredPolygon)),
      fitAllowed_(fitLongSteps),
      fitTn_(std::numeric_limits<double>::quiet_NaN()) {
  forcesBegin_ = kSquaredDistances + static_cast<int>(mesh_.boundary.size());
  fields_.assign(static_cast<size_t>(forcesBegin_) + 2 * contacts_.size(), 0.0);
  checkFields_ = fields_;
  const int N = mesh_.nodeCount();
  const int size = dynamics_.size();
  std::vector<bool> perSample(static_cast<size_t>(size), false);
  for (int b : mesh_.boundary) perSample[2 * b] = perSample[2 * b + 1] = true;
  for (int i : dynamics_.heldInternalForceInputs()) perSample[i] = true;
  for (int pass = 0; pass < 2; ++pass)
    for (int i = 0; i < size; ++i)
      if (perSample[i] == (pass == 0)) components_.push_back(i);
  sampleRows_ = static_cast<int>(std::count(perSample.begin(), perSample.end(), true));
  rowOf_.assign(static_cast<size_t>(size), 0);
  for (size_t r = 0; r < components_.size(); ++r) rowOf_[components_[r]] = static_cast<int>(r);
  // Readers take a node's y component from the row after its x (CoupledDynamics::heldInternalForce,
  // the accelerations below): both are always in the same pass, so they are.
  for (int i = 0; i < 4 * N; i += 2)
    if (rowOf_[i + 1] != rowOf_[i] + 1) throw std::logic_error("sampling rows: y does not follow x");
  for (const Contact& c : contacts_) heldVelocityRow_.push_back(rowOf_[2 * N + 2 * c.node]);

  Vec2 c0 = Vec2::Zero(), sumA = Vec2::Zero();
  for (const Vec2& p : mesh_.nodes) c0 += p;
  c0 /= N;
  for (const Vec2& p : mesh_.nodes) sumA += p - c0;  // zero but for rounding
  // sum a.(y_n - c) = sum (a - A/N).y_n; sum a x (y_n - c) = sum (a - A/N) x y_n.
  for (const Vec2& p : mesh_.nodes) restOffsets_.push_back(p - c0 - sumA / N);
}

ShapingRecorder::~ShapingRecorder() = default;

template <class Position>
std::array<double, 4> ShapingRecorder::poseSumsOf(const Position& position) const {
  std::array<double, 4> sums{};
  for (size_t n = 0; n < restOffsets_.size(); ++n) {
    const Vec2 p = position(static_cast<int>(n));
    const Vec2& a = restOffsets_[n];
    sums[0] += p.x();
    sums[1] += p.y();
    sums[2] += a.dot(p);
    sums[3] += a.x() * p.y() - a.y() * p.x();
  }
  sums[0] /= static_cast<double>(restOffsets_.size());
  sums[1] /= static_cast<double>(restOffsets_.size());
  return sums;
}

void ShapingRecorder::recordRest(const Eigen::VectorXd& y, const Eigen::VectorXd& ydot, bool frame) {
  heldAcceleration_.clear();
  for (const Contact& c : contacts_)
    heldAcceleration_.push_back(ydot.segment<2>(dynamics_.velocityOffset() + 2 * c.node));
  rowValues_.resize(y.size());
  for (size_t r = 0; r < components_.size(); ++r)
    rowValues_[static_cast<Eigen::Index>(r)] = y[components_[r]];
  const std::array<double, 4> pose = poseSumsOf([&y](int n) { return Vec2(y[2 * n], y[2 * n + 1]); });
  fieldsOf(rowValues_.data(), fields_.data(), nullptr);
  recordFields(0.0, fields_.data(), pose, frame ? rowValues_.data() : nullptr);
}

void ShapingRecorder::recordStep(const StiffIntegrator::LocalPolynomial& p,
                                 const std::vector<SampleTime>& times) {
  const Eigen::Index powers = p.c.cols();
  const Eigen::Index rows = p.c.rows();
  posePolynomial_.resize(4, powers);
  for (Eigen::Index k = 0; k < powers; ++k) {
    const double* column = p.c.data() + k * rows;
    const std::array<double, 4> sums =
        poseSumsOf([this, column](int n) { return Eigen::Map<const Vec2>(column + rowOf_[2 * n]).eval(); });
    for (int j = 0; j < 4; ++j) posePolynomial_(j, k) = sums[static_cast<size_t>(j)];
  }
  const Eigen::Index contacts = static_cast<Eigen::Index>(contacts_.size());
  accelerationPolynomial_.setZero(2 * contacts, std::max<Eigen::Index>(powers - 1, 1));
  for (Eigen::Index c = 0; c < contacts; ++c)
    for (Eigen::Index k = 1; k < powers; ++k)
      for (int axis = 0; axis < 2; ++axis)
        accelerationPolynomial_(2 * c + axis, k - 1) =
            static_cast<double>(k) * p.c(heldVelocityRow_[static_cast<size_t>(c)] + axis, k);

  heldAcceleration_.resize(contacts_.size());
  rowValues_.resize(rows);
  sampleAccelerations_.resize(accelerationPolynomial_.rows());
  // A step long enough for many samples gets a fit (once, however many calls its samples come in).
  // It pays when the step holds at least twice as many samples as the fit evaluates exactly.
  // The fit's degree covers the squared positions: twice the step's order (Set 1's long steps are of
  // order 3 and 4, so 9 and 11 exact evaluations instead of the 13 that order 5 needs; CVODE's order is at
  // most 5).
  // The forces are not polynomial: where that degree misses them (order 1 and 2 steps, mostly), degree
  // 10 is tried before every sample is evaluated exactly.
  const auto worthFitting = [&](int degree) {
    return p.h > 2.0 * (degree + 1 + StepFit::kChecks) * samplePeriod_;
  };
  const int degree = 2 * static_cast<int>(powers - 1);
  if (fitAllowed_ && degree <= StepFit::kMaxDegree && p.tn != fitTn_ && worthFitting(degree)) {
    fitTn_ = p.tn;
    fitUsed_ = false;  // until the fit is complete
    fitUsed_ = fitStep(p, degree);
    if (!fitUsed_ && degree < StepFit::kMaxDegree && worthFitting(StepFit::kMaxDegree))
      fitUsed_ = fitStep(p, StepFit::kMaxDegree);
  }
  const bool fitted = fitAllowed_ && p.tn == fitTn_ && fitUsed_;
  const int fittedSquared = static_cast<int>(fittedSquaredNodes_.size());
  for (const SampleTime& at : times) {
    // A frame draws tensions: the whole state. A fitted sample needs none of it.
    if (at.frame || !fitted)
      p.values(at.t, at.frame ? static_cast<int>(rows) : sampleRows_, rowValues_.data());
    std::array<double, 4> pose{};
    evaluateTaylor(posePolynomial_, 4, at.t - p.tn, pose.data());
    const double* frame = at.frame ? rowValues_.data() : nullptr;
    if (fitted) {
      sampleFit_.evaluate(at.t, sampleFields_.data());
      // Fitted values may dip below 0 by rounding: the sum of distances and the squared distances.
      double distances = std::max(sampleFields_[kSampleInteriorDistances], 0.0);
      for (int k = 0; k < fittedSquared; ++k)
        distances += std::sqrt(std::max(sampleFields_[kSampleSquaredDistances + k], 0.0));
      for (int b : exactDistanceNodes_) {
        const int node = mesh_.boundary[static_cast<size_t>(b)];
        const Vec2 position(p.value(rowOf_[2 * node], at.t), p.value(rowOf_[2 * node + 1], at.t));
        distances += std::sqrt(boundaryDistance_->squaredDistanceOf(static_cast<size_t>(b), position));
      }
      record(at.t, sampleFields_[kSampleRmsSquared], sampleFields_[kSampleArea], distances,
             sampleFields_.data() + kSampleSquaredDistances + fittedSquared, pose, frame);
    } else {
      heldAccelerationsAt(at.t - p.tn);
      fieldsOf(rowValues_.data(), fields_.data(), nullptr);
      recordFields(at.t, fields_.data(), pose, frame);
    }
  }
}

void ShapingRecorder::heldAccelerationsAt(double dt) {
  evaluateTaylor(accelerationPolynomial_, static_cast<int>(accelerationPolynomial_.rows()), dt,
                 sampleAccelerations_.data());
  for (size_t c = 0; c < contacts_.size(); ++c)
    heldAcceleration_[c] = sampleAccelerations_.segment<2>(2 * static_cast<Eigen::Index>(c));
}

void ShapingRecorder::exactFields(const StiffIntegrator::LocalPolynomial& p, double t, double* fields,
                                  int* feature) {
  p.values(t, sampleRows_, rowValues_.data());
  heldAccelerationsAt(t - p.tn);
  fieldsOf(rowValues_.data(), fields, feature);
}

ShapingRecorder::DistanceFit ShapingRecorder::distanceFit(const std::vector<int>& features,
                                                          const std::vector<double>& squared) {
  if (features.empty() || squared.empty()) return DistanceFit::Exact;
  const int first = features.front();
  const auto sameSegmentInterior = [first](int f) {
    return BoundaryDistance::onInterior(f) && BoundaryDistance::onInterior(first) && f / 4 == first / 4;
  };
  bool sameSide = true;
  for (int f : features) {
    if (f != first && !sameSegmentInterior(f)) return DistanceFit::Exact;
    sameSide = sameSide && f == first;
  }
  // A vertex's squared distance, and a segment line's on both sides of it, are polynomials.
  if (!BoundaryDistance::onInterior(first) || !sameSide) return DistanceFit::Squared;
  // On one side the distance itself is one, but a node may cross the segment and come back between two
  // of the exact points unseen. Only a node that stays farther from the segment than twice the largest
  // change of its distance between two neighbouring nodes of the fit counts as on one side: a heuristic
  // (the distance, a polynomial of degree q, could still dip further between two nodes), with a margin.
  // Squared would be right in any case, at the price of a square root per sample.
  double previous = std::sqrt(squared.front());
  double nearest = previous, largestDistanceChange = 0.0;
  for (size_t j = 1; j < squared.size(); ++j) {
    const double distance = std::sqrt(squared[j]);
    nearest = std::min(nearest, distance);
    largestDistanceChange = std::max(largestDistanceChange, std::abs(distance - previous));
    previous = distance;
  }
  return nearest > 2.0 * largestDistanceChange ? DistanceFit::Interior : DistanceFit::Squared;
}

bool ShapingRecorder::fitStep(const StiffIntegrator::LocalPolynomial& p, int degree) {
  fit_.reset(p.tn - p.h, p.tn, degree, static_cast<int>(fields_.size()));
  const size_t nb = mesh_.boundary.size();
  const int exactPoints = fit_.points() + StepFit::kChecks;
  pointFeatures_.resize(static_cast<size_t>(exactPoints) * nb);  // point-major
  double largestForce = 0.0;                                     // N, any component at any node
  for (int j = 0; j < fit_.points(); ++j) {
    double* values = fit_.values(j);
    exactFields(p, fit_.node(j), values, pointFeatures_.data() + static_cast<size_t>(j) * nb);
    for (size_t f = static_cast<size_t>(forcesBegin_); f < fields_.size(); ++f)
      largestForce = std::max(largestForce, std::abs(values[f]));
  }
  const double forceTolerance = kRelativeForceTolerance * largestForce;
  for (int k = 0; k < StepFit::kChecks; ++k) {
    const double t = fit_.checkPoint(k);
    exactFields(p, t, fields_.data(), pointFeatures_.data() + static_cast<size_t>(fit_.points() + k) * nb);
    fit_.evaluate(t, checkFields_.data());
    for (size_t f = static_cast<size_t>(forcesBegin_); f < fields_.size(); ++f)
      if (!(std::abs(fields_[f] - checkFields_[f]) <= forceTolerance)) return false;
  }
  // The samples' fit: the distances of the nodes on one side of a segment's interior are summed (a
  // polynomial like the positions), the others' squared distances are fitted or evaluated exactly.
  exactDistanceNodes_.clear();
  fittedSquaredNodes_.clear();
  interiorNodes_.clear();
  nodeFeatures_.resize(static_cast<size_t>(exactPoints));
  nodeSquared_.resize(static_cast<size_t>(fit_.points()));
  for (size_t b = 0; b < nb; ++b) {
    for (int j = 0; j < exactPoints; ++j)
      nodeFeatures_[static_cast<size_t>(j)] = pointFeatures_[static_cast<size_t>(j) * nb + b];
    // The fit's nodes run from t1 down to t0: neighbours in time.
    for (int j = 0; j < fit_.points(); ++j)
      nodeSquared_[static_cast<size_t>(j)] = fit_.values(j)[kSquaredDistances + static_cast<int>(b)];
    const int node = static_cast<int>(b);
    switch (distanceFit(nodeFeatures_, nodeSquared_)) {
      case DistanceFit::Exact: exactDistanceNodes_.push_back(node); break;
      case DistanceFit::Squared: fittedSquaredNodes_.push_back(node); break;
      case DistanceFit::Interior: interiorNodes_.push_back(node); break;
    }
  }
  const int forces = static_cast<int>(fields_.size()) - forcesBegin_;
  const int sampleFields = kSampleSquaredDistances + static_cast<int>(fittedSquaredNodes_.size()) + forces;
  sampleFit_.reset(p.tn - p.h, p.tn, degree, sampleFields);
  sampleFields_.resize(static_cast<size_t>(sampleFields));
  for (int j = 0; j < fit_.points(); ++j) {
    const double* all = fit_.values(j);
    double* v = sampleFit_.values(j);
    v[kSampleRmsSquared] = all[kRmsSquared];
    v[kSampleArea] = all[kArea];
    double interior = 0.0;
    for (int b : interiorNodes_) interior += std::sqrt(all[kSquaredDistances + b]);
    v[kSampleInteriorDistances] = interior;
    v += kSampleSquaredDistances;
    for (int b : fittedSquaredNodes_) *v++ = all[kSquaredDistances + b];
    std::copy(all + forcesBegin_, all + forcesBegin_ + forces, v);
  }
  return true;
}

void ShapingRecorder::fieldsOf(const double* v, double* fields, int* feature) {
  auto position = [this, v](int node) { return Vec2(v[rowOf_[2 * node]], v[rowOf_[2 * node + 1]]); };
  // Contact force = m pdd - F_int, pdd from the integrator's polynomial: the arms need not be
  // evaluated at every sample.
  double sq = 0.0;
  double* force = fields + forcesBegin_;
  for (size_t c = 0; c < contacts_.size(); ++c) {
    const int node = contacts_[c].node;
    sq += (position(node) - contacts_[c].target).squaredNorm();
    const Vec2 f =
        nodeMass_ * heldAcceleration_[c] - dynamics_.heldInternalForce(v, rowOf_.data(), static_cast<int>(c));
    force[2 * c] = f.x();
    force[2 * c + 1] = f.y();
  }
  fields[kRmsSquared] = contacts_.empty() ? 0.0 : sq / static_cast<double>(contacts_.size());
  boundary_.clear();
  for (int b : mesh_.boundary) boundary_.push_back(position(b));
  fields[kArea] = polygonArea(boundary_);
  boundaryDistance_->squaredDistances(boundary_, fields + kSquaredDistances, feature);
}

void ShapingRecorder::recordFields(double t, const double* fields, const std::array<double, 4>& pose,
                                   const double* frameValues) {
  double distances = 0.0;
  for (size_t b = 0; b < mesh_.boundary.size(); ++b) distances += std::sqrt(fields[kSquaredDistances + b]);
  record(t, fields[kRmsSquared], fields[kArea], distances, fields + forcesBegin_, pose, frameValues);
}

void ShapingRecorder::record(double t, double rmsSquared, double area, double distances, const double* force,
                             const std::array<double, 4>& pose, const double* frameValues) {
  Sample s;
  s.t = t;
  // A fitted squared RMS may dip below 0 by rounding (recordStep clamps the distances it fits).
  s.rmsError = std::sqrt(std::max(rmsSquared, 0.0));
  s.area = area;
  s.areaError = std::abs(s.area - desiredArea_);
  const size_t nb = mesh_.boundary.size();
  s.boundaryError = nb == 0 ? 0.0 : distances / static_cast<double>(nb);
  s.contactForce.resize(contacts_.size());
  for (size_t c = 0; c < contacts_.size(); ++c) s.contactForce[c] = Vec2(force[2 * c], force[2 * c + 1]);
  // Pose: centroid, and the rotation of the best rigid fit of rest to current positions.
  s.pose = Eigen::Vector3d(pose[0], pose[1], std::atan2(pose[3], pose[2]));
  out_.samples.push_back(std::move(s));

  if (!frameValues) return;
  const double* v = frameValues;
  const int N = mesh_.nodeCount();
  const Eigen::VectorXd& y = frameState_;
  frameState_.resize(dynamics_.size());
  for (size_t r = 0; r < components_.size(); ++r)
    frameState_[components_[r]] = v[static_cast<Eigen::Index>(r)];
  Frame f;
  f.t = t;
  f.armAngles.reserve(2 * contacts_.size());
  f.nodes.assign(y.data(), y.data() + 2 * N);
  const std::vector<double> T = dynamics_.tensions(y.data());
  f.tension.assign(T.begin(), T.end());
  frameTips_.resize(contacts_.size(), Vec2::Constant(std::numeric_limits<double>::quiet_NaN()));
  frameAngles_.resize(contacts_.size());
  for (size_t k = 0; k < contacts_.size(); ++k) {
    const Vec2 tip = y.segment<2>(2 * contacts_[k].node);
    if (tip != frameTips_[k]) {  // a settled node stays bit for bit where it is: its angles too
      const auto q = dynamics_.model().arms[k].inverseKinematics(tip);
      frameTips_[k] = tip;
      frameAngles_[k] = q ? *q : Vec2::Zero();  // an arm that lost its node has already stopped the run
    }
    f.armAngles.push_back(static_cast<float>(frameAngles_[k].x()));
    f.armAngles.push_back(static_cast<float>(frameAngles_[k].y()));
  }
  out_.frames.push_back(std::move(f));
}

}  // namespace rheo
