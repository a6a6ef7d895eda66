#include "core/shaping_recorder.h"

#include "core/boundary_distance.h"
#include "core/coupled_dynamics.h"
#include "core/shape.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rheo {

ShapingRecorder::ShapingRecorder(const Mesh& mesh, const std::vector<Contact>& contacts,
                                 const CoupledDynamics& dynamics, const std::vector<Vec2>& desiredPolygon,
                                 double desiredArea, double nodeMass, Recording& out)
    : mesh_(mesh),
      contacts_(contacts),
      dynamics_(dynamics),
      desiredArea_(desiredArea),
      nodeMass_(nodeMass),
      out_(out),
      boundaryDistance_(std::make_unique<BoundaryDistance>(desiredPolygon)) {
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
  record(0.0, rowValues_, pose, frame);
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
  for (const SampleTime& at : times) {
    // A frame draws tensions: the whole state.
    p.values(at.t, at.frame ? static_cast<int>(rows) : sampleRows_, rowValues_.data());
    const double dt = at.t - p.tn;
    evaluateTaylor(accelerationPolynomial_, static_cast<int>(accelerationPolynomial_.rows()), dt,
                   sampleAccelerations_.data());
    for (size_t c = 0; c < contacts_.size(); ++c)
      heldAcceleration_[c] = sampleAccelerations_.segment<2>(2 * static_cast<Eigen::Index>(c));
    std::array<double, 4> pose{};
    evaluateTaylor(posePolynomial_, 4, dt, pose.data());
    record(at.t, rowValues_, pose, at.frame);
  }
}

void ShapingRecorder::record(double t, const Eigen::VectorXd& values, const std::array<double, 4>& pose,
                             bool frame) {
  const double* v = values.data();
  auto position = [this, v](int node) { return Vec2(v[rowOf_[2 * node]], v[rowOf_[2 * node + 1]]); };
  const int N = mesh_.nodeCount();
  Sample s;
  s.t = t;
  // Contact force = m pdd - F_int, pdd from the integrator's polynomial: the arms need not be
  // evaluated at every sample.
  double sq = 0.0;
  s.contactForce.reserve(contacts_.size());
  for (size_t c = 0; c < contacts_.size(); ++c) {
    const int node = contacts_[c].node;
    sq += (position(node) - contacts_[c].target).squaredNorm();
    s.contactForce.push_back(nodeMass_ * heldAcceleration_[c] -
                             dynamics_.heldInternalForce(v, rowOf_.data(), static_cast<int>(c)));
  }
  s.rmsError = contacts_.empty() ? 0.0 : std::sqrt(sq / static_cast<double>(contacts_.size()));
  boundary_.clear();
  for (int b : mesh_.boundary) boundary_.push_back(position(b));
  s.area = polygonArea(boundary_);
  s.areaError = std::abs(s.area - desiredArea_);
  s.boundaryError = boundaryDistance_->meanDistance(boundary_);
  // Pose: centroid, and the rotation of the best rigid fit of rest to current positions.
  s.pose = Eigen::Vector3d(pose[0], pose[1], std::atan2(pose[3], pose[2]));
  out_.samples.push_back(std::move(s));

  if (!frame) return;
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
