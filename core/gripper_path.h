#pragma once
// The gripper's schedule: where the hand centre is, and how much of the grip and of the weight the
// fingers carry, at each time (GripperSpec's phases approach, close, squeeze, lift, carry, lower, open).
// Every ramp uses the smooth profile s(u) = u - sin(2 pi u) / (2 pi), whose velocity and acceleration
// vanish at both ends, so the hand starts and stops without a jerk in the contact forces.
#include "core/scenario.h"

#include <vector>

namespace rheo {

enum class GripPhase { Approach, Close, Squeeze, Lift, Carry, Lower, Open, Rest };

/// s(u) for u clamped to [0, 1].
double smoothRamp(double u);

class GripperSchedule {
public:
  explicit GripperSchedule(const GripperSpec& g);

  GripPhase phase(double t) const;
  /// Start time of a phase, s (Rest: the end of open).
  double start(GripPhase p) const;
  /// m, the hand centre: at pick until the carry, then along pick -> waypoints -> place by arc length.
  Vec2 handCentre(double t) const;
  /// Share of the commanded grip force, 0..1: ramps up in squeeze, down in the first half of open.
  double gripShare(double t) const;
  /// Share of the object's weight carried by the fingertips, 0..1: ramps up in lift, down in lower.
  double weightShare(double t) const;
  /// The fingers move in until they touch (from close on) and are pressed on (until the grip is released).
  bool fingersClosing(double t) const;
  /// The grip is released and the fingers move back out to the open radius (second half of open, and rest).
  bool fingersOpening(double t) const;
  /// The tray walls matter unless the hand is lifted above them (the carry).
  bool wallsActive(double t) const { return phase(t) != GripPhase::Carry; }
  /// The path as a polyline, m.
  const std::vector<Vec2>& path() const { return path_; }

private:
  std::vector<double> starts_;  // s, start of each phase Approach..Rest
  std::vector<Vec2> path_;
  std::vector<double> arc_;  // m, arc length at each path vertex
};

}  // namespace rheo
