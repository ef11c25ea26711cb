#pragma once
// The counters and scores of the main job as JSON, for `percept demo`, `run` and `eval`.

#include "percept/core/Skeleton.hpp"
#include "percept/eval/Metrics.hpp"
#include "percept/pipeline/Pipeline.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace percept::apps {

inline nlohmann::json ToJson(const eval::RunningStat& s) {
    return {{"n", s.n}, {"mean", s.mean}, {"std", s.Std()}};
}

/// Every joint's error and the error over all joints.
inline nlohmann::json ToJson(const eval::JointErrors& e) {
    nlohmann::json j = ToJson(e.all);
    for (int k = 0; k < kNumJoints; ++k)
        j["joints"][std::string(JointName(static_cast<Joint>(k)))] = ToJson(e.joint[static_cast<std::size_t>(k)]);
    return j;
}

inline nlohmann::json ToJson(const eval::ClearMot& m) {
    return {{"mota", m.Mota()},
            {"motp_m", m.MotpM()},
            {"id_switches", m.id_switches},
            {"id_switches_after_absence", m.id_switches_after_absence},
            {"misses", m.misses},
            {"false_positives", m.false_positives},
            {"ground_truth", m.ground_truth},
            {"frames", m.frames}};
}

inline nlohmann::json ToJson(const pipeline::MasterStats& s) {
    return {{"received", s.received},         {"processed", s.processed},
            {"unknown_camera", s.unknown_camera}, {"duplicates", s.duplicates},
            {"late", s.late},                 {"stamp_jumps", s.stamp_jumps},
            {"camera_stops", s.camera_stops}, {"camera_restarts", s.camera_restarts},
            {"empty_outputs", s.empty_outputs}, {"nan_joints", s.nan_joints},
            {"empty_skeletons", s.empty_skeletons}, {"triangulated", s.triangulated},
            {"instants_triangulated", s.instants_triangulated}, {"tracker_errors", s.tracker_errors},
            {"people_detections", s.people_detections},
            {"depth_instants", s.depth_instants}, {"fused_people", s.fused_people},
            {"fused_skeletons", s.fused_skeletons}, {"fused_single_view", s.fused_single_view},
            {"fused_failed", s.fused_failed}};
}

inline nlohmann::json ToJson(const pipeline::FaceReid& f) {
    const auto& s = f.stats();
    std::size_t named = 0;
    for (const auto& [id, k] : f.identifier().known()) named += !k.name.empty();
    return {{"faces", s.faces},
            {"assigned", s.assigned},
            {"unassigned", s.unassigned},
            {"ambiguous", s.ambiguous},
            {"rejected", f.identifier().rejected_faces()},
            {"tracks_ended", s.tracks_ended},
            {"identities", f.identifier().known().size()},
            {"named_identities", named},
            {"saved_to_gallery", s.saved},
            {"gallery_save_error", s.save_error}};
}

inline nlohmann::json ToJson(const track::PeopleTrackerStats& s) {
    return {{"detections", s.detections}, {"associated", s.associated}, {"started", s.started},
            {"confirmed", s.confirmed},   {"removed", s.removed},       {"suppressed", s.suppressed},
            {"nonfinite", s.nonfinite},   {"late_inputs", s.late_inputs}, {"late_detections", s.late_detections}};
}

inline nlohmann::json ToJson(const track::SkeletonTrackerStats& s) {
    return {{"inputs", s.inputs},
            {"skeletons", s.skeletons},
            {"late_inputs", s.late_inputs},
            {"rejected_joints", s.rejected_joints},
            {"reinitialized_joints", s.reinitialized_joints}, {"failed_joint_filters", s.failed_joint_filters},
            {"tracks_created", s.tracks_created},
            {"tracks_removed", s.tracks_removed},
            {"tracks_merged", s.tracks_merged},
            {"tracks_reacquired", s.tracks_reacquired},
            {"not_started", s.not_started},
            {"bearing_updates", s.bearing_updates},
            {"rejected_bearings", s.rejected_bearings}};
}

inline nlohmann::json ToJson(const pipeline::NodeStats& n) {
    return {{"frames", n.frames},
            {"people_2d", n.people_2d},
            {"people_3d", n.people_3d},
            {"dropped_few_joints", n.dropped_few_joints},
            {"no_truth", n.no_truth},
            {"no_image", n.no_image}, {"faces", n.faces}, {"face_seconds", n.face_seconds},
            {"people_detected", n.people_detected},
            {"detect_no_depth", n.detect_no_depth},
            {"detect_no_floor", n.detect_no_floor},
            {"detect_clutter", n.detect_clutter},
            {"detect_ms_per_frame", n.frames ? 1000.0 * n.detect_seconds / static_cast<double>(n.frames) : 0.0},
            {"depth_skeletons", n.depth_skeletons},
            {"depth_skeleton_failed", n.depth_skeleton_failed},
            {"depth_skeleton_covered", n.depth_skeleton_covered},
            {"depth_person_clouds", n.depth_person_clouds},
            {"depth_skeleton_ms_per_frame", n.frames ? 1000.0 * n.depth_skeleton_seconds / static_cast<double>(n.frames) : 0.0},
            {"seconds", n.seconds},
            {"ms_per_frame", n.frames ? 1000.0 * n.seconds / static_cast<double>(n.frames) : 0.0}};
}

}  // namespace percept::apps
