#pragma once
// Plot data taken from a run's recorded samples: the curves of the paper's Figs. 9-13. Pure
// functions, no widgets, so they are tested on their own.
#include "core/recording.h"
#include "core/simulation.h"

#include <QPointF>
#include <QVector>
#include <vector>

namespace rheo::ui {

enum class ForceComponent { Magnitude, X, Y };
/// Which force of a pick-and-place fingertip (FingerSample::normal, FingerSample::tangential).
enum class FingerForce { Normal, Tangential };

/// (t s, RMS error m) from samples[from, end).
QVector<QPointF> rmsSeries(const std::vector<Sample>& samples, std::size_t from = 0);
/// (t s, |A - A_d| m^2).
QVector<QPointF> areaErrorSeries(const std::vector<Sample>& samples, std::size_t from = 0);
/// (t s, force N) of one contact; samples without that contact are skipped.
QVector<QPointF> forceSeries(const std::vector<Sample>& samples, int contact, ForceComponent component,
                             std::size_t from = 0);
/// (t s, force N) of one fingertip of a pick-and-place run; samples without that finger are skipped.
QVector<QPointF> fingerForceSeries(const std::vector<Sample>& samples, int finger, FingerForce which,
                                   std::size_t from = 0);

/// For each angle (deg), the contact whose initial polar angle is nearest to it (distance on the
/// circle). The paper's Figs. 12-13 show the contacts at 0, 50 and 90 degrees. Duplicates removed.
std::vector<int> contactsNearestAngles(const std::vector<Contact>& contacts,
                                       const std::vector<double>& anglesDeg);

/// The frame whose time is nearest to t (s); -1 when there are none. frames sorted by t.
int frameNearestTime(const std::vector<Frame>& frames, double t);

}  // namespace rheo::ui
