#pragma once
/// People detection in one camera's organized point cloud (Munaro & Menegatti 2014, the method of
/// OpenPTrack and PCL's GroundBasedPeopleDetectionApp; seed thesis Sec. 2.3): the ground plane,
/// points between the floor and above the tallest person kept, a voxel grid, Euclidean
/// clustering of the voxels, head-based sub-clustering on a height map of each cluster (one
/// sub-cluster per local maximum, heads at least heads_min_distance_m apart), size limits, and a
/// HOG + linear SVM person classifier on the cluster's window in the color or IR image.
///
/// Works on depth alone (dark rooms): the image is only needed by the classifier. The detector
/// reuses its internal buffers from frame to frame (only the result's vectors are new) and
/// never throws on frame contents: bad frames give a status and no detections.
#include "percept/core/Intrinsics.hpp"
#include "percept/core/PointCloud.hpp"
#include "percept/core/Track.hpp"
#include "percept/detect/GroundPlane.hpp"
#include "percept/detect/PersonClassifier.hpp"
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

namespace percept::detect {

struct PeopleDetectorConfig {
    double voxel_size_m = 0.06;       ///< voxel grid (PCL default)
    double ground_margin_m = 0.12;    ///< points lower than this above the floor are ground (2 voxels, PCL)
    double max_range_m = 10.0;        ///< farther points are ignored
    double cluster_tolerance_m = 0.12;  ///< Euclidean clustering distance (2 voxels, PCL)
    /// Voxels with fewer points than this fraction of what a surface facing the camera gives,
    /// (voxel_size * f / range)^2, are dropped (flying pixels, noise); 0: keep all.
    double min_voxel_density = 0.1;
    /// Drop every voxel of a floor cell (voxel column) that reaches above max_height_m + one
    /// voxel: walls, doors, tall shelves. People next to them then form clusters of their own.
    bool remove_structure = true;
    int min_points = 30;              ///< voxels in a person (PCL: 30)
    int max_points = 5000;            ///< voxels in an initial cluster (PCL: 5000); larger ones are dropped
    double min_height_m = 1.3, max_height_m = 2.3;  ///< person height limits
    double min_width_m = 0.1, max_width_m = 2.0;    ///< horizontal extent of a person sub-cluster
    /// Least spread (standard deviation) of a sub-cluster's footprint across its main
    /// direction: flatter ones are walls, doors or panels, not people.
    double min_thickness_m = 0.02;  ///< walls measure ~0.005 m, people 0.03-0.11 m (office-4cam)
    double heads_min_distance_m = 0.3;  ///< PCL: 0.3
    /// A local maximum within 2 heads_min_distance_m of a higher head and more than this lower
    /// is a shoulder or a raised hand, not a head (a child this close to an adult is lost).
    double head_drop_m = 0.25;
    /// Head region for the reported position: voxels within this of the top.
    double head_depth_m = 0.3;
    /// Candidates scoring below this are not people (percept's classifiers are trained so that 0
    /// is the decision boundary; OpenPTrack uses -1.5 with PCL's classifier).
    double min_confidence = 0.0;
    /// More person-sized candidates than this in one frame (a cluttered warehouse): status
    /// kClutter and no detections, instead of a frame that takes too long.
    std::size_t max_candidates = 100;
    /// Fewer valid points than this fraction of the image: status kNoDepth.
    double min_valid_fraction = 0.01;
    GroundPlaneConfig ground;  ///< used when no calibrated plane is given
    /// Fill DetectResult::mask: which pixels belong to which accepted person (the depth-only
    /// skeleton's background removal, seed thesis Sec. 3.3.1). The person's points below the
    /// floor margin (the feet) are included when their voxel column belongs to the person.
    bool person_mask = false;
};

enum class DetectStatus {
    kOk,
    kNoDepth,   ///< (almost) no valid depth
    kNoFloor,   ///< no calibrated plane and none found that fits the prior
    kClutter,   ///< too many candidates (max_candidates)
};
std::string_view ToString(DetectStatus s);

/// A person-sized cluster, accepted or not.
struct Candidate {
    PersonDetection detection;  ///< camera frame
    PersonWindow window;        ///< in the image given to Detect (pixels)
    float confidence = 0;       ///< classifier score (NaN: not classified)
    bool accepted = false;
};

struct DetectResult {
    DetectStatus status = DetectStatus::kOk;
    GroundStatus ground = GroundStatus::kNoFloor;
    std::optional<Plane> plane;
    std::vector<PersonDetection> people;  ///< accepted candidates
    std::vector<Candidate> candidates;    ///< every person-sized cluster
    /// With config.person_mask: per point of the cloud (organized: per pixel), 1 + the index in
    /// `people` of the person it belongs to, 0 elsewhere; empty otherwise (and when no plane).
    LabelImage mask;
    std::size_t valid_points = 0, kept_points = 0, voxels = 0, clusters = 0;
    std::size_t rejected_size = 0, rejected_classifier = 0;
};

class PeopleDetector {
public:
    /// `intrinsics`: the depth image's (the cloud is organized on it). `classifier` may be null:
    /// every size-checked candidate is then accepted with confidence NaN. Throws percept::Error
    /// for invalid settings.
    PeopleDetector(const Intrinsics& intrinsics, PeopleDetectorConfig config = {},
                   std::shared_ptr<const PersonClassifier> classifier = nullptr);
    ~PeopleDetector();
    PeopleDetector(PeopleDetector&&) noexcept;
    PeopleDetector& operator=(PeopleDetector&&) noexcept;

    /// Detects people in `cloud` (camera frame, organized on the intrinsics). `image` (gray or
    /// RGB, registered to the depth, any resolution with the same aspect) is what the
    /// classifier looks at; without it candidates are accepted unclassified. `ground`: the
    /// calibrated floor in the camera frame, or nullopt to estimate (and track) it.
    DetectResult Detect(const PointCloud& cloud, const ByteImage* image, const std::optional<Plane>& ground);

    const PeopleDetectorConfig& config() const { return config_; }
    const PersonClassifier* classifier() const { return classifier_.get(); }

private:
    struct Impl;
    Intrinsics intrinsics_;
    PeopleDetectorConfig config_;
    std::shared_ptr<const PersonClassifier> classifier_;
    std::unique_ptr<Impl> impl_;
};

}  // namespace percept::detect
