// The planner of the paper's eq. 15-17: the parameters sigma_i on the desired curve that minimise
// Pi = sum_i (p_i - c(sigma_i))^T W (p_i - c(sigma_i)), solved with NLopt over all sigma_i at once.
//
// Pi is a sum of one-dimensional terms, and each term can have several local minima (a contact
// between two lobes of a star, or equidistant from two edges of the square). A coarse scan picks,
// per contact, the best of seedSamples equally spaced sigma; the best sample s_k brackets the minimum
// of its basin in [s_(k-1), s_(k+1)], and the gradient method only refines inside that bracket
// (bounds), so it can neither wander into another basin nor past a corner it did not start at.
#include "core/planner.h"

#include "core/format_number.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rheo {
namespace {

/// One contact's term of eq. 15 and its derivative (eq. 17) along the curve.
struct ContactTerm {
  Vec2 p;                    // m, the contact
  const ClosedCurve* curve;  // the desired curve
  Vec2 w;                    // diagonal of W

  double energy(double s) const { return energyAt(curve->point(s)); }
  /// The energy with the curve point c(s) given, m^2.
  double energyAt(const Vec2& c) const {
    const Vec2 e = p - c;
    return w.x() * e.x() * e.x() + w.y() * e.y() * e.y();
  }
  /// dPi_i/dsigma = -2 (p - c)^T W t for the curve direction t (c' from above unless told otherwise).
  double slope(double s, const Vec2& t) const {
    const Vec2 e = p - curve->point(s);
    return -2.0 * (w.x() * e.x() * t.x() + w.y() * e.y() * t.y());
  }
  double slope(double s) const { return slope(s, curve->tangent(s)); }
};

/// Golden-section search for the minimum of a unimodal term on [lo, hi]; the ends count too, so a
/// minimum at a corner that bounds the bracket is found.
double goldenMinimum(const ContactTerm& term, double lo, double hi, double tolerance) {
  const double invPhi = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = lo, b = hi;
  double x1 = b - invPhi * (b - a), x2 = a + invPhi * (b - a);
  double f1 = term.energy(x1), f2 = term.energy(x2);
  for (int it = 0; it < 200 && b - a > tolerance; ++it) {
    if (f1 <= f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - invPhi * (b - a);
      f1 = term.energy(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + invPhi * (b - a);
      f2 = term.energy(x2);
    }
  }
  double best = f1 <= f2 ? x1 : x2;
  double fBest = std::min(f1, f2);
  for (double end : {lo, hi}) {
    const double f = term.energy(end);
    if (f < fBest) {
      fBest = f;
      best = end;
    }
  }
  return best;
}

/// Where one contact's local search runs: sigma in [lo, hi] (unwrapped), starting at start.
struct Bracket {
  double lo = 0.0;
  double hi = 0.0;
  double start = 0.0;
  bool fixed = false;  // the minimum is the seed itself (a corner): nothing to refine
};

/// Relative tolerance under which two seed energies count as a tie (the smaller sigma wins).
constexpr double kTieTolerance = 1e-9;

/// The best sample of the coarse scan; ties go to the smallest sigma, as planner.h promises.
/// samplePoints: the curve at sigma = k / samples, the same for every contact.
double bestSeed(const ContactTerm& term, const std::vector<Vec2>& samplePoints) {
  const int samples = static_cast<int>(samplePoints.size());
  std::vector<double> energy(static_cast<std::size_t>(samples));
  double least = std::numeric_limits<double>::infinity();
  for (int k = 0; k < samples; ++k) {
    energy[static_cast<std::size_t>(k)] = term.energyAt(samplePoints[static_cast<std::size_t>(k)]);
    least = std::min(least, energy[static_cast<std::size_t>(k)]);
  }
  const double tie = least + kTieTolerance * least;
  for (int k = 0; k < samples; ++k) {
    if (energy[static_cast<std::size_t>(k)] <= tie) return static_cast<double>(k) / samples;
  }
  return 0.0;  // unreachable for finite energies
}

/// The bracket of one contact. On a smooth curve it is the seed's two neighbouring intervals. Where
/// the curve has a corner at the seed (a degree-1 B-spline vertex, a superellipse cusp), the
/// derivative there is one-sided, so the bracket is the side into which the energy falls, or the seed
/// itself when it rises on both sides.
Bracket bracketFor(const ContactTerm& term, double seed, double spacing, double tolerance) {
  Bracket bracket{seed - spacing, seed + spacing, seed, false};
  const Vec2 above = term.curve->tangent(seed);
  const Vec2 below = term.curve->tangent(seed - 1e-9 * spacing);  // inside the previous span
  const bool corner = (above - below).norm() > 1e-6 * (above.norm() + below.norm());
  if (!corner) return bracket;
  const bool fallsAbove = term.slope(seed, above) < 0.0;
  const bool fallsBelow = term.slope(seed, below) > 0.0;  // the energy decreases as sigma decreases
  if (fallsAbove && fallsBelow) {
    // The seed is a local maximum between two edges: refine both sides, keep the better, and on a
    // tie the smaller sigma in [0, 1).
    const double up = goldenMinimum(term, seed, seed + spacing, tolerance);
    const double down = goldenMinimum(term, seed - spacing, seed, tolerance);
    const double fUp = term.energy(up), fDown = term.energy(down);
    const bool tie = std::abs(fUp - fDown) <= kTieTolerance * std::min(fUp, fDown);
    const bool takeUp = tie ? wrapUnit(up) < wrapUnit(down) : fUp < fDown;
    return takeUp ? Bracket{seed, seed + spacing, up, false} : Bracket{seed - spacing, seed, down, false};
  }
  if (fallsAbove) return Bracket{seed, seed + spacing, seed, false};
  if (fallsBelow) return Bracket{seed - spacing, seed, seed, false};
  return Bracket{seed, seed, seed, true};
}

/// The NLopt objective: Pi over the contacts still free, with its analytic gradient.
struct Objective {
  const std::vector<ContactTerm>* terms;
  const std::vector<Bracket>* brackets;
  const std::vector<std::size_t>* free;  // index of each optimisation variable's contact
  double below;                          // sigma step that reaches into the span below a point
  double scale;                          // 1/m^2: makes Pi dimensionless, of order one
};

double objective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  const auto* o = static_cast<const Objective*>(data);
  double pi = 0.0;
  for (std::size_t v = 0; v < x.size(); ++v) {
    const std::size_t i = (*o->free)[v];
    const ContactTerm& term = (*o->terms)[i];
    pi += term.energy(x[v]);
    if (grad.empty()) continue;
    // At the upper bound the derivative that matters is the one from below: tangent() is taken from
    // above, which at a corner belongs to the next edge, outside the bracket.
    const bool atUpper = x[v] >= (*o->brackets)[i].hi;
    grad[v] = atUpper ? term.slope(x[v], term.curve->tangent(x[v] - o->below)) : term.slope(x[v]);
  }
  bool finite = std::isfinite(pi);
  for (double& g : grad) {
    g *= o->scale;
    finite = finite && std::isfinite(g);
  }
  // NLopt turns this into an exception from optimize(), and the planner falls back to golden section.
  if (!finite) throw std::domain_error("non-finite energy or gradient");
  return pi * o->scale;
}

void validate(const std::vector<Vec2>& contacts, const PlannerOptions& options) {
  const Vec2& w = options.weight;
  if (!std::isfinite(w.x()) || !std::isfinite(w.y()) || !(w.x() > 0.0) || !(w.y() > 0.0))
    throw std::invalid_argument("weight: both entries must be finite and > 0, got (" + formatNumber(w.x()) +
                                ", " + formatNumber(w.y()) + ")");
  if (options.seedSamples < 3)
    throw std::invalid_argument("seedSamples: must be >= 3, got " + std::to_string(options.seedSamples));
  if (!std::isfinite(options.tolerance) || !(options.tolerance > 0.0))
    throw std::invalid_argument("tolerance: must be finite and > 0, got " + formatNumber(options.tolerance));
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    if (!std::isfinite(contacts[i].x()) || !std::isfinite(contacts[i].y()))
      throw std::invalid_argument("contacts[" + std::to_string(i) + "]: must be finite, got (" +
                                  formatNumber(contacts[i].x()) + ", " + formatNumber(contacts[i].y()) + ")");
  }
}

}  // namespace

PlanResult planTargets(const std::vector<Vec2>& contacts, const ClosedCurve& desired,
                       const PlannerOptions& options) {
  validate(contacts, options);
  const std::size_t n = contacts.size();
  const double spacing = 1.0 / options.seedSamples;

  std::vector<ContactTerm> terms;
  terms.reserve(n);
  for (const Vec2& p : contacts) terms.push_back(ContactTerm{p, &desired, options.weight});

  std::vector<Vec2> samplePoints(static_cast<std::size_t>(options.seedSamples));
  for (int k = 0; k < options.seedSamples; ++k)
    samplePoints[static_cast<std::size_t>(k)] = desired.point(static_cast<double>(k) / options.seedSamples);
  std::vector<Bracket> brackets(n);
  std::vector<double> x(n);
  std::vector<std::size_t> free;
  for (std::size_t i = 0; i < n; ++i) {
    brackets[i] = bracketFor(terms[i], bestSeed(terms[i], samplePoints), spacing, options.tolerance);
    x[i] = brackets[i].start;
    if (!brackets[i].fixed) free.push_back(i);
  }

  if (!free.empty()) {
    std::vector<double> lower, upper, start;
    for (std::size_t i : free) {
      lower.push_back(brackets[i].lo);
      upper.push_back(brackets[i].hi);
      start.push_back(brackets[i].start);
    }
    std::vector<double> solution = start;
    bool usable = true;
    try {
      nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(free.size()));
      // L-BFGS stops on an absolute gradient threshold of its own: Pi in units of the curve's size
      // squared (that of a disc of its area, A / pi) makes that threshold scale with the curve. The
      // area is exact for the analytic curves; their perimeter would cost an arc-length table.
      const double area = std::abs(desired.area());
      const double scale =
          area > 0.0 && std::isfinite(std::numbers::pi / area) ? std::numbers::pi / area : 1.0;
      Objective data{&terms, &brackets, &free, 1e-9 * spacing, scale};
      opt.set_min_objective(objective, &data);
      opt.set_lower_bounds(lower);
      opt.set_upper_bounds(upper);
      opt.set_xtol_abs(options.tolerance);  // sigma lives on the unit period: absolute is relative to it
      opt.set_xtol_rel(options.tolerance);
      opt.set_maxeval(1000 + 100 * static_cast<int>(free.size()));
      double value = 0.0;
      opt.optimize(solution, value);
      usable = std::isfinite(value);
    } catch (const nlopt::roundoff_limited&) {
      // NLopt leaves its best point in solution; it is as good as rounding allows. Checked below.
    } catch (const std::exception&) {
      usable = false;  // any other failure: every free contact falls back to golden section
    }
    for (std::size_t v = 0; v < free.size(); ++v) {
      const std::size_t i = free[v];
      const Bracket& b = brackets[i];
      const double s = solution[v];
      const bool good = usable && std::isfinite(s) && s >= b.lo && s <= b.hi &&
                        terms[i].energy(s) <= terms[i].energy(b.start);
      x[i] = good ? s : goldenMinimum(terms[i], b.lo, b.hi, options.tolerance);
    }
  }

  PlanResult result;
  result.sigma.resize(n);
  result.targets.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    result.sigma[i] = wrapUnit(x[i]);
    result.targets[i] = desired.point(result.sigma[i]);
  }
  result.energy = planEnergy(contacts, desired, result.sigma, options.weight);
  return result;
}

double planEnergy(const std::vector<Vec2>& contacts, const ClosedCurve& desired,
                  const std::vector<double>& sigma, const Vec2& weight) {
  if (sigma.size() != contacts.size())
    throw std::invalid_argument("sigma: has " + std::to_string(sigma.size()) + " values for " +
                                std::to_string(contacts.size()) + " contacts");
  double pi = 0.0;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Vec2 e = contacts[i] - desired.point(sigma[i]);
    pi += weight.x() * e.x() * e.x() + weight.y() * e.y() * e.y();
  }
  return pi;
}

}  // namespace rheo
