#pragma once
// Everything the scene draws, as plain data: the mesh topology with the current node positions and
// tensions, the contacts with their plan, the arms, the initial and desired outlines and the handles
// of the shape being edited. The scene view and the scene's PNG/SVG export both paint from this.
#include "core/arm.h"
#include "core/mesh.h"
#include "core/simulation.h"

#include <QColor>
#include <QString>
#include <map>
#include <vector>

namespace rheo::ui {

struct SceneContent {
  Mesh mesh;                               // topology and rest positions, m
  std::vector<Vec2> nodes;                 // m, current positions (same count as mesh.nodes)
  std::vector<double> tension;             // N, per element (may be empty: drawn neutral)
  std::vector<Eigen::Vector2d> armAngles;  // rad, (q1, q2) per contact (may be empty)
  std::vector<Contact> contacts;           // planned contacts
  ArmParameters arm;                       // every arm's links
  int elbowSign = +1;
  std::vector<Vec2> initialOutline;      // m, initial shape (drawn dashed)
  std::vector<Vec2> desiredOutline;      // m, desired shape (drawn dotted)
  std::vector<Vec2> controlPoints;       // m, handles of the shape being edited
  bool editingDesired = true;            // whose handles they are (colour)
  std::map<int, QColor> pickedContacts;  // contact -> colour of its force trace
  int highlightedContact = -1;           // under the mouse
  // Pick and place (paper Set 2): the tray walls, the hand's path and the fingertips.
  bool hasWorkCell = false;
  WorkCellGeometry workCell;
  std::vector<Vec2> fingers;       // m, fingertip centres
  std::vector<bool> fingerSlip;    // per fingertip: the friction cone was exceeded
  std::vector<Vec2> fingerForces;  // N, in-plane force of each fingertip on the object
  double time = 0.0;               // s
  QString caption;                 // top-left text, "name   t = 1.20 s" (fittedCaption keeps the time)
  QString error;                   // shown in red when the scenario cannot be built
};

/// The moving part of the content, from a snapshot or a replay frame.
struct SceneState {
  std::vector<Vec2> nodes;                 // m
  std::vector<double> tension;             // N per element
  std::vector<Eigen::Vector2d> armAngles;  // rad per arm
  std::vector<Vec2> fingers;               // m per fingertip (pick and place)
  std::vector<bool> fingerSlip;
  std::vector<Vec2> fingerForces;  // N per fingertip, on the object
  double time = 0.0;               // s
  QString caption;
};

/// What to draw; all on by default.
struct SceneLayers {
  bool mesh = true;
  bool targets = true;  // planned targets and assignment lines
  bool arms = true;
  bool legend = true;  // symbols, tension colour bar
  bool scaleBar = true;
};

}  // namespace rheo::ui
