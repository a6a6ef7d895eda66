#include "ui/run_series.h"

#include <algorithm>
#include <cmath>

namespace rheo::ui {

QVector<QPointF> rmsSeries(const std::vector<Sample>& samples, std::size_t from) {
  QVector<QPointF> out;
  out.reserve(static_cast<qsizetype>(samples.size() - std::min(from, samples.size())));
  for (std::size_t i = from; i < samples.size(); ++i) out.push_back({samples[i].t, samples[i].rmsError});
  return out;
}

QVector<QPointF> areaErrorSeries(const std::vector<Sample>& samples, std::size_t from) {
  QVector<QPointF> out;
  out.reserve(static_cast<qsizetype>(samples.size() - std::min(from, samples.size())));
  for (std::size_t i = from; i < samples.size(); ++i) out.push_back({samples[i].t, samples[i].areaError});
  return out;
}

QVector<QPointF> forceSeries(const std::vector<Sample>& samples, int contact, ForceComponent component,
                             std::size_t from) {
  QVector<QPointF> out;
  if (contact < 0) return out;
  out.reserve(static_cast<qsizetype>(samples.size() - std::min(from, samples.size())));
  for (std::size_t i = from; i < samples.size(); ++i) {
    const auto& forces = samples[i].contactForce;
    if (static_cast<std::size_t>(contact) >= forces.size()) continue;
    const Eigen::Vector2d& f = forces[static_cast<std::size_t>(contact)];
    const double value = component == ForceComponent::X   ? f.x()
                         : component == ForceComponent::Y ? f.y()
                                                          : f.norm();
    out.push_back({samples[i].t, value});
  }
  return out;
}

QVector<QPointF> fingerForceSeries(const std::vector<Sample>& samples, int finger, FingerForce which,
                                   std::size_t from) {
  QVector<QPointF> out;
  if (finger < 0) return out;
  out.reserve(static_cast<qsizetype>(samples.size() - std::min(from, samples.size())));
  for (std::size_t i = from; i < samples.size(); ++i) {
    const auto& fingers = samples[i].fingers;
    if (static_cast<std::size_t>(finger) >= fingers.size()) continue;
    const FingerSample& g = fingers[static_cast<std::size_t>(finger)];
    out.push_back({samples[i].t, which == FingerForce::Normal ? g.normal : g.tangential});
  }
  return out;
}

std::vector<int> contactsNearestAngles(const std::vector<Contact>& contacts,
                                       const std::vector<double>& anglesDeg) {
  std::vector<int> picked;
  for (double wanted : anglesDeg) {
    int best = -1;
    double bestDistance = 1e300;
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      double d = std::fmod(std::abs(contacts[i].angleDeg - wanted), 360.0);
      d = std::min(d, 360.0 - d);
      if (d < bestDistance - 1e-9) {
        bestDistance = d;
        best = static_cast<int>(i);
      }
    }
    if (best >= 0 && std::find(picked.begin(), picked.end(), best) == picked.end()) picked.push_back(best);
  }
  return picked;
}

int frameNearestTime(const std::vector<Frame>& frames, double t) {
  if (frames.empty()) return -1;
  auto it =
      std::lower_bound(frames.begin(), frames.end(), t, [](const Frame& f, double x) { return f.t < x; });
  if (it == frames.end()) return static_cast<int>(frames.size()) - 1;
  if (it != frames.begin() && std::abs((it - 1)->t - t) <= std::abs(it->t - t)) --it;
  return static_cast<int>(it - frames.begin());
}

}  // namespace rheo::ui
