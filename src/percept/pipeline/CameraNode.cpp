#include "percept/pipeline/CameraNode.hpp"

#include "percept/core/Error.hpp"
#include "percept/detect/FrameDetector.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/core/Log.hpp"
#include "percept/reid/FaceEmbedder.hpp"
#include "percept/reid/FaceFinder.hpp"
#include "percept/reid/HeadRegion.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <limits>
#include <mutex>

namespace percept::pipeline {

struct CameraNode::Impl {
    std::unique_ptr<pose::OracleEstimator> oracle;
    std::unique_ptr<pose::PoseEstimator2D> cnn;  // posenet or movenet
    DepthImageF metres;  // reused when the depth unit is not millimetres
    std::optional<detect::FrameDetector> detector;  // people detection (cameras with depth)
    std::optional<reid::SimulatedFaces> faces;      // oracle: simulated faces from the truth
    Rng face_rng{0};
    // CNN estimators: real faces in the head regions, loaded on first use.
    std::optional<reid::FaceFinder> face_finder;
    std::optional<reid::FaceEmbedder> face_embedder;
    bool faces_unavailable = false;  // the face models failed to load: no faces, the run goes on
    Stamp last_faces_ns = 0;
    bool looked_for_faces = false;
    std::optional<fusion::DepthSkeletonEstimator> depth_skeleton;  // skeleton.source depth or both
    // The people of the previous frame (their legs' world x, y, smoothed velocity and last
    // facing): the depth skeletons' facing hints, as a track would give them.
    std::vector<fusion::FacingMemory> seen;
};

namespace {
// Whether a node should look for real faces in this frame (rate limit).
bool FaceFrameDue(Stamp now, Stamp last, bool looked, double rate_hz) {
    return rate_hz > 0 && (!looked || ToSeconds(now - last) >= 1.0 / rate_hz);
}
}  // namespace

std::shared_ptr<const fusion::BodyPartForest> SharedBodyPartForest(const std::filesystem::path& file) {
    static std::mutex mutex;
    static std::map<std::filesystem::path, std::weak_ptr<const fusion::BodyPartForest>> cache;
    std::lock_guard lock(mutex);
    if (auto f = cache[file].lock()) return f;
    auto f = std::make_shared<const fusion::BodyPartForest>(fusion::BodyPartForest::Load(file));
    cache[file] = f;
    return f;
}

bool RegisteredToDepth(const Intrinsics& color, const Intrinsics& depth, const Isometry3d& T_cam_color) {
    if (!T_cam_color.isApprox(Isometry3d::Identity(), 1e-9)) return false;
    const double sx = double(color.width()) / depth.width(), sy = double(color.height()) / depth.height();
    if (std::abs(sx - sy) > 1e-3 * sx) return false;  // another aspect ratio
    // The depth intrinsics scaled to the color size (pixel-centre convention: c + 0.5 scales).
    const double tol_f = 2e-3, tol_c_px = 1.0;
    return std::abs(color.fx() - sx * depth.fx()) <= tol_f * color.fx() &&
           std::abs(color.fy() - sy * depth.fy()) <= tol_f * color.fy() &&
           std::abs(color.cx() + 0.5 - sx * (depth.cx() + 0.5)) <= tol_c_px &&
           std::abs(color.cy() + 0.5 - sy * (depth.cy() + 0.5)) <= tol_c_px &&
           color.distortion() == depth.distortion();
}

CameraNode::CameraNode(const CameraInfo& camera, const PipelineConfig& config, std::size_t camera_index)
    : camera_(camera), config_(config), impl_(std::make_unique<Impl>()) {
    camera_.Validate();
    if (camera_.has_depth && camera_.has_color && camera_.color && camera_.depth &&
        !RegisteredToDepth(*camera_.color, *camera_.depth, camera_.T_cam_color))
        PERCEPT_THROW("camera '{}': the color image is not registered to the depth image (another pose, aspect "
                      "ratio, focal length or principal point than the depth intrinsics scaled to its size); "
                      "percept's node lifts 2D joints from registered color",
                      camera_.id);
    const bool depth_skeleton = config_.skeleton_source != "rgb" && camera_.has_depth && camera_.depth;
    if (config_.skeleton_source == "depth" ||
        (config_.skeleton_source == "both" && depth_skeleton && !camera_.has_color && config_.estimator != "oracle")) {
        // Skeletons from depth alone: no 2D estimator (a camera without color, in "both").
    } else if (config_.estimator == "oracle") {
        pose::OracleConfig oc = config_.oracle;
        oc.seed = config_.oracle.seed * 1000003u + camera_index;  // independent errors per camera
        impl_->oracle = std::make_unique<pose::OracleEstimator>(oc);
        if (config_.faces.enabled && config_.faces.simulate) {
            impl_->faces.emplace(config_.faces.simulated);
            impl_->face_rng = Rng(SubSeed(config_.faces.simulated.seed, 0xface5, camera_index));
        }
    } else if (config_.estimator == "posenet" || config_.estimator == "movenet") {
        if (!camera_.has_color)
            PERCEPT_THROW("camera '{}' has no color stream: the {} estimator needs color images", camera_.id,
                          config_.estimator);
        if (config_.estimator == "posenet")
            impl_->cnn = std::make_unique<pose::PoseNetEstimator>(config_.posenet);
        else
            impl_->cnn = std::make_unique<pose::MoveNetEstimator>(config_.movenet);
    } else {
        PERCEPT_THROW("unknown pose estimator '{}' (oracle, posenet or movenet)", config_.estimator);
    }
    if (depth_skeleton) {
        config_.detector.person_mask = true;
        impl_->depth_skeleton.emplace(SharedBodyPartForest(nn::FindModelFile(config_.body_part_forest)), config_.depth_skeleton);
    }
    if ((config_.people_detection || depth_skeleton) && camera_.has_depth && camera_.depth)
        impl_->detector.emplace(MakeFrameDetector(camera_, config_));
}

detect::FrameDetector MakeFrameDetector(const CameraInfo& camera, const PipelineConfig& config) {
    PERCEPT_ENSURE(camera.depth.has_value(), "camera '{}' has no depth intrinsics: no people detector", camera.id);
    const detect::ImageKind kind = camera.has_color ? detect::ImageKind::kColor
                                   : camera.has_ir  ? detect::ImageKind::kIr
                                                    : detect::ImageKind::kNone;
    std::shared_ptr<const detect::PersonClassifier> classifier;
    const std::string& file = kind == detect::ImageKind::kColor ? config.person_classifier_color
                              : kind == detect::ImageKind::kIr  ? config.person_classifier_ir
                                                                : std::string();
    if (!file.empty()) classifier = detect::HogSvmClassifier::Load(nn::FindModelFile(file));
    return detect::FrameDetector(*camera.depth, camera.depth_unit_m, config.detector, std::move(classifier), kind);
}

CameraNode::~CameraNode() = default;
CameraNode::CameraNode(CameraNode&&) noexcept = default;

void CameraNode::FindRealFaces(const Frame& frame, const std::vector<Skeleton2D>& people_color,
                               const std::vector<int>& lifted, NodeOutput& out) {
    auto& im = *impl_;
    if (im.faces_unavailable) return;
    const auto t0 = std::chrono::steady_clock::now();
    im.last_faces_ns = frame.stamp_ns;
    im.looked_for_faces = true;
    try {
        if (!im.face_finder) {
            reid::FaceFinderConfig fc;
            fc.detector = config_.faces.detector;
            im.face_finder.emplace(fc);
        }
        if (!im.face_embedder) im.face_embedder.emplace();
    } catch (const Error& e) {
        im.faces_unavailable = true;
        log::Warn("camera '{}': no face re-identification: {}", camera_.id, e.what());
        return;
    }
    const auto joint_faces = reid::FindPeopleFaces(frame.color, people_color, *im.face_finder, *im.face_embedder);
    for (const auto& f : joint_faces) {
        if (!camera_.has_depth) {
            // No depth: the ray through the face's centre (color pixels -> the intrinsics' size).
            const Intrinsics& k = *camera_.color;
            const Eigen::Vector2d px((f.box.x + 0.5 * f.box.width) * k.width() / frame.color.width(),
                                     (f.box.y + 0.5 * f.box.height) * k.height() / frame.color.height());
            const Eigen::Vector3d dir = k.Unproject(px, 1.0).normalized();
            if (!dir.allFinite()) continue;
            out.faces.push_back({dir, f.descriptor, true});
            ++stats_.faces;
            continue;
        }
        const int s = lifted[f.person];
        if (s < 0 || !out.skeletons[static_cast<std::size_t>(s)][Joint::kNose].valid) continue;  // no 3D head
        out.faces.push_back({out.skeletons[static_cast<std::size_t>(s)][Joint::kNose].position, f.descriptor});
        ++stats_.faces;
    }
    if (camera_.has_depth && camera_.color && !out.detections.empty()) FindFacesAboveTops(frame, out);
    stats_.face_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void CameraNode::FindFacesAboveTops(const Frame& frame, NodeOutput& out) {
    auto& im = *impl_;
    constexpr double kCoveredM = 0.4;  // a skeleton's head this near the top: that person's face was searched
    const Intrinsics k = camera_.color->Resized(frame.color.width(), frame.color.height());
    std::vector<std::optional<reid::PixelBox>> regions;
    for (const PersonDetection& d : out.detections) {
        bool covered = false;
        for (const Skeleton3D& s : out.skeletons)
            for (const Joint j : {Joint::kNose, Joint::kLeftEye, Joint::kRightEye, Joint::kLeftEar, Joint::kRightEar})
                covered = covered || (s[j].valid && (s[j].position - d.top_cam).norm() < kCoveredM);
        regions.push_back(covered ? std::nullopt : reid::HeadRegionFromTop(d.top_cam, k));
    }
    const Eigen::Vector3d down_cam = frame.T_world_cam.linear().transpose() * Eigen::Vector3d(0, 0, -0.1);
    for (const auto& f : reid::FindFacesInRegions(frame.color, regions, *im.face_finder, *im.face_embedder,
                                                  reid::kTopRegionFaceFraction)) {
        out.faces.push_back({out.detections[f.person].top_cam + down_cam, f.descriptor});
        ++stats_.faces;
        ++stats_.faces_from_top;
    }
}

std::vector<int> CameraNode::Lift(const Frame& frame, const std::vector<Skeleton2D>& people, const Intrinsics& image_k,
                                  NodeOutput& out) {
    const bool millimetres = std::abs(camera_.depth_unit_m - 0.001) < 1e-12;
    if (!millimetres && !people.empty()) {  // once per frame, not per person
        auto& m = impl_->metres;
        m.Resize(frame.depth.width(), frame.depth.height());
        for (std::size_t i = 0; i < frame.depth.size(); ++i)
            m.data()[i] = static_cast<float>(frame.depth.data()[i] * camera_.depth_unit_m);
    }
    std::vector<int> lifted(people.size(), -1);  // person -> index in out.skeletons
    for (std::size_t i = 0; i < people.size(); ++i) {
        const auto& p = people[i];
        const Skeleton3D s = millimetres ? pose::LiftSkeleton(p, frame.depth.View(), image_k, config_.lift)
                                         : pose::LiftSkeleton(p, impl_->metres.View(), image_k, config_.lift);
        if (s.CountValid() < config_.min_joints) {
            ++stats_.dropped_few_joints;
            continue;
        }
        lifted[i] = static_cast<int>(out.skeletons.size());
        out.skeletons.push_back(s);
    }
    return lifted;
}

void CameraNode::Detect(const Frame& frame, NodeOutput& out) {
    const auto t1 = std::chrono::steady_clock::now();
    const auto r = impl_->detector->Detect(frame, detect::Plane::FromCalibration(frame.T_world_cam));
    switch (r.status) {
        case detect::DetectStatus::kOk: break;
        case detect::DetectStatus::kNoDepth: ++stats_.detect_no_depth; break;
        case detect::DetectStatus::kNoFloor: ++stats_.detect_no_floor; break;
        case detect::DetectStatus::kClutter:
            ++stats_.detect_clutter;
            log::WarnLimited("node-clutter", 10.0, "camera '{}': {} person-sized clusters in frame {}: too "
                             "cluttered, no people reported", camera_.id, r.candidates.size(), frame.index);
            break;
    }
    if (config_.people_detection) {
        out.detections = r.people;
        stats_.people_detected += r.people.size();
    }
    stats_.detect_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    if (impl_->depth_skeleton) DepthSkeletons(frame, r, out);
}

void CameraNode::DepthSkeletons(const Frame& frame, const detect::DetectResult& r, NodeOutput& out) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t rgb = out.skeletons.size();
    auto& im = *impl_;
    const double t_s = ToSeconds(frame.stamp_ns);
    std::vector<fusion::FacingMemory> now;
    auto points = fusion::MaskedPoints(impl_->detector->cloud(), r.mask, r.people.size());
    for (std::size_t p = 0; p < r.people.size(); ++p) {
        // This person in the previous frame (the nearest within 0.3 m): velocity and facing hints.
        // The whole body's centroid, not the legs' (the fused path's choice): one camera's view
        // of the legs is often cut by furniture or the image's edge. Measured with
        // config/skeleton-depth.yaml, 30 s, MPJPE: dark-2cam 96.9 vs 99.2 mm, office-4cam 124.8
        // vs 127.2 mm, solo-2kinect1 129.4 vs 132.0 mm.
        const auto centre = fusion::MotionCentre(points[p], frame.T_world_cam, std::numeric_limits<double>::infinity());
        const Eigen::Vector2d xy = centre ? *centre : Eigen::Vector2d((frame.T_world_cam * r.people[p].centroid_cam).head<2>());
        fusion::FacingMemory cur;
        double best = 0.3;
        for (const auto& q : im.seen)
            if (q.started && (q.xy - xy).norm() < best) best = (q.xy - xy).norm(), cur = q;
        const fusion::FacingHints hints = fusion::AdvanceFacing(cur, xy, t_s);
        if (config_.skeleton_source == "both") {  // an RGB skeleton near this person: it stands
            bool covered = false;
            for (std::size_t s = 0; s < rgb && !covered; ++s) {
                const auto m = out.skeletons[s].MeanPosition();  // camera frame
                covered = m && ((frame.T_world_cam * *m).head<2>() - xy).norm() < 0.5;
            }
            if (covered) {
                ++stats_.depth_skeleton_covered;
                now.push_back(cur);
                continue;
            }
        }
        if (config_.depth_fuse) {  // the master also fuses this person's points with the other cameras'
            out.person_clouds.push_back(points[p]);
            ++stats_.depth_person_clouds;
        }
        fusion::PersonView v{camera_.id, frame.T_world_cam, *camera_.depth, std::move(points[p])};
        const auto res = impl_->depth_skeleton->EstimateSingle(v, hints);
        fusion::RememberFacing(cur, res.frontal);
        now.push_back(cur);
        if (!res.ok()) {
            ++stats_.depth_skeleton_failed;
            continue;
        }
        Skeleton3D cam = res.skeleton.Transformed(frame.T_world_cam.inverse());
        if (cam.CountValid() < config_.min_joints) {
            ++stats_.depth_skeleton_failed;
            continue;
        }
        out.skeletons.push_back(std::move(cam));
        ++stats_.depth_skeletons;
    }
    im.seen = std::move(now);
    stats_.depth_skeleton_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

NodeOutput CameraNode::Process(const Frame& frame, const CameraTruthFrame* truth) {
    const auto t0 = std::chrono::steady_clock::now();
    ++stats_.frames;
    NodeOutput out;
    out.camera_id = camera_.id;
    out.stamp_ns = frame.stamp_ns;
    out.frame_index = frame.index;
    out.T_world_cam = frame.T_world_cam;

    // 2D people, in the pixels of the image lifting uses (depth when there is depth).
    std::vector<Skeleton2D> people;
    std::vector<Skeleton2D> people_color;  // CNN estimators: the same in the color image's pixels
    const Intrinsics& image_k = camera_.has_depth ? *camera_.depth : *camera_.color;
    if (impl_->oracle) {
        if (!truth) {
            ++stats_.no_truth;
            log::WarnLimited("node-no-truth", 10.0, "camera '{}': the oracle estimator has no ground truth for frame {}",
                             camera_.id, frame.index);
        } else {
            people = impl_->oracle->Detect(*truth, image_k.width(), image_k.height());
            if (impl_->faces) {  // truth pixels are image_k's, as the oracle's
                const double color_scale = camera_.color ? camera_.color->fx() / image_k.fx() : 1.0;
                out.faces = impl_->faces->Observe(*truth, image_k, color_scale, impl_->face_rng);
                if (!camera_.has_depth)  // what a camera without depth can know: the ray
                    for (auto& f : out.faces) f.head_cam.normalize(), f.ray = true;
                stats_.faces += out.faces.size();
            }
        }
    } else if (impl_->cnn) {
        if (frame.color.empty()) {
            ++stats_.no_image;
            log::WarnLimited("node-no-color", 10.0, "camera '{}': frame {} has no color image", camera_.id, frame.index);
        } else {
            people = impl_->cnn->Estimate(frame.color);
            people_color = people;
            // Joints go out in the pixels of the intrinsics that use them: the depth image's
            // (lifting), or the color intrinsics' (triangulation) when the frame was stored at
            // another size.
            if (frame.color.width() != image_k.width() || frame.color.height() != image_k.height()) {
                const double sx = double(image_k.width()) / frame.color.width();
                const double sy = double(image_k.height()) / frame.color.height();
                for (auto& p : people) p = pose::ScalePixels(p, sx, sy);
            }
        }
    }
    stats_.people_2d += people.size();

    bool faces_due = false;
    std::vector<int> lifted_of;  // person -> index in out.skeletons
    if (!camera_.has_depth) {
        out.skeletons_2d = std::move(people);
        faces_due = !people_color.empty() && config_.faces.enabled && camera_.color &&
                    FaceFrameDue(frame.stamp_ns, impl_->last_faces_ns, impl_->looked_for_faces, config_.faces.detect_rate_hz);
    } else if (frame.depth.empty() || frame.depth.width() != image_k.width() || frame.depth.height() != image_k.height()) {
        if (!people.empty()) {
            ++stats_.no_image;
            log::WarnLimited("node-no-depth", 10.0, "camera '{}': frame {} has no usable depth image; its people are dropped",
                             camera_.id, frame.index);
        }
    } else {
        lifted_of = Lift(frame, people, image_k, out);
        stats_.people_3d += out.skeletons.size();
        // With a CNN, faces are looked for even when it saw nobody: the detector's people too.
        faces_due = impl_->cnn && !frame.color.empty() && config_.faces.enabled &&
                    FaceFrameDue(frame.stamp_ns, impl_->last_faces_ns, impl_->looked_for_faces, config_.faces.detect_rate_hz);
    }
    if (impl_->detector) Detect(frame, out);
    if (faces_due) FindRealFaces(frame, people_color, lifted_of, out);  // after detection: the tops too
    stats_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

}  // namespace percept::pipeline
