// Pick and place with a three-finger gripper (paper Set 2, issue 4). The model is described in
// core/pick_and_place.h; this file is one macro step of the co-simulation and its bookkeeping.
#include "core/pick_and_place.h"

#include "core/coupled_dynamics.h"
#include "core/format_number.h"
#include "core/gripper_geometry.h"
#include "core/gripper_path.h"
#include "core/reduced_newton_solver.h"
#include "core/stiff_integrator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rheo {
namespace {

constexpr double kQueryMargin = 0.005;     // m, Box2D reports shapes this far apart (and closer)
constexpr int kFollowIterations = 4;       // Newton steps of a finger onto the dough's surface
constexpr int kLineSearchIterations = 40;  // bisection of a finger's slide motion against a wall
constexpr double kTouching = 1e-7;         // m, a finger this close to the dough presses on it
constexpr double kHoldingMargin = 1.02;    // the shape servo keeps the pad load this far above slipping
constexpr double kPatchWidth = 2e-5;       // m, edges this much farther than the deepest are in the patch too

Vec2 perp(const Vec2& v) { return Vec2(-v.y(), v.x()); }

// Even-odd rule: is p inside the closed polygon?
bool insidePolygon(const std::vector<Vec2>& polygon, const Vec2& p) {
  bool inside = false;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec2 &a = polygon[i], &b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double u = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
  return (a + u * ab - p).norm();
}

}  // namespace

struct PickAndPlaceEngine::Finger {
  Vec2 axis = Vec2::UnitX();   // unit, direction of the slide in the hand, outwards
  double rho = 0.0;            // m, fingertip centre to hand centre
  Vec2 centre = Vec2::Zero();  // m
  bool touching = false;
  bool anchored = false;               // a sticking contact holds a grabbed material point
  int anchorNode = -1;                 // mesh node grabbed (the boundary node nearest the contact patch)
  Vec2 anchorOffset = Vec2::Zero();    // m, the grabbed node relative to the fingertip centre
  int servoNode = -1;                  // mesh node the shape servo holds
  Vec2 servoRest = Vec2::Zero();       // m, its rest position relative to the pick position
  ContactGeometry contact;             // the deepest contact with the dough
  std::vector<ContactGeometry> patch;  // every edge touched (a finger in a dent touches several)
  std::vector<double> patchWeights;    // share of the finger's load on each, sums to 1
  Vec2 lastCentre = Vec2::Zero();      // m, fingertip centre at the last step (its velocity)
  Vec2 patchNormal = Vec2::UnitX();    // unit, mean normal of the patch, from the dough to the finger
  Vec2 patchPoint = Vec2::Zero();      // m, mean contact point
  // The current macro step's result.
  Vec2 forceOnObject = Vec2::Zero();  // N
  double normal = 0.0, tangential = 0.0;
  bool slip = false;

  /// What a sample and a snapshot record of this finger.
  FingerSample sample() const {
    FingerSample fs;
    fs.position = centre;
    fs.force = forceOnObject;
    fs.normal = normal;
    fs.tangential = tangential;
    fs.slip = slip;
    return fs;
  }
};

struct PickAndPlaceEngine::Dough {
  std::unique_ptr<CoupledDynamics> dynamics;
  std::unique_ptr<StiffIntegrator> integrator;
  // N, x y per node: the fingers' loads. Over a macro step [t0, t0 + h] they go linearly from the last
  // step's values to this step's (a first-order hold): a load that jumps every millisecond would make
  // the stiff integrator resolve a fresh microsecond transient at every step.
  std::vector<double> load, previousLoad;
  double loadStart = 0.0, loadStep = 1.0;  // s
  double loadAt(size_t k, double t) const {
    const double u = std::clamp((t - loadStart) / loadStep, 0.0, 1.0);
    return previousLoad[k] + u * (load[k] - previousLoad[k]);
  }
  std::unique_ptr<GripperSchedule> schedule;
};

PickAndPlaceEngine::PickAndPlaceEngine(const Scenario& sc, SetupMode mode, const EngineChecks& checks)
    : scenario_(sc), recordFrames_(mode != SetupMode::Batch), dough_(std::make_unique<Dough>()) {
  const GripperSpec& g = scenario_.gripper;
  // Run and Batch: a work cell that cannot work throws. Preview (editors): it is only marked, so it can be
  // drawn.
  auto problem = [&](const std::string& field, const std::string& text) {
    if (mode != SetupMode::Preview) throw ScenarioError(field, text);
    if (status_ != RunStatus::Error) status_ = RunStatus::Error, message_ = field + ": " + text;
  };
  std::unique_ptr<ClosedCurve> initial;
  try {
    initial = makeCurve(scenario_.initialShape);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError("object.shape", e.what());
  }
  mesh_ = scenario_.mesh.file.empty() ? generateMesh(*initial, scenario_.mesh)
                                      : loadMeshFile(scenario_.mesh.file);
  const int N = mesh_.nodeCount();
  // The object lies with its centroid on the pick position.
  Vec2 c0 = Vec2::Zero();
  for (const Vec2& p : mesh_.nodes) c0 += p;
  c0 /= N;
  for (Vec2& p : mesh_.nodes) p += g.pickPosition - c0;
  restCentroid_ = g.pickPosition;
  for (const Vec2& p : mesh_.nodes) objectSize_ = std::max(objectSize_, 2.0 * (p - restCentroid_).norm());
  mass_ = scenario_.plant.nodeMass * N;
  restBoundary_ = mesh_.boundaryPolygon(mesh_.nodes);
  restArea_ = polygonArea(restBoundary_);
  for (const Vec2& p : restBoundary_) desiredPolygon_.push_back(p + g.placePosition - g.pickPosition);

  dough_->schedule = std::make_unique<GripperSchedule>(g);
  for (size_t k = 0; k < g.walls.size(); ++k)
    for (const Vec2& p : mesh_.nodes)
      if (pointWallDepth(g.walls[k], p) > 0.0)
        problem("gripper.walls_m[" + std::to_string(k) + "]",
                "the object at the pick position overlaps this wall");

  // Three fingers at 0, 120, 240 degrees; each servo node is the boundary node nearest its slide.
  for (int f = 0; f < 3; ++f) {
    Finger finger;
    const double angle = 2.0 * M_PI * f / 3.0;
    finger.axis = Vec2(std::cos(angle), std::sin(angle));
    finger.rho = g.openRadius;
    finger.centre = g.pickPosition + finger.rho * finger.axis;
    const ContactGeometry c =
        fingerBoundaryContact(restBoundary_, finger.centre, g.fingertipRadius, kQueryMargin);
    if ((c.found && c.separation <= 0.0) || insidePolygon(restBoundary_, finger.centre))
      // (The message starts as a std::string: GCC 12 sees a false out-of-bounds copy in the inlined
      // `const char* + std::string&&` here, -Warray-bounds.)
      problem("gripper.open_radius_m", std::string("the open fingers overlap the object (finger ") +
                                           std::to_string(f) + " at " + formatNumber(g.openRadius, 4) +
                                           " m from its centre)");
    double best = -2.0;
    for (int b : mesh_.boundary) {
      const double cosine = (mesh_.nodes[b] - restCentroid_).normalized().dot(finger.axis);
      if (cosine > best + 1e-12) best = cosine, finger.servoNode = b;
    }
    finger.servoRest = mesh_.nodes[finger.servoNode] - g.pickPosition;
    Contact contact;
    contact.node = finger.servoNode;
    contact.initial = mesh_.nodes[finger.servoNode];
    const Vec2 r = contact.initial - restCentroid_;
    contact.angleDeg = std::atan2(r.y(), r.x()) * 180.0 / M_PI;
    if (contact.angleDeg < 0) contact.angleDeg += 360.0;
    contact.target = contact.initial + g.placePosition - g.pickPosition;
    contact.base = g.pickPosition;
    contacts_.push_back(contact);
    fingers_.push_back(finger);
  }

  DynamicsModel model;
  model.mesh = mesh_;
  model.plant = scenario_.plant;
  model.model = scenario_.plant;  // no arms, no controller: the dough alone
  dough_->dynamics = std::make_unique<CoupledDynamics>(std::move(model));
  dough_->load.assign(2 * N, 0.0);
  dough_->previousLoad.assign(2 * N, 0.0);

  const IntegratorSpec& is = scenario_.integrator;
  StiffIntegrator::Options options;
  options.relTol = is.relTol;
  options.maxStep = std::min(is.maxStep, g.macroStep);
  options.absTol = Eigen::VectorXd::Constant(dough_->dynamics->size(), is.absTolPosition);
  // The dough has the mechanical structure the reduced Newton solve needs (the fingers' loads do not
  // enter the Jacobian): 2N unknowns instead of 4N + NE.
  options.secondOrderSize = checks.wholeNewton ? 0 : 2 * mesh_.nodeCount();
  options.multigridFromUnknowns = checks.directK ? 0 : ReducedNewtonSolver::kMultigridFromUnknowns;
  Dough* dough = dough_.get();
  const double nodeMass = scenario_.plant.nodeMass;
  dough_->integrator = std::make_unique<StiffIntegrator>(
      dough_->dynamics->restState(), 0.0,
      [dough, nodeMass](double t, const double* y, double* yd) {
        const int status = dough->dynamics->rhs(y, yd);
        // The fingers' loads accelerate the nodes they touch (given functions of time over the macro
        // step: they do not enter the Jacobian).
        const int v = dough->dynamics->velocityOffset();
        for (size_t k = 0; k < dough->load.size(); ++k)
          if (dough->load[k] != 0.0 || dough->previousLoad[k] != 0.0)
            yd[v + static_cast<int>(k)] += dough->loadAt(k, t) / nodeMass;
        return status;
      },
      [dough](double, const double* y, SparseMatrix& J) { return dough->dynamics->jacobian(y, J); }, options);

  for (const TrayWall& w : g.walls)
    workCell_.walls.push_back(
        {w.lower, Vec2(w.upper.x(), w.lower.y()), w.upper, Vec2(w.lower.x(), w.upper.y())});
  workCell_.path = dough_->schedule->path();
  workCell_.fingertipRadius = g.fingertipRadius;
  workCell_.pick = g.pickPosition;
  workCell_.place = g.placePosition;
  record(true);
}

PickAndPlaceEngine::~PickAndPlaceEngine() = default;

long PickAndPlaceEngine::steps() const { return dough_->integrator->steps(); }
long PickAndPlaceEngine::rhsEvaluations() const { return dough_->integrator->rhsEvaluations(); }
long PickAndPlaceEngine::jacobianEvaluations() const { return dough_->integrator->jacobianEvaluations(); }
std::string PickAndPlaceEngine::integratorStatistics() const { return dough_->integrator->statistics(); }

std::vector<Vec2> PickAndPlaceEngine::boundaryNow() const {
  const Eigen::VectorXd& y = dough_->integrator->state();
  std::vector<Vec2> b;
  b.reserve(mesh_.boundary.size());
  for (int n : mesh_.boundary) b.push_back(y.segment<2>(2 * n));
  return b;
}

Vec2 PickAndPlaceEngine::momentum() const {
  const Eigen::VectorXd& y = dough_->integrator->state();
  const int N = mesh_.nodeCount();
  Vec2 p = Vec2::Zero();
  for (int n = 0; n < N; ++n) p += y.segment<2>(2 * N + 2 * n);
  return scenario_.plant.nodeMass * p;
}

// Moves the fingers to time t: the hand centre from the schedule, each finger along its slide (closing,
// following the dough's surface while pressed on it, or opening), stopped by walls and by each other.
void PickAndPlaceEngine::placeFingers(double t, double h) {
  const GripperSpec& g = scenario_.gripper;
  const GripperSchedule& schedule = *dough_->schedule;
  const Vec2 hand = schedule.handCentre(t);
  // The fingers are placed against where the dough will be at the end of the step (its nodes moved on
  // by their velocities), so that a carried object does not run into its trailing fingers.
  std::vector<Vec2> boundary = boundaryNow();
  {
    const Eigen::VectorXd& y = dough_->integrator->state();
    const int v = dough_->dynamics->velocityOffset();
    for (size_t k = 0; k < boundary.size(); ++k) boundary[k] += h * y.segment<2>(v + 2 * mesh_.boundary[k]);
  }
  const double slideSpeed =
      (g.openRadius - g.fingertipRadius) / g.closeTime;  // m/s: full travel in the close time
  const bool walls = schedule.wallsActive(t);
  for (size_t f = 0; f < fingers_.size(); ++f) {
    Finger& finger = fingers_[f];
    const double oldRho = finger.rho;
    double rho = finger.rho;
    finger.lastCentre = finger.centre;
    if (schedule.fingersOpening(t)) {
      finger.touching = finger.anchored = false;
      rho = std::min(g.openRadius, rho + slideSpeed * h);
    } else if (schedule.fingersClosing(t)) {
      if (!finger.touching) rho = std::max(g.fingertipRadius, rho - slideSpeed * h);
      // Onto the surface: a pressed finger follows it, a closing one stops on it.
      for (int it = 0; it < kFollowIterations; ++it) {
        const ContactGeometry c =
            fingerBoundaryContact(boundary, hand + rho * finger.axis, g.fingertipRadius, kQueryMargin);
        if (!c.found || (!finger.touching && c.separation > 0.0)) break;
        const double alongSlide = std::max(0.2, c.normal.dot(finger.axis));
        rho -= c.separation / alongSlide;
        finger.touching = true;
      }
    }
    // Walls and the other fingers stop the slide: the largest part of the motion that overlaps nothing.
    auto blocked = [&](double r) {
      const Vec2 c = hand + r * finger.axis;
      if (walls)
        for (const TrayWall& w : g.walls)
          if (const ContactGeometry wc = fingerWallContact(w, c, g.fingertipRadius, kQueryMargin);
              wc.found && wc.separation < 0.0)
            return true;
      for (size_t o = 0; o < fingers_.size(); ++o)
        if (o != f)
          if (const ContactGeometry fc =
                  fingerFingerContact(c, fingers_[o].centre, g.fingertipRadius, kQueryMargin);
              fc.found && fc.separation < 0.0)
            return true;
      return false;
    };
    if (blocked(rho) && !blocked(oldRho)) {
      double free = 0.0, hit = 1.0;  // fractions of the motion oldRho -> rho
      for (int it = 0; it < kLineSearchIterations; ++it) {
        const double mid = 0.5 * (free + hit);
        (blocked(oldRho + mid * (rho - oldRho)) ? hit : free) = mid;
      }
      rho = oldRho + free * (rho - oldRho);
      ++stats_.wallStops;
    }
    finger.rho = rho;
    finger.centre = hand + rho * finger.axis;
    const std::vector<ContactGeometry> all =
        fingerBoundaryContacts(boundary, finger.centre, g.fingertipRadius, kQueryMargin);
    finger.contact = ContactGeometry();
    for (const ContactGeometry& c : all)
      if (!finger.contact.found || c.separation < finger.contact.separation) finger.contact = c;
    if (finger.touching && !(finger.contact.found && finger.contact.separation <= kTouching))
      finger.touching = false;
    finger.patch.clear();
    finger.patchWeights.clear();
    if (finger.touching) {
      // Each edge within kPatchWidth of touching weighs by how close it is: the patch's normal and the
      // load shares then change continuously as edges come and go under a finger sitting in a dent.
      Vec2 normal = Vec2::Zero(), point = Vec2::Zero();
      double total = 0.0;
      for (const ContactGeometry& c : all)
        if (const double w = kPatchWidth - (c.separation - finger.contact.separation); w > 0.0) {
          finger.patch.push_back(c);
          finger.patchWeights.push_back(w);
          normal += w * c.normal;
          point += w * c.point;
          total += w;
        }
      for (double& w : finger.patchWeights) w /= total;
      finger.patchNormal = normal.normalized();
      finger.patchPoint = point / total;
    }
    if (!finger.touching) finger.anchored = false;
  }
}

// The fingers' forces on the dough for the coming macro step, from the dough's state at its start and
// the fingers placed for its end; reached linearly over the step (Dough::loadAt).
void PickAndPlaceEngine::computeForces(double t, double h) {
  const GripperSpec& g = scenario_.gripper;
  const GripperSchedule& schedule = *dough_->schedule;
  const Eigen::VectorXd& y = dough_->integrator->state();
  const int nb = static_cast<int>(mesh_.boundary.size());
  dough_->previousLoad.swap(dough_->load);
  std::fill(dough_->load.begin(), dough_->load.end(), 0.0);
  dough_->loadStart = t - h;
  dough_->loadStep = h;
  const double gripCommand = g.gripForce * schedule.gripShare(t);           // N
  const double weight = mass_ * g.gravity / 3.0 * schedule.weightShare(t);  // N per finger
  const double mu = g.frictionCoefficient;
  // Critical damping of the rigid mode of a third of the object on the stick spring.
  const double stickDamping = 2.0 * std::sqrt(g.stickStiffness * mass_ / 3.0);
  const Vec2 hand = schedule.handCentre(t);
  const int vOffset = dough_->dynamics->velocityOffset();
  for (size_t f = 0; f < fingers_.size(); ++f) {
    Finger& finger = fingers_[f];
    finger.forceOnObject.setZero();
    finger.normal = finger.tangential = 0.0;
    finger.slip = false;
    if (!finger.touching || finger.patch.empty()) continue;
    const Vec2 n = finger.patchNormal, tangent = perp(n);
    // Grab the boundary node nearest the patch: the material point the sticking fingertip holds.
    auto grab = [&] {
      double best = 1e300;
      for (int b : mesh_.boundary)
        if (const double d = (y.segment<2>(2 * b) - finger.patchPoint).squaredNorm(); d < best)
          best = d, finger.anchorNode = b;
      finger.anchorOffset =
          y.segment<2>(2 * finger.anchorNode) - finger.centre;  // the slide is measured from here
    };
    if (!finger.anchored) {
      finger.anchored = true;
      grab();
    }
    const Vec2 slide = y.segment<2>(2 * finger.anchorNode) - (finger.centre + finger.anchorOffset);
    // Spring on the tangential slide, damper on its rate; both projected on the current tangent (the
    // patch normal turns as the dough dents, so the projection is taken after the difference).
    const Vec2 slideT = slide.dot(tangent) * tangent;
    // The rate from the node's velocity in the state and the fingertip's over the step (smooth, unlike
    // differences of the slide, which carry the surface-following's micrometre corrections).
    const Vec2 fingerVelocity = (finger.centre - finger.lastCentre) / h;
    const Vec2 rateT =
        (Vec2(y.segment<2>(vOffset + 2 * finger.anchorNode)) - fingerVelocity).dot(tangent) * tangent;
    const Vec2 stick = -g.stickStiffness * slideT - stickDamping * rateT;  // N, tangential, on the dough
    double pad = gripCommand;  // N, normal load on the fingertip pad
    Vec2 servoTangential = Vec2::Zero();
    const bool attached = g.pad == PadType::Attached;
    const bool servoing = g.shapeControl && gripCommand > 0.0;
    Vec2 servo = Vec2::Zero();  // N, the shape servo: a PD pulling the held node to its original place
                                // carried with the hand
    if (servoing) {
      const Vec2 error = y.segment<2>(2 * finger.servoNode) - (hand + finger.servoRest);
      const Vec2 handVelocity = (hand - schedule.handCentre(t - h)) / h;
      const Vec2 errorRate = Vec2(y.segment<2>(vOffset + 2 * finger.servoNode)) - handVelocity;
      servo = -g.shapeKp * error - g.shapeKd * errorRate;
    }
    if (servoing && attached) {
      // An attached pad pushes and pulls and its attachment carries the weight: the servo alone sets
      // the contact force, with no squeeze to hold and no cone to respect.
      pad = -servo.dot(n);
      servoTangential = servo.dot(tangent) * tangent;
    } else if (servoing) {
      // A friction pad: the servo's normal part changes the pad load, but never below what holds the
      // object with the stick force (or below the commanded grip when that is less); its tangential part
      // uses only what the friction cone leaves after the weight and the stick force. The controller
      // limits itself to the cone, so its clipping is not a slip.
      // 2 % above the cone's edge, so that the stick force keeps room to change within one step.
      const double holding = kHoldingMargin * std::sqrt(weight * weight + stick.squaredNorm()) / mu;
      pad = std::max(gripCommand - servo.dot(n), std::min(gripCommand, holding));
      const double capacity = mu * pad;
      const double budget = std::sqrt(std::max(0.0, capacity * capacity - weight * weight)) - stick.norm();
      servoTangential = servo.dot(tangent) * tangent;
      if (servoTangential.norm() > std::max(0.0, budget))
        servoTangential *= std::max(0.0, budget) / servoTangential.norm();
    }
    if (!attached) pad = std::max(pad, 0.0);  // a friction pad only pushes
    const double capacity = mu * pad;
    Vec2 inPlane = stick;
    bool slip = false;
    if (attached) {
      // Held by the attachment: the stick spring is the pad's grip on its material point, unlimited.
    } else if (capacity < weight) {
      slip = true;  // the weight alone exceeds the cone: the object slides out of the grip
      inPlane.setZero();
      if (droppedFinger_ < 0) {
        droppedFinger_ = static_cast<int>(f);
        message_ = "the object slipped out of the grip at t = " + formatNumber(t, 6) + " s: finger " +
                   std::to_string(f) + " carries " + formatNumber(weight, 4) +
                   " N of weight with mu N = " + formatNumber(capacity, 4) + " N";
      }
    } else {
      const double available = std::sqrt(capacity * capacity - weight * weight);
      if (inPlane.norm() > available * (1.0 + 1e-12)) {
        slip = true;  // kinetic friction opposing the slide, what the weight leaves of mu N
        inPlane *= available / inPlane.norm();
      }
    }
    inPlane += servoTangential;
    if (slip) {
      // Sliding with no weight on the fingertips (closing, opening) is not the object slipping.
      slip = weight > 0.0;
      grab();  // re-grab where the fingertip is now
      if (slip && !stats_.slipped) {
        stats_.slipped = true;
        stats_.firstSlipTime = t;
        stats_.firstSlipFinger = static_cast<int>(f);
      }
    }
    const Vec2 onObject = -pad * n + inPlane;
    const Vec2 onFinger = pad * n - inPlane;  // the dough's reaction, written from the finger's side
    // The load goes to the nodes of the touched edges, each edge's share split between its two nodes by
    // where the contact lies on it.
    Vec2 applied = Vec2::Zero();
    for (size_t j = 0; j < finger.patch.size(); ++j) {
      const ContactGeometry& c = finger.patch[j];
      const double share = finger.patchWeights[j];
      const int a = mesh_.boundary[c.edge], b = mesh_.boundary[(c.edge + 1) % nb];
      const Vec2 la = share * (1.0 - c.lambda) * onObject, lb = share * c.lambda * onObject;
      dough_->load[2 * a] += la.x(), dough_->load[2 * a + 1] += la.y();
      dough_->load[2 * b] += lb.x(), dough_->load[2 * b + 1] += lb.y();
      applied += la + lb;
    }
    stats_.maxActionReactionError = std::max(stats_.maxActionReactionError, (applied + onFinger).norm());
    stats_.fingerImpulse += h * onFinger;
    finger.forceOnObject = applied;
    finger.normal = pad;
    finger.tangential = std::sqrt(inPlane.squaredNorm() + weight * weight);
    finger.slip = slip;
  }
}

void PickAndPlaceEngine::measurePenetration(double t) {
  const GripperSpec& g = scenario_.gripper;
  const std::vector<Vec2> boundary = boundaryNow();
  const bool walls = dough_->schedule->wallsActive(t);
  for (size_t f = 0; f < fingers_.size(); ++f) {
    const Finger& finger = fingers_[f];
    const ContactGeometry c = fingerBoundaryContact(boundary, finger.centre, g.fingertipRadius, kQueryMargin);
    if (c.found && -c.separation > stats_.maxFingerDoughPenetration) {
      stats_.maxFingerDoughPenetration = -c.separation;
      stats_.maxFingerDoughPenetrationTime = t;
    }
    for (size_t o = f + 1; o < fingers_.size(); ++o) {
      const ContactGeometry fc =
          fingerFingerContact(finger.centre, fingers_[o].centre, g.fingertipRadius, kQueryMargin);
      if (fc.found)
        stats_.maxFingerFingerPenetration = std::max(stats_.maxFingerFingerPenetration, -fc.separation);
    }
    if (!walls) continue;
    for (const TrayWall& w : g.walls) {
      const ContactGeometry wc = fingerWallContact(w, finger.centre, g.fingertipRadius, kQueryMargin);
      if (wc.found)
        stats_.maxFingerWallPenetration = std::max(stats_.maxFingerWallPenetration, -wc.separation);
    }
  }
  if (walls)
    for (const TrayWall& w : g.walls)
      for (const Vec2& p : boundary)
        stats_.maxDoughWallPenetration = std::max(stats_.maxDoughWallPenetration, pointWallDepth(w, p));
}

bool PickAndPlaceEngine::macroStep(double h) {
  const double t1 = t_ + h;
  placeFingers(t1, h);
  computeForces(t1, h);
  if (!dough_->integrator->advanceTo(t1)) {
    status_ = RunStatus::Diverged;
    message_ = "the integrator failed at t = " + formatNumber(t_, 6) + " s: " + dough_->integrator->error();
    return false;
  }
  t_ = t1;
  ++stepIndex_;
  if (!checkState()) return false;
  measurePenetration(t_);
  if (droppedFinger_ >= 0) {
    // The object falls out of the hand: the task failed here (what the plane cannot show). The step is
    // recorded so that the record ends with the slip.
    status_ = RunStatus::Error;
    record(true);
    return false;
  }
  return true;
}

bool PickAndPlaceEngine::checkState() {
  const Eigen::VectorXd& y = dough_->integrator->state();
  if (!y.allFinite()) {
    status_ = RunStatus::Diverged;
    message_ = "the state became non-finite at t = " + formatNumber(t_, 6) + " s";
    return false;
  }
  const Vec2 hand = dough_->schedule->handCentre(t_);
  for (int n = 0; n < mesh_.nodeCount(); ++n) {
    // Measured from where the object is carried, so that the transport itself is not an explosion.
    const double moved = (y.segment<2>(2 * n) - (mesh_.nodes[n] + hand - restCentroid_)).norm();
    if (!(moved <= 10.0 * objectSize_)) {  // NaN too
      status_ = RunStatus::Diverged;
      message_ = "the object exploded at t = " + formatNumber(t_, 6) + " s: node " + std::to_string(n) +
                 " moved " + formatNumber(moved, 4) + " m";
      return false;
    }
  }
  return true;
}

void PickAndPlaceEngine::record(bool frameToo) {
  const Eigen::VectorXd& y = dough_->integrator->state();
  const int N = mesh_.nodeCount();
  Sample s;
  s.t = t_;
  // Pose: centroid, and the rotation of the best rigid fit of rest to current positions.
  Vec2 c = Vec2::Zero();
  for (int n = 0; n < N; ++n) c += y.segment<2>(2 * n);
  c /= N;
  double sinSum = 0.0, cosSum = 0.0;
  for (int n = 0; n < N; ++n) {
    const Vec2 a = mesh_.nodes[n] - restCentroid_, b = y.segment<2>(2 * n) - c;
    cosSum += a.dot(b);
    sinSum += a.x() * b.y() - a.y() * b.x();
  }
  const double theta = std::atan2(sinSum, cosSum);
  s.pose = Eigen::Vector3d(c.x(), c.y(), theta);
  // Shape error: every boundary node against the original boundary carried with the pose.
  Eigen::Matrix2d rotation;
  rotation << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  std::vector<Vec2> posed;
  posed.reserve(restBoundary_.size());
  for (const Vec2& p : restBoundary_) posed.push_back(c + rotation * (p - restCentroid_));
  const std::vector<Vec2> boundary = boundaryNow();
  double sq = 0.0, sum = 0.0;
  const size_t nb = posed.size();
  for (const Vec2& p : boundary) {
    double d = 1e300;
    for (size_t k = 0; k < nb; ++k) d = std::min(d, segmentDistance(p, posed[k], posed[(k + 1) % nb]));
    sq += d * d;
    sum += d;
  }
  s.rmsError = std::sqrt(sq / static_cast<double>(boundary.size()));
  s.boundaryError = sum / static_cast<double>(boundary.size());
  s.area = polygonArea(boundary);
  s.areaError = std::abs(s.area - restArea_);
  for (const Finger& f : fingers_) {
    s.contactForce.push_back(f.forceOnObject);
    s.fingers.push_back(f.sample());
  }
  recording_.samples.push_back(std::move(s));
  if (!frameToo || !recordFrames_) return;
  Frame fr;
  fr.t = t_;
  fr.nodes.assign(y.data(), y.data() + 2 * N);
  const std::vector<double> T = dough_->dynamics->tensions(y.data());
  fr.tension.assign(T.begin(), T.end());
  for (const Finger& f : fingers_) {
    fr.fingers.push_back(static_cast<float>(f.centre.x()));
    fr.fingers.push_back(static_cast<float>(f.centre.y()));
  }
  recording_.frames.push_back(std::move(fr));
}

RunStatus PickAndPlaceEngine::advanceTo(double tRequested) {
  if (status_ == RunStatus::Error || status_ == RunStatus::Diverged || status_ == RunStatus::Finished)
    return status_;
  // The run ends with the operation, or earlier when the integrator's end time says so (rheoshape-cli
  // --t-end), like a shaping run.
  const double end = runEnd(scenario_);
  const double tEnd = std::min(tRequested, end);
  const IntegratorSpec& is = scenario_.integrator;
  const double h = scenario_.gripper.macroStep;
  status_ = RunStatus::Running;
  stopRequested_ = false;
  const double last = end - 1e-6 * is.samplePeriod;  // a sample from here on is the run's last
  while (!stopRequested_ && t_ < last) {
    double nextSample = static_cast<double>(sampleIndex_ + 1) * is.samplePeriod;
    // When the end is not a whole number of periods, the last sample is at the end, less than a period
    // after the one before.
    if (nextSample > end + 1e-12 * end) nextSample = end;
    if (nextSample > tEnd + 1e-12 * end) break;
    while (t_ < nextSample) {
      const double remaining = nextSample - t_;
      const double step = remaining <= h * (1.0 + 1e-9) ? remaining : h;
      if (!macroStep(step)) return status_;
      if (step == remaining) t_ = nextSample;
    }
    ++sampleIndex_;
    const double nextFrame = static_cast<double>(frameIndex_ + 1) * is.framePeriod;
    // The last sample is a frame too, so that a replay ends where the run did.
    const bool frame = t_ >= nextFrame - 1e-9 * is.samplePeriod || t_ >= last;
    if (frame) ++frameIndex_;
    record(frame);
    if (stopAtSlip_ && stats_.slipped) break;
  }
  status_ = t_ >= last ? RunStatus::Finished : RunStatus::Ready;
  return status_;
}

Snapshot PickAndPlaceEngine::snapshot() const {
  const Eigen::VectorXd& y = dough_->integrator->state();
  const int N = mesh_.nodeCount();
  Snapshot s;
  s.t = t_;
  for (int n = 0; n < N; ++n) {
    s.nodes.push_back(y.segment<2>(2 * n));
    s.velocities.push_back(y.segment<2>(2 * N + 2 * n));
  }
  s.tension = dough_->dynamics->tensions(y.data());
  for (const Finger& f : fingers_) {
    s.contactForce.push_back(f.forceOnObject);
    s.fingers.push_back(f.sample());
  }
  return s;
}

std::unique_ptr<Engine> makePickAndPlaceEngine(const Scenario& scenario, SetupMode mode,
                                               const EngineChecks& checks) {
  return std::make_unique<PickAndPlaceEngine>(scenario, mode, checks);
}

double minimumHoldingGripForce(const Scenario& scenario, double lo, double hi, double tolerance) {
  auto holds = [&scenario](double grip) {
    Scenario s = scenario;
    s.gripper.gripForce = grip;
    PickAndPlaceEngine engine(s, SetupMode::Batch);  // no frames are needed
    engine.setStopAtSlip(true);
    // The weight is on the fingertips from lift to the end of lower.
    const RunStatus status = engine.advanceTo(GripperSchedule(s.gripper).start(GripPhase::Open));
    if (engine.statistics().slipped) return false;  // a slip, or the object fell (status Error)
    if (status == RunStatus::Diverged || status == RunStatus::Error)
      throw std::runtime_error(engine.message());
    return true;
  };
  if (!holds(hi))
    throw std::runtime_error("the grip force " + formatNumber(hi, 4) + " N does not hold the object");
  if (holds(lo))
    throw std::runtime_error("the grip force " + formatNumber(lo, 4) + " N already holds the object");
  while (hi - lo >= tolerance) {
    const double mid = 0.5 * (lo + hi);
    (holds(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace rheo
