#pragma once
// Result files of the contact stage, written after every converged step next to the analysis'
// own (analysis/io/results.hpp):
//   PAIR_NNNN.vtu  the slave surface in the current configuration (Bezier quadrilaterals for a
//                  NURBS slave, Lagrange quadrilaterals otherwise) with the contact pressure
//                  -lambda_A, the weighted gap g_NA and the active flag at its control points;
//   PAIR.pvd       their time series;
//   contact.csv    total contact force, active control points and projection counts per pair
//                  and step;
//   PAIR_profile.csv  (pairs with a "profile") pressure against the distance from an axis, with
//                  the Hertz solution beside it;
// and a "contact" section of summary.json.

#include "analysis/io/results.hpp"
#include "contact/io/contact_scene.hpp"

#include <string>
#include <vector>

namespace mortise {

/// The pressure profile of a pair: samples of p = -sum_A R_A lambda_eff_A on the slave surface.
struct ProfileSummary {
  double peak_pressure = 0.0;
  double contact_radius = 0.0; ///< where p falls below 1% of the peak, beyond the peak
  double min_pressure = 0.0;
  /// Against the Hertz solution (if given): relative errors, and the L2 error of p over the slave
  /// surface relative to the L2 norm of the exact p.
  double peak_error = 0.0, radius_error = 0.0, l2_error = 0.0;
  std::vector<std::pair<double, double>> samples; ///< (r, p), sorted by r
};

/// The pressure of the state against the reference radius about the profile's axis (the Hertz
/// solution is a small-strain theory), sampled 11 x 11 per slave facet.
ProfileSummary pressure_profile(const Scene& scene, const ContactPair& pair,
                                const ContactState& state, const RadialProfile& profile);

/// The smallest and largest contact pressure p = -sum_A R_A lambda_eff_A at the slave Gauss
/// points. With NURBS (R_A >= 0) p >= 0 by construction; Lagrange functions have negative lobes,
/// so p < 0 where an active node borders inactive ones (the paper's Fig. 4).
struct PressureRange {
  double min = 0.0, max = 0.0;
};
PressureRange pressure_range(const SlaveSurface& slave, const ContactState& state);

class ContactResultWriter {
public:
  /// `contact`: its profiles are read (its pairs may have been moved into the MortarContact).
  ContactResultWriter(const Scene& scene, const ContactScene& contact, std::string directory);

  /// Writes the files of a converged step and, when history_rewrite_due, contact.csv and the
  /// "contact" section of `writer`'s summary (call before writer.write_step).
  void write_step(const StepRecord& record, const StaticSolver& solver,
                  const MortarContact& contact, bool vtu, ResultWriter& writer);

  /// Writes contact.csv and the summary's "contact" section of the steps so far (call before
  /// writer.finish).
  void finish(const MortarContact& contact, ResultWriter& writer);

  /// The profile of pair k at the last step written (none without a "profile" entry).
  const std::optional<ProfileSummary>& profile(int k) const { return profiles_[k]; }

private:
  void write_history(const std::vector<ContactPair>& pairs);
  /// PAIR_profile.csv and PAIR_profile.svg of pair k (which has a profile) at its state.
  void write_profile(std::size_t k, const ContactPair& pair, const ContactState& state,
                     ResultWriter& writer);
  /// The pairs' slave surfaces at this step (PAIR_NNNN.vtu) and their series (PAIR.pvd).
  void write_vtu(const StepRecord& record, const StaticSolver& solver, const MortarContact& contact,
                 ResultWriter& writer);
  /// The summary's "contact" section: per pair its settings, its rows and its profile.
  std::string summary_section(const std::vector<ContactPair>& pairs) const;

  const Scene& scene_;
  const ContactScene& contact_;
  std::string directory_;
  struct Row {
    int step;
    double time;
    ContactState state;
    PressureRange pressure;
  };
  std::vector<std::vector<Row>> rows_;                               ///< per pair
  std::vector<std::pair<double, std::vector<std::string>>> written_; ///< time, file per pair
  std::vector<std::optional<ProfileSummary>> profiles_;
};

} // namespace mortise
