#include "core/gripper_path.h"

#include <algorithm>
#include <cmath>

namespace rheo {

double smoothRamp(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u - std::sin(2.0 * M_PI * u) / (2.0 * M_PI);
}

GripperSchedule::GripperSchedule(const GripperSpec& g) {
  double t = 0.0;
  for (double d :
       {g.approachTime, g.closeTime, g.squeezeTime, g.liftTime, g.carryTime, g.lowerTime, g.openTime}) {
    starts_.push_back(t);
    t += d;
  }
  starts_.push_back(t);  // Rest
  path_.push_back(g.pickPosition);
  for (const Vec2& w : g.waypoints) path_.push_back(w);
  path_.push_back(g.placePosition);
  arc_.push_back(0.0);
  for (size_t k = 1; k < path_.size(); ++k) arc_.push_back(arc_.back() + (path_[k] - path_[k - 1]).norm());
}

GripPhase GripperSchedule::phase(double t) const {
  for (int p = static_cast<int>(GripPhase::Rest); p > 0; --p)
    if (t >= starts_[p]) return static_cast<GripPhase>(p);
  return GripPhase::Approach;
}

double GripperSchedule::start(GripPhase p) const { return starts_[static_cast<int>(p)]; }

namespace {
// A phase can be shorter than the rounding of its start time (t1 == t0): then it is a jump.
double progress(double t, double t0, double t1) {
  return t1 > t0 ? smoothRamp((t - t0) / (t1 - t0)) : (t >= t1 ? 1.0 : 0.0);
}
}  // namespace

Vec2 GripperSchedule::handCentre(double t) const {
  const double s = progress(t, start(GripPhase::Carry), start(GripPhase::Lower)) * arc_.back();
  for (size_t k = 1; k < path_.size(); ++k)
    if (s <= arc_[k] || k + 1 == path_.size()) {
      const double len = arc_[k] - arc_[k - 1];
      const double u = len > 0.0 ? std::clamp((s - arc_[k - 1]) / len, 0.0, 1.0) : 1.0;
      return path_[k - 1] + u * (path_[k] - path_[k - 1]);
    }
  return path_.back();
}

double GripperSchedule::gripShare(double t) const {
  const double openMid = 0.5 * (start(GripPhase::Open) + start(GripPhase::Rest));
  if (t < start(GripPhase::Lift)) return progress(t, start(GripPhase::Squeeze), start(GripPhase::Lift));
  return 1.0 - progress(t, start(GripPhase::Open), openMid);
}

double GripperSchedule::weightShare(double t) const {
  if (t < start(GripPhase::Carry)) return progress(t, start(GripPhase::Lift), start(GripPhase::Carry));
  return 1.0 - progress(t, start(GripPhase::Lower), start(GripPhase::Open));
}

bool GripperSchedule::fingersClosing(double t) const {
  return t >= start(GripPhase::Close) && t < 0.5 * (start(GripPhase::Open) + start(GripPhase::Rest));
}

bool GripperSchedule::fingersOpening(double t) const {
  return t >= 0.5 * (start(GripPhase::Open) + start(GripPhase::Rest));
}

}  // namespace rheo
