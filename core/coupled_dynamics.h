#pragma once
// The coupled first-order system y' = f(y) of the object and the arms holding it (paper eq. 9-14):
// the plant with the TRUE material, each arm's computed-torque (and optionally robust) controller with
// the MODEL material, evaluated inside the right-hand side so that the implicit integrator treats the
// closed loop as one stiff system (a sampled controller cancelling c ~ 1e3 N s/m goes unstable).
//
// State layout, all in SI units:
//   y[0, 2N)            node positions x0 y0 x1 y1 ... (m); a held node's position is its arm's tip
//   y[2N, 4N)           node velocities (m/s)
//   y[4N, 4N+NE)        plant element Voigt stretch s = R1 - L1 (m)
//   y[4N+NE, +NO)       the controllers' estimate s_hat of the stretch of the elements touching a
//                       held node, integrated with the MODEL material from the measured node motion.
//                       Only present when model != plant; with an exact model s_hat = s identically.
#include "core/arm.h"
#include "core/material.h"
#include "core/mesh.h"
#include "core/scenario.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

namespace rheo {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, std::int64_t>;

/// One actuation point: a boundary node held by one arm.
struct HeldNode {
  int node = 0;
  Eigen::Vector2d target;     // m, p_d from the planner (constant: pdd_d = pd_d = 0)
  std::vector<int> elements;  // elements incident to the node
};

/// The constant description the dynamics evaluate.
struct DynamicsModel {
  Mesh mesh;
  Material plant;
  Material model;
  std::vector<TwoLinkArm> arms;  // arms[c] holds held[c]
  std::vector<HeldNode> held;
  double kp = 500.0;  // 1/s^2
  double kd = 50.0;   // 1/s
  RobustSpec robust;

  bool hasObserver() const { return !(plant == model); }
};

/// Per-contact quantities at one state, for recording and drawing.
struct ContactReading {
  Eigen::Vector2d position;  // m
  Eigen::Vector2d force;     // N, exerted by the arm on the object
  Eigen::Vector2d q, qd;     // rad, rad/s
  Eigen::Vector2d torque;    // N m
  Eigen::Vector2d robust;    // m/s^2, the robust term dv (zero when off)
};

class CoupledDynamics {
public:
  explicit CoupledDynamics(DynamicsModel model);

  const DynamicsModel& model() const { return m_; }
  int size() const { return size_; }
  int nodeCount() const { return N_; }
  int elementCount() const { return NE_; }
  int positionOffset() const { return 0; }
  int velocityOffset() const { return 2 * N_; }
  int stretchOffset() const { return 4 * N_; }
  int observerOffset() const { return 4 * N_ + NE_; }

  /// The state at rest in the mesh's rest positions.
  Eigen::VectorXd restState() const;

  /// f(y). Returns 0, or 1 when an arm cannot reach its node in this (trial) state: the integrator
  /// retries with a smaller step. readings, if given, receives one ContactReading per contact.
  int rhs(const double* y, double* ydot, std::vector<ContactReading>* readings = nullptr) const;
  /// The contacts' readings alone (cheaper than rhs(): only the held nodes and their elements).
  /// Returns false when an arm cannot reach its node.
  bool contactReadings(const double* y, std::vector<ContactReading>& readings) const;
  /// The plant's internal force on the held node of contact c, N.
  Eigen::Vector2d heldInternalForce(const double* y, int c) const;
  /// The same from values kept in the caller's own order: component i of the state is values[row[i]],
  /// with x and y of a node's position (velocity) next to each other, so that only the rows of the x
  /// components (and of the stretches) are read. row need only be valid for heldInternalForceInputs().
  Eigen::Vector2d heldInternalForce(const double* values, const int* row, int c) const;
  /// The indices of y that heldInternalForce() reads for any contact (ascending, no repeats): the
  /// positions and velocities of both ends of each element at a held node, and its internal state.
  std::vector<int> heldInternalForceInputs() const;
  /// df/dy with a fixed sparsity pattern (the same entries every call, zeros included). Passing back
  /// the matrix of the previous call refills its values in place.
  /// The held nodes' rows neglect the slow variation of the arm inertia with q.
  int jacobian(const double* y, SparseMatrix& J) const;

  /// The contact whose arm could not reach its node in the last rhs() that returned 1, else -1.
  int lastFailedContact() const { return lastFailedContact_; }

  /// Plant tensions (N) of all elements at y.
  std::vector<double> tensions(const double* y) const;

private:
  int heldIndexOfNode(int node) const { return heldOfNode_[node]; }
  /// heldInternalForce() reading the state through state.position(node), state.velocity(node) and
  /// state.stretch(element).
  template <class State>
  Eigen::Vector2d heldInternalForceOf(const State& state, int c) const;
  /// rho of eq. 36 for contact c with the held node at p, pd.
  double rhoBound(const double* y, int c, const Eigen::Matrix2d& lambdaCart, const Eigen::Vector2d& p,
                  const Eigen::Vector2d& pd) const;
  /// The held node's acceleration at state y with its own position p and velocity pd put in, so that
  /// the Jacobian can difference it. Returns false when the arm cannot reach p.
  bool heldAcceleration(const double* y, int c, const Eigen::Vector2d& p, const Eigen::Vector2d& pd,
                        Eigen::Vector2d* pdd, ContactReading* reading) const;

  DynamicsModel m_;
  int N_ = 0, NE_ = 0, NO_ = 0, size_ = 0;
  std::vector<int> heldOfNode_;         // -1 for free nodes
  std::vector<int> observerOfElement_;  // -1 or index into the observer block
  std::vector<int> observedElement_;    // element of each observer state
  double p12_ = 0.0, p22_ = 0.0;        // B^T P_s weights of the robust loop
  // jacobian(): its entries in a fixed order, and where each lands in J's values (found on the first
  // call), so that later calls scatter instead of sorting.
  mutable std::vector<Eigen::Triplet<double, std::int64_t>> jacobianEntries_;
  mutable std::vector<std::int64_t> jacobianSlot_;
  mutable std::int64_t jacobianNonZeros_ = -1;
  mutable std::vector<double> force_;  // scratch: internal force per node (plant)
  mutable int lastFailedContact_ = -1;
};

}  // namespace rheo
