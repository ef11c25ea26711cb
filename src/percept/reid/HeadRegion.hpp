#pragma once
/// Where to look for a person's face in a color image (seed Sec. 5.2.2): the face detector runs
/// in this region only, which keeps it fast and ties the face to the person.
/// - From the 2D skeleton's head joints (nose, eyes, ears) where at least two are found.
/// - Else from the person's position: a square of fixed metric size (0.2 m, the seed's) at the
///   top of the person, projected into the image. The seed projects it "to the top of each
///   bounding box"; here its top edge is `above_top_m` above the person's highest point and it
///   reaches down over the face.

#include "percept/core/Intrinsics.hpp"
#include "percept/core/Skeleton.hpp"
#include "percept/core/Track.hpp"
#include "percept/reid/FaceFinder.hpp"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace percept::reid {

struct HeadRegionConfig {
    float min_joint_score = 0.3f;  ///< head joints below this are not used
    /// Side of the square around the head joints, as a multiple of their largest spread
    /// (ear to ear is about a face width; 2.2 leaves room for a turned or tilted head).
    double spread_factor = 2.2;
    double min_side_px = 24;       ///< smaller regions are grown to this
    double metric_side_m = 0.2;    ///< the fallback square (seed Sec. 5.2.2)
    double above_top_m = 0.03;     ///< the fallback square's top above the person's top
};

/// The region around the valid head joints of `skeleton`, clipped to a width x height image;
/// nullopt with fewer than two head joints or when the region falls outside the image.
std::optional<PixelBox> HeadRegionFromJoints(const Skeleton2D& skeleton, int width, int height,
                                             const HeadRegionConfig& config = {});

/// The fallback region: `top_cam` is the person's highest point (e.g. the top of the detected
/// cluster) in the color camera's optical frame (x right, y down, z forward; metres). Nullopt
/// when the point is not in front of the camera (z < 0.1 m) or the region misses the image.
std::optional<PixelBox> HeadRegionFromTop(const Eigen::Vector3d& top_cam, const Intrinsics& intrinsics,
                                          const HeadRegionConfig& config = {});

/// A person's face found in their head region, with its descriptor.
struct PersonFace {
    std::size_t person = 0;  ///< index into the skeletons given
    PixelBox region, box;    ///< the head region searched, the face found
    FaceDescriptor descriptor{};
};
class FaceEmbedder;
/// The strongest face in each region of `image` that has one, with its descriptor (one forward
/// pass for all); `person` is the region's index.
/// `face_fraction`: as FaceFinder::Find's.
std::vector<PersonFace> FindFacesInRegions(const ColorImage& image, const std::vector<std::optional<PixelBox>>& regions,
                                           const FaceFinder& finder, FaceEmbedder& embedder,
                                           double face_fraction = kJointRegionFaceFraction);
/// The faces of people in a color image (seed Sec. 5.2.2): per skeleton (pixels of `image`), the
/// head region from its head joints, the strongest face the finder sees there, its descriptor.
/// People without head joints or without a face in the region give nothing.
std::vector<PersonFace> FindPeopleFaces(const ColorImage& image, const std::vector<Skeleton2D>& people,
                                        const FaceFinder& finder, FaceEmbedder& embedder,
                                        const HeadRegionConfig& config = {});

}  // namespace percept::reid
