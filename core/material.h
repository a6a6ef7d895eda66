#pragma once
// The three-element rheological material of the paper (Section 4.1, eq. 7-8): a Voigt part
// (spring k1 parallel to damper c1) in series with a damper c2, between neighbouring mass points.
namespace rheo {

struct Material {
  double nodeMass = 0.006;  // kg, mass of every mass point (paper: 0.006)
  double k1 = 460.0;        // N/m, Voigt spring (paper: 460)
  double c1 = 2452.0;       // N s/m, Voigt damper (paper: 2452)
  double c2 = 4904.0;       // N s/m, series (residual-deformation) damper (paper: 4904)

  /// Instantaneous viscous coefficient of one element, c1 c2 / (c1 + c2), N s/m.
  double viscous() const { return c1 * c2 / (c1 + c2); }
  /// Elastic coefficient acting on the Voigt stretch s = R1 - L1, c2 k1 / (c1 + c2), N/m.
  double elastic() const { return c2 * k1 / (c1 + c2); }
  /// Stress relaxation time at fixed length, (c1 + c2) / k1, s.
  double relaxationTime() const { return (c1 + c2) / k1; }
  /// Creep time of the Voigt part under constant tension, c1 / k1, s.
  double creepTime() const { return c1 / k1; }

  bool operator==(const Material&) const = default;
};

}  // namespace rheo
