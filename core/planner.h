#pragma once
// The optimisation planner of the paper's eq. 15-17: for initial contact points p_i and a desired
// curve c(sigma), find sigma_i minimising Pi = sum_i (p_i - c(sigma_i))^T W_i (p_i - c(sigma_i)).
#include "core/shape.h"

#include <vector>

namespace rheo {

struct PlannerOptions {
  Vec2 weight = Vec2(1.0, 1.0);  // diagonal of every W_i (dimensionless); the paper's W_i = I
  int seedSamples = 720;         // coarse scan per contact that seeds the local optimiser
  double tolerance = 1e-12;      // relative tolerance on sigma for NLopt
};

struct PlanResult {
  std::vector<double> sigma;  // sigma_i in [0, 1), one per contact
  std::vector<Vec2> targets;  // c(sigma_i), m
  double energy = 0.0;        // Pi at the optimum, m^2 (times the weights)
};

/// Solves eq. 16 with NLopt (gradient-based, from the best seed of a coarse scan per contact).
/// Ties (two equally close points on the curve, as for the square's contacts at 0, 90, 180 and
/// 270 degrees) are broken towards the smaller sigma in [0, 1) of the seed scan.
PlanResult planTargets(const std::vector<Vec2>& contacts, const ClosedCurve& desired,
                       const PlannerOptions& options = {});

/// Pi for given sigma (eq. 15).
double planEnergy(const std::vector<Vec2>& contacts, const ClosedCurve& desired,
                  const std::vector<double>& sigma, const Vec2& weight);

}  // namespace rheo
