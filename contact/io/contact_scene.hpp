#pragma once
// The "contact" entry of a scene file (docs/scene-format.md): contact pairs, each validated with
// errors that name the file and the JSON path ("hertz.json: contact[0].master.plane.normal: ...").

#include "analysis/scene.hpp"
#include "contact/mortar_contact.hpp"

#include <optional>
#include <vector>

namespace mortise {

/// The contact pressure against the distance r from an axis (the Hertz profile), optionally
/// beside the Hertz solution p0 sqrt(1 - (r/a)^2).
struct RadialProfile {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  std::optional<double> hertz_a, hertz_p0;
};

struct ContactScene {
  std::vector<ContactPair> pairs;
  std::vector<std::optional<RadialProfile>> profiles; ///< per pair
};

/// The contact pairs of a scene (none if it has no "contact" entry).
ContactScene read_contact(const Scene& scene);

} // namespace mortise
