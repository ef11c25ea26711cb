#pragma once
/// What nodes send to the master, and what the master outputs.

#include "percept/core/Skeleton.hpp"
#include "percept/core/Time.hpp"
#include "percept/core/Transform.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace percept {

/// A person found by one camera's people detector, in that camera's frame.
struct PersonDetection {
    Eigen::Vector3d centroid_cam = Eigen::Vector3d::Zero();  ///< cluster centroid (m)
    Eigen::Vector3d top_cam = Eigen::Vector3d::Zero();       ///< highest point (head top)
    double height_m = 0.0;                                   ///< above the ground plane
    float confidence = 0.0f;
};

/// A 128-D face descriptor (reid::FaceEmbedder; Euclidean metric).
using FaceDescriptor = std::array<float, 128>;

/// A face one camera saw, with where the head was, for the master's re-identification.
struct FaceObservation {
    /// The face's centre in the camera frame (m); with `ray`, the unit direction towards it from
    /// the camera centre (a camera without depth: the face is somewhere on that ray).
    Eigen::Vector3d head_cam = Eigen::Vector3d::Zero();
    FaceDescriptor descriptor{};
    bool ray = false;
};

/// Everything one camera node produced for one frame.
struct NodeOutput {
    std::string camera_id;
    Stamp stamp_ns = 0;
    std::int64_t frame_index = 0;
    Isometry3d T_world_cam = Isometry3d::Identity();  ///< camera pose at stamp_ns
    std::vector<PersonDetection> detections;
    std::vector<Skeleton3D> skeletons;  ///< in the camera frame
    /// From cameras without depth: 2D skeletons (pixels) that the master triangulates with
    /// other views.
    std::vector<Skeleton2D> skeletons_2d;
    /// Faces seen in this frame (re-identification; empty when the node finds none).
    std::vector<FaceObservation> faces;
    /// skeleton.fuse: each detected person's points (camera frame, the person mask's valid
    /// pixels), for the master's multi-view skeleton at the depth level (docs/skeleton-depth.md);
    /// the master moves them out when it fuses them.
    std::vector<std::vector<Eigen::Vector3f>> person_clouds;
};

/// A person tracked by the master, in the world frame.
struct Track {
    std::int64_t id = -1;         ///< unique for the master's lifetime
    std::int64_t stable_id = -1;  ///< identity from re-identification, -1 when unknown
    std::string name;             ///< the gallery name of stable_id, if any
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< on the floor under the person (m)
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< m/s
    std::optional<Skeleton3D> skeleton;                  ///< world frame
    double height_m = 0;  ///< the person's height (people tracker; 0 when unknown)
    bool fallen = false;
    Stamp first_seen_ns = 0;
    Stamp last_seen_ns = 0;
    float confidence = 0.0f;

    double AgeSeconds(Stamp now_ns) const { return ToSeconds(now_ns - first_seen_ns); }
};

}  // namespace percept
