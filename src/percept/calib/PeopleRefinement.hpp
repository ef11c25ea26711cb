#pragma once
/// Refinement of a calibrated network from one person walking through it (OpenPTrack's second
/// step, made floor-aware): each camera's own floor (RANSAC in its depth) corrects its tilt and
/// height; then the person's positions seen by each camera are matched in time with the other
/// cameras' and the small planar correction per camera (x, y, yaw about the world's z) that makes
/// the tracks agree is estimated. A correction is applied only when it improves the agreement.

#include "percept/core/Camera.hpp"
#include "percept/core/Time.hpp"
#include "percept/detect/GroundPlane.hpp"

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace percept::calib {

/// Where one camera saw the (single) person at one instant, in that camera's frame.
struct PersonSighting {
    std::string camera_id;
    Stamp stamp_ns = 0;
    /// The person's position as this camera measures it: the top of the head (the cluster's
    /// highest point), whose near-side bias is RefinementOptions::near_side_m.
    Eigen::Vector3d point_cam = Eigen::Vector3d::Zero();
};

struct RefinementOptions {
    double max_gap_s = 0.25;          ///< other cameras' tracks are interpolated over gaps up to this
    int min_matches = 30;             ///< fewer matched instants: the camera is not corrected
    double max_shift_m = 0.3;         ///< larger planar corrections are refused (a wrong match)
    double max_yaw_deg = 8.0;
    double max_tilt_deg = 8.0;        ///< larger floor corrections are refused
    double max_height_m = 0.25;
    /// A camera's planar correction is applied when its disagreement with the others drops
    /// below this share of what it was.
    double improvement = 0.9;
    int rounds = 12;                  ///< passes over the cameras (each against the others' current poses)
    std::string reference;            ///< the camera kept fixed in the plane (default: the first)
    /// How far short of the person's vertical axis a camera's point lies along its line of
    /// sight (it sees the near side): 0.06 m for the top of the head, as measured in the
    /// simulator (office, cameras 2.6 m high; centroids: 0.08-0.13 m).
    double near_side_m = 0.06;
    /// Estimate that offset too (one value for all cameras). Off by default: with cameras in
    /// the corners, looking at the middle, it is nearly a constant shift per camera and trades
    /// off against the corrections.
    bool estimate_offset = false;
};

struct CameraRefinement {
    std::string id;
    // Floor: from the camera's own floor plane.
    bool floor_applied = false;
    double floor_tilt_deg = 0;   ///< the angle between the calibrated and the measured floor
    double floor_height_mm = 0;  ///< the camera's height: measured minus calibrated
    // Plane: from the person's track.
    bool applied = false;
    std::string why_not;         ///< when not applied
    int matches = 0;
    double dx_mm = 0, dy_mm = 0, dyaw_deg = 0;  ///< the correction, in the world
    double before_mm = 0, after_mm = 0;         ///< RMS horizontal disagreement with the others
};

struct RefinementResult {
    std::vector<CameraRefinement> cameras;  ///< in the network's order (fixed cameras)
    NetworkInfo network;                     ///< with the applied corrections
    double before_mm = 0, after_mm = 0;      ///< over all matches
    double offset_m = 0;                     ///< the near-side offset used (or estimated)
};

/// Refines the fixed cameras of `network`. `floors`: each camera's floor plane in its own frame
/// (normal up, as detect::GroundPlaneEstimator gives it); cameras without one keep their tilt
/// and height. Throws percept::Error when fewer than two cameras saw the person.
RefinementResult RefineFromPeople(const NetworkInfo& network, const std::vector<PersonSighting>& sightings,
                                  const std::map<std::string, detect::Plane>& floors,
                                  const RefinementOptions& options = {});

}  // namespace percept::calib
