#include "percept/reid/HeadRegion.hpp"

#include "percept/reid/FaceEmbedder.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace percept::reid {
namespace {

// The box [x0, x1) x [y0, y1) clipped to the image; nullopt when nothing is left.
std::optional<PixelBox> Clip(double x0, double y0, double x1, double y1, int width, int height) {
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return std::nullopt;
    const int ix0 = static_cast<int>(std::floor(std::clamp(x0, 0.0, double(width))));
    const int iy0 = static_cast<int>(std::floor(std::clamp(y0, 0.0, double(height))));
    const int ix1 = static_cast<int>(std::ceil(std::clamp(x1, 0.0, double(width))));
    const int iy1 = static_cast<int>(std::ceil(std::clamp(y1, 0.0, double(height))));
    if (ix1 - ix0 < 2 || iy1 - iy0 < 2) return std::nullopt;
    return PixelBox{ix0, iy0, ix1 - ix0, iy1 - iy0};
}

}  // namespace

std::optional<PixelBox> HeadRegionFromJoints(const Skeleton2D& skeleton, int width, int height,
                                             const HeadRegionConfig& config) {
    std::vector<Eigen::Vector2d> head;
    for (const Joint j : {Joint::kNose, Joint::kLeftEye, Joint::kRightEye, Joint::kLeftEar, Joint::kRightEar}) {
        const auto& p = skeleton[j];
        if (p.valid && p.score >= config.min_joint_score && p.pixel.allFinite()) head.push_back(p.pixel);
    }
    if (head.size() < 2) return std::nullopt;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double spread = 0;
    for (const auto& a : head) {
        centre += a / double(head.size());
        for (const auto& b : head) spread = std::max(spread, (a - b).norm());
    }
    const double side = std::max(config.spread_factor * spread, config.min_side_px);
    // The eyes and ears sit a little above the face's centre: shift the square up by a tenth.
    const double cx = centre.x(), cy = centre.y() - 0.1 * side;
    return Clip(cx - side / 2, cy - side / 2, cx + side / 2, cy + side / 2, width, height);
}

std::optional<PixelBox> HeadRegionFromTop(const Eigen::Vector3d& top_cam, const Intrinsics& intrinsics,
                                          const HeadRegionConfig& config) {
    if (!top_cam.allFinite() || top_cam.z() < 0.1 || intrinsics.empty()) return std::nullopt;
    const double h = config.metric_side_m / 2;
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const double dx : {-h, h})
        for (const double dy : {-config.above_top_m, config.metric_side_m - config.above_top_m}) {
            const Eigen::Vector2d p = intrinsics.Project(top_cam + Eigen::Vector3d(dx, dy, 0));
            x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
        }
    return Clip(x0, y0, x1, y1, intrinsics.width(), intrinsics.height());
}

std::vector<PersonFace> FindFacesInRegions(const ColorImage& image, const std::vector<std::optional<PixelBox>>& regions,
                                           const FaceFinder& finder, FaceEmbedder& embedder, double face_fraction) {
    std::vector<PersonFace> out;
    std::vector<const ColorImage*> chips;
    std::vector<FoundFace> found;
    found.reserve(regions.size());  // chips point into it
    for (std::size_t i = 0; i < regions.size(); ++i) {
        if (!regions[i]) continue;
        auto faces = finder.Find(image, regions[i], face_fraction);
        if (faces.empty()) continue;
        out.push_back({i, *regions[i], faces.front().box, {}});
        found.push_back(std::move(faces.front()));
        chips.push_back(&found.back().chip);
    }
    const auto d = embedder.Embed(chips);  // one forward pass for every face of the image
    for (std::size_t k = 0; k < out.size(); ++k) out[k].descriptor = d[k];
    return out;
}

std::vector<PersonFace> FindPeopleFaces(const ColorImage& image, const std::vector<Skeleton2D>& people,
                                        const FaceFinder& finder, FaceEmbedder& embedder, const HeadRegionConfig& config) {
    std::vector<std::optional<PixelBox>> regions;
    for (const auto& p : people) regions.push_back(HeadRegionFromJoints(p, image.width(), image.height(), config));
    return FindFacesInRegions(image, regions, finder, embedder);
}

}  // namespace percept::reid
