#pragma once
// Named tolerances of the test suite (docs/style.md rule 8). Change one only with a reason.
namespace mortise::test {
constexpr double round_off = 1e-12;          ///< geometry unchanged by exact operations
constexpr double tight_round_off = 1e-14;    ///< single evaluations of exact geometry
constexpr double extraction = 1e-13;         ///< Bezier extraction against the B-spline basis
constexpr double finite_difference = 1e-6;   ///< relative, central differences of derivatives
constexpr double quadrature_measure = 1e-10; ///< volumes and areas against closed forms
constexpr double vtk_evaluation = 1e-10;     ///< VTK's Bezier cell against mortise
} // namespace mortise::test
