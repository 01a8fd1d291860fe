#pragma once
/// @file
/// Where wall fingertips touched the object during a rollout: the measurement behind the
/// hybrid-wall failure analysis (docs/results.md, "Hybrid walls"). Reads a rollout's record
/// (TranslationOptions::keepRecord): the object's trajectory and every fingertip's contact.

#include <algorithm>
#include <cmath>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/walls.hpp"
#include "deltaarray/sim/fingertip_record.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/sim/object_trajectory.hpp"

namespace deltaarray {

/// Where on the object a contact acted, from its point in the object's frame.
enum class ContactSite {
  kSide,   ///< on a side face: a wall holds the object
  kTop,    ///< on the top face or its edge: the fingertip presses down, the object dives under
  kBottom  ///< on the underside: the object rides on the fingertip
};

/// Lower-case name of @p s ("side", "top", "bottom").
inline const char* toString(ContactSite s) {
  return s == ContactSite::kSide ? "side" : s == ContactSite::kTop ? "top" : "bottom";
}

/// The site of a contact at @p pointLocal (object frame, m) on @p object: top or bottom when
/// within @p tolerance (m) of the top or bottom face's plane.
inline ContactSite contactSite(const ObjectSpec& object, const Vec3& pointLocal,
                               double tolerance = 1e-4) {
  const double hz = 0.5 * object.thickness;
  if (pointLocal.z() >= hz - tolerance) return ContactSite::kTop;
  if (pointLocal.z() <= -hz + tolerance) return ContactSite::kBottom;
  return ContactSite::kSide;
}

/// What the wall fingertips did over one rollout.
struct WallContactSummary {
  int samples = 0;            ///< recorded samples read
  double maxTilt = 0.0;       ///< largest tilt, rad
  double tilt95 = 0.0;        ///< 95th percentile of the tilt over the samples, rad
  double maxWallForce = 0.0;  ///< largest normal force of one wall fingertip, N
  /// Where the largest wall force acted (side, top or bottom) and its height in the object's
  /// frame (m; +thickness/2 is the top face).
  ContactSite maxForceSite = ContactSite::kSide;
  double maxForceHeight = 0.0;
  int sideSamples = 0;    ///< samples with a wall contact on a side face
  int topSamples = 0;     ///< samples with a wall contact on the top (pressing down)
  int bottomSamples = 0;  ///< samples with a wall contact on the underside (riding)
};

/// Summarises the wall contacts of a rollout record: @p trajectory and @p fingertips (one
/// frame per sample), the walls the raised deltas of @p walls.
/// @throws invalid_argument when the record's sizes do not match each other or the walls.
inline WallContactSummary summarizeWallContacts(const WallMask& walls, const ObjectSpec& object,
                                                const ObjectTrajectory& trajectory,
                                                const FingertipRecord& fingertips) {
  constexpr const char* kWhere = "summarizeWallContacts";
  DELTAARRAY_CHECK(fingertips.size() == trajectory.size(),
                   kWhere << ": expected one fingertip frame per sample (" << trajectory.size()
                          << "), got " << fingertips.size()
                          << " (hint: TranslationOptions::keepRecord)");
  WallContactSummary out;
  std::vector<double> tilts;
  tilts.reserve(trajectory.size());
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const ObjectSample& s = trajectory[k];
    const FingertipFrame& f = fingertips[k];
    DELTAARRAY_CHECK(f.size() == walls.size(), kWhere << ": the frame at t = " << f.t << " has "
                                                      << f.size() << " fingertips, the walls "
                                                      << walls.size() << " deltas");
    const Mat3 R = s.orientation.toRotationMatrix();
    tilts.push_back(s.tilt());
    bool side = false, top = false, bottom = false;
    for (int i = 0; i < f.size(); ++i) {
      if (!walls.raised(i) || !f.touching(i)) continue;
      const Vec3 local = R.transpose() * (f.points.row(i).transpose() - s.position);
      const ContactSite site = contactSite(object, local);
      side |= site == ContactSite::kSide;
      top |= site == ContactSite::kTop;
      bottom |= site == ContactSite::kBottom;
      if (f.normalForce(i) > out.maxWallForce) {
        out.maxWallForce = f.normalForce(i);
        out.maxForceSite = site;
        out.maxForceHeight = local.z();
      }
    }
    out.sideSamples += side;
    out.topSamples += top;
    out.bottomSamples += bottom;
  }
  out.samples = static_cast<int>(trajectory.size());
  if (!tilts.empty()) {
    out.maxTilt = *std::max_element(tilts.begin(), tilts.end());
    const std::size_t at = (tilts.size() * 95) / 100;
    std::nth_element(tilts.begin(), tilts.begin() + static_cast<std::ptrdiff_t>(at), tilts.end());
    out.tilt95 = tilts[at];
  }
  return out;
}

}  // namespace deltaarray
