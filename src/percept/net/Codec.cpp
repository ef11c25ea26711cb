#include "percept/net/internal/Codec.hpp"

#include "percept/core/Camera.hpp"

#include "percept/core/Error.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cctype>
#include <cstring>

namespace percept::net::internal {
namespace {

template <typename Seq, typename T>
void Point(Seq& seq, std::vector<T>& storage) {
    seq._maximum = static_cast<std::uint32_t>(storage.size());
    seq._length = static_cast<std::uint32_t>(storage.size());
    seq._buffer = storage.empty() ? nullptr : storage.data();
    seq._release = false;
}

void Bound(std::size_t n, std::size_t max, const char* what) {
    if (n > max) PERCEPT_THROW("a message holds at most {} {}, not {}", max, what, n);
}

template <std::size_t N>
void CopyString(const std::string& in, char (&out)[N], const char* what) {
    if (in.size() >= N) PERCEPT_THROW("{} '{}' is longer than {} characters", what, in, N - 1);
    std::memset(out, 0, N);
    std::memcpy(out, in.data(), in.size());
}

template <std::size_t N>
std::string ReadString(const char (&in)[N], const char* what) {
    const auto end = std::find(in, in + N, '\0');
    if (end == in + N) PERCEPT_THROW("message: {} is not terminated", what);
    return std::string(in, end);
}

void Finite(double v, const std::string& what) {
    if (!std::isfinite(v)) PERCEPT_THROW("message: {} is not finite", what);
}

template <std::size_t N>
Eigen::Matrix<double, static_cast<int>(N), 1> Vector(const double (&v)[N], const std::string& what) {
    Eigen::Matrix<double, static_cast<int>(N), 1> out;
    for (std::size_t i = 0; i < N; ++i) {
        Finite(v[i], what);
        out(static_cast<int>(i)) = v[i];
    }
    return out;
}

void Put(const Eigen::Vector3d& v, double (&out)[3]) {
    for (int i = 0; i < 3; ++i) out[i] = v(i);
}

percept_msg_Pose EncodePose(const Isometry3d& T) {
    percept_msg_Pose p{};
    Put(T.translation(), p.t);
    const Eigen::Quaterniond q(T.linear());
    p.q[0] = q.x();
    p.q[1] = q.y();
    p.q[2] = q.z();
    p.q[3] = q.w();
    return p;
}

Isometry3d DecodePose(const percept_msg_Pose& p, const std::string& what) {
    const Eigen::Vector3d t = Vector(p.t, what + ".t");
    const Eigen::Vector4d q = Vector(p.q, what + ".q");
    if (std::abs(q.norm() - 1.0) > 1e-3) PERCEPT_THROW("message: {}.q is not a unit quaternion (norm {})", what, q.norm());
    if (t.cwiseAbs().maxCoeff() > CameraInfo::kMaxTranslationM) {
        PERCEPT_THROW("message: {}.t is {} m from the origin (at most {})", what, t.norm(), CameraInfo::kMaxTranslationM);
    }
    Isometry3d T = Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(q(3), q(0), q(1), q(2)).normalized().toRotationMatrix();
    T.translation() = t;
    return T;
}

void EncodeJoints(const Skeleton3D& s, std::vector<percept_msgs_msg_dds__Joint3_>& out) {
    out.resize(static_cast<std::size_t>(kNumJoints));
    for (int j = 0; j < kNumJoints; ++j) {
        const Joint3D& in = s.joints[static_cast<std::size_t>(j)];
        percept_msgs_msg_dds__Joint3_& o = out[static_cast<std::size_t>(j)];
        Put(in.position, o.p);
        const Eigen::Matrix3d& c = in.covariance;
        const double cov[6] = {c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)};
        std::copy(cov, cov + 6, o.cov);
        o.confidence = in.confidence;
        o.valid = in.valid;
    }
}

template <typename Seq>
void CheckJointCount(const Seq& joints, const std::string& what) {
    if (joints._length != static_cast<std::uint32_t>(kNumJoints) || joints._buffer == nullptr) {
        PERCEPT_THROW("message: {} has {} joints, not {}", what, joints._length, kNumJoints);
    }
}

Skeleton3D DecodeSkeleton(const percept_msgs_msg_dds__Skeleton3_& in, const std::string& what) {
    CheckJointCount(in.joints, what);
    Skeleton3D s;
    s.score = in.score;
    s.id = in.id;
    for (int j = 0; j < kNumJoints; ++j) {
        const percept_msgs_msg_dds__Joint3_& o = in.joints._buffer[j];
        Joint3D& out = s.joints[static_cast<std::size_t>(j)];
        out.valid = o.valid;
        out.confidence = o.confidence;
        if (!o.valid) continue;  // an invalid joint's numbers mean nothing
        const std::string jw = fmt::format("{} joint {}", what, j);
        out.position = Vector(o.p, jw);
        const auto c = Vector(o.cov, jw + " covariance");
        out.covariance << c(0), c(1), c(2), c(1), c(3), c(4), c(2), c(4), c(5);
        if (!std::isfinite(o.confidence)) PERCEPT_THROW("message: {} confidence is not finite", jw);
    }
    return s;
}

}  // namespace

const percept_msg_NodeOutput& NodeOutputEncoder::Encode(const NodeOutput& in) {
    Bound(in.detections.size(), 256, "detections");
    Bound(in.skeletons.size(), 64, "skeletons");
    Bound(in.skeletons_2d.size(), 64, "2D skeletons");
    Bound(in.faces.size(), 64, "faces");
    CopyString(in.camera_id, msg_.camera_id, "camera id");
    msg_.stamp_ns = in.stamp_ns;
    msg_.frame_index = in.frame_index;
    msg_.T_world_cam = EncodePose(in.T_world_cam);

    detections_.resize(in.detections.size());
    for (std::size_t i = 0; i < in.detections.size(); ++i) {
        const auto& d = in.detections[i];
        Put(d.centroid_cam, detections_[i].centroid);
        Put(d.top_cam, detections_[i].top);
        detections_[i].height_m = d.height_m;
        detections_[i].confidence = d.confidence;
    }
    Point(msg_.detections, detections_);

    skeletons_.resize(in.skeletons.size());
    joints3_.resize(in.skeletons.size());
    for (std::size_t i = 0; i < in.skeletons.size(); ++i) {
        EncodeJoints(in.skeletons[i], joints3_[i]);
        Point(skeletons_[i].joints, joints3_[i]);
        skeletons_[i].score = in.skeletons[i].score;
        skeletons_[i].id = in.skeletons[i].id;
    }
    Point(msg_.skeletons, skeletons_);

    skeletons_2d_.resize(in.skeletons_2d.size());
    joints2_.resize(in.skeletons_2d.size());
    for (std::size_t i = 0; i < in.skeletons_2d.size(); ++i) {
        auto& joints = joints2_[i];
        joints.resize(static_cast<std::size_t>(kNumJoints));
        for (int j = 0; j < kNumJoints; ++j) {
            const Joint2D& jin = in.skeletons_2d[i].joints[static_cast<std::size_t>(j)];
            auto& o = joints[static_cast<std::size_t>(j)];
            o.px[0] = jin.pixel.x();
            o.px[1] = jin.pixel.y();
            o.score = jin.score;
            o.valid = jin.valid;
        }
        Point(skeletons_2d_[i].joints, joints);
        skeletons_2d_[i].score = in.skeletons_2d[i].score;
        skeletons_2d_[i].id = in.skeletons_2d[i].id;
    }
    Point(msg_.skeletons_2d, skeletons_2d_);

    faces_.resize(in.faces.size());
    descriptors_.resize(in.faces.size());
    for (std::size_t i = 0; i < in.faces.size(); ++i) {
        Put(in.faces[i].head_cam, faces_[i].head);
        faces_[i].ray = in.faces[i].ray;
        descriptors_[i].assign(in.faces[i].descriptor.begin(), in.faces[i].descriptor.end());
        Point(faces_[i].descriptor, descriptors_[i]);
    }
    Point(msg_.faces, faces_);
    return msg_;
}

NodeOutput Decode(const percept_msg_NodeOutput& in) {
    NodeOutput out;
    out.camera_id = ReadString(in.camera_id, "camera id");
    if (out.camera_id.empty() || !std::all_of(out.camera_id.begin(), out.camera_id.end(), [](char c) {
            return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
        })) {
        PERCEPT_THROW("message: camera id '{}' is not [A-Za-z0-9_-]+", out.camera_id);
    }
    const std::string where = "NodeOutput of " + out.camera_id;
    out.stamp_ns = in.stamp_ns;
    out.frame_index = in.frame_index;
    out.T_world_cam = DecodePose(in.T_world_cam, where + " T_world_cam");
    auto check_seq = [&](const auto& seq, std::uint32_t max, const char* what) {
        if (seq._length > max || (seq._length > 0 && seq._buffer == nullptr)) {
            PERCEPT_THROW("message: {} has {} {} (at most {})", where, seq._length, what, max);
        }
    };
    check_seq(in.detections, 256, "detections");
    check_seq(in.skeletons, 64, "skeletons");
    check_seq(in.skeletons_2d, 64, "2D skeletons");
    check_seq(in.faces, 64, "faces");
    for (std::uint32_t i = 0; i < in.detections._length; ++i) {
        const auto& d = in.detections._buffer[i];
        const std::string w = fmt::format("{} detection {}", where, i);
        PersonDetection p;
        p.centroid_cam = Vector(d.centroid, w + " centroid");
        p.top_cam = Vector(d.top, w + " top");
        Finite(d.height_m, w + " height");
        p.height_m = d.height_m;
        p.confidence = d.confidence;  // NaN: unclassified (no classifier)
        out.detections.push_back(p);
    }
    for (std::uint32_t i = 0; i < in.skeletons._length; ++i) {
        out.skeletons.push_back(DecodeSkeleton(in.skeletons._buffer[i], fmt::format("{} skeleton {}", where, i)));
    }
    for (std::uint32_t i = 0; i < in.skeletons_2d._length; ++i) {
        const auto& s = in.skeletons_2d._buffer[i];
        const std::string w = fmt::format("{} 2D skeleton {}", where, i);
        CheckJointCount(s.joints, w);
        Skeleton2D k;
        k.score = s.score;
        k.id = s.id;
        for (int j = 0; j < kNumJoints; ++j) {
            const auto& o = s.joints._buffer[j];
            auto& jo = k.joints[static_cast<std::size_t>(j)];
            jo.valid = o.valid;
            jo.score = o.score;
            if (o.valid) jo.pixel = Vector(o.px, fmt::format("{} joint {}", w, j));
        }
        out.skeletons_2d.push_back(k);
    }
    for (std::uint32_t i = 0; i < in.faces._length; ++i) {
        const auto& f = in.faces._buffer[i];
        const std::string w = fmt::format("{} face {}", where, i);
        if (f.descriptor._length != 128 || f.descriptor._buffer == nullptr) {
            PERCEPT_THROW("message: {} has a descriptor of {} values, not 128", w, f.descriptor._length);
        }
        FaceObservation o;
        o.head_cam = Vector(f.head, w + " head");
        o.ray = f.ray;
        for (int k = 0; k < 128; ++k) {
            if (!std::isfinite(f.descriptor._buffer[k])) PERCEPT_THROW("message: {} descriptor is not finite", w);
            o.descriptor[static_cast<std::size_t>(k)] = f.descriptor._buffer[k];
        }
        out.faces.push_back(o);
    }
    return out;
}

const percept_msgs_msg_dds__Tracks_& TracksEncoder::Encode(const TracksMessage& in) {
    Bound(in.tracks.size(), 512, "tracks");
    msg_.stamp_ns = in.stamp_ns;
    tracks_.assign(in.tracks.size(), percept_msgs_msg_dds__Track_{});
    joints_.resize(in.tracks.size());
    for (std::size_t i = 0; i < in.tracks.size(); ++i) {
        const Track& t = in.tracks[i];
        percept_msgs_msg_dds__Track_& o = tracks_[i];
        o.id = t.id;
        o.stable_id = t.stable_id;
        CopyString(t.name, o.name, "track name");
        Put(t.position, o.position);
        Put(t.velocity, o.velocity);
        o.has_skeleton = t.skeleton.has_value();
        joints_[i].clear();
        if (t.skeleton) {
            EncodeJoints(*t.skeleton, joints_[i]);
            o.skeleton.score = t.skeleton->score;
            o.skeleton.id = t.skeleton->id;
        }
        Point(o.skeleton.joints, joints_[i]);
        o.height_m = t.height_m;
        o.fallen = t.fallen;
        o.first_seen_ns = t.first_seen_ns;
        o.last_seen_ns = t.last_seen_ns;
        o.confidence = t.confidence;
    }
    Point(msg_.items, tracks_);
    return msg_;
}

TracksMessage Decode(const percept_msgs_msg_dds__Tracks_& in) {
    TracksMessage out;
    out.stamp_ns = in.stamp_ns;
    if (in.items._length > 512 || (in.items._length > 0 && in.items._buffer == nullptr)) {
        PERCEPT_THROW("message: Tracks has {} tracks (at most 512)", in.items._length);
    }
    for (std::uint32_t i = 0; i < in.items._length; ++i) {
        const percept_msgs_msg_dds__Track_& o = in.items._buffer[i];
        const std::string w = fmt::format("Tracks track {}", i);
        Track t;
        t.id = o.id;
        t.stable_id = o.stable_id;
        t.name = ReadString(o.name, "track name");
        t.position = Vector(o.position, w + " position");
        t.velocity = Vector(o.velocity, w + " velocity");
        if (o.has_skeleton) t.skeleton = DecodeSkeleton(o.skeleton, w + " skeleton");
        Finite(o.height_m, w + " height");
        t.height_m = o.height_m;
        t.fallen = o.fallen;
        t.first_seen_ns = o.first_seen_ns;
        t.last_seen_ns = o.last_seen_ns;
        t.confidence = o.confidence;
        out.tracks.push_back(std::move(t));
    }
    return out;
}

const percept_msg_NodeStatus& NodeStatusEncoder::Encode(const NodeStatus& in) {
    Bound(in.cameras.size(), 32, "cameras");
    CopyString(in.node, msg_.node, "node name");
    cameras_.resize(in.cameras.size());
    for (std::size_t i = 0; i < in.cameras.size(); ++i) {
        char buffer[65];
        CopyString(in.cameras[i], buffer, "camera id");
        std::copy(buffer, buffer + 65, cameras_[i].begin());
    }
    msg_.cameras._maximum = msg_.cameras._length = static_cast<std::uint32_t>(cameras_.size());
    msg_.cameras._buffer = cameras_.empty() ? nullptr : reinterpret_cast<char(*)[65]>(cameras_.data());
    msg_.cameras._release = false;
    msg_.stamp_ns = in.stamp_ns;
    msg_.rate_hz = in.rate_hz;
    msg_.frames = in.frames;
    msg_.dropped = in.dropped;
    msg_.latency_ms = in.latency_ms;
    CopyString(in.message, msg_.message, "status message");
    msg_.started_ns = in.started_ns;
    CopyString(in.calibration, msg_.calibration, "calibration fingerprint");
    return msg_;
}

NodeStatus Decode(const percept_msg_NodeStatus& in) {
    NodeStatus out;
    out.node = ReadString(in.node, "node name");
    if (in.cameras._length > 32 || (in.cameras._length > 0 && in.cameras._buffer == nullptr)) {
        PERCEPT_THROW("message: NodeStatus of {} lists {} cameras (at most 32)", out.node, in.cameras._length);
    }
    for (std::uint32_t i = 0; i < in.cameras._length; ++i) out.cameras.push_back(ReadString(in.cameras._buffer[i], "camera id"));
    out.stamp_ns = in.stamp_ns;
    Finite(in.rate_hz, "NodeStatus rate");
    Finite(in.latency_ms, "NodeStatus latency");
    out.rate_hz = in.rate_hz;
    out.frames = in.frames;
    out.dropped = in.dropped;
    out.latency_ms = in.latency_ms;
    out.message = ReadString(in.message, "status message");
    out.started_ns = in.started_ns;
    out.calibration = ReadString(in.calibration, "calibration fingerprint");
    return out;
}

namespace {

percept_msg_Intrinsics EncodeIntrinsics(const std::optional<Intrinsics>& k) {
    percept_msg_Intrinsics o{};
    if (!k) return o;
    o.width = k->width();
    o.height = k->height();
    o.fx = k->fx();
    o.fy = k->fy();
    o.cx = k->cx();
    o.cy = k->cy();
    for (std::size_t i = 0; i < 8; ++i) o.distortion[i] = k->distortion()[i];
    return o;
}

std::optional<Intrinsics> DecodeIntrinsics(const percept_msg_Intrinsics& o, const std::string& what) {
    if (o.width == 0 && o.height == 0) return std::nullopt;
    Intrinsics::Distortion d{};
    for (std::size_t i = 0; i < 8; ++i) {
        Finite(o.distortion[i], what + " distortion");
        d[i] = o.distortion[i];
    }
    try {
        return Intrinsics(o.width, o.height, o.fx, o.fy, o.cx, o.cy, d);
    } catch (const Error& e) {
        PERCEPT_THROW("message: {}: {}", what, e.what());
    }
}

}  // namespace

const percept_msg_NetworkCalibration& NetworkCalibrationEncoder::Encode(const NetworkCalibrationMessage& in) {
    Bound(in.network.cameras.size(), 64, "calibrated cameras");
    CopyString(in.network.name, msg_.name, "network name");
    msg_.stamp_ns = in.stamp_ns;
    CopyString(in.fingerprint, msg_.fingerprint, "calibration fingerprint");
    cameras_.assign(in.network.cameras.size(), percept_msg_CameraCalibration{});
    for (std::size_t i = 0; i < in.network.cameras.size(); ++i) {
        const CameraInfo& c = in.network.cameras[i];
        percept_msg_CameraCalibration& o = cameras_[i];
        CopyString(c.id, o.id, "camera id");
        CopyString(c.sensor, o.sensor, "sensor");
        o.rate_hz = c.rate_hz;
        o.has_depth = c.has_depth;
        o.has_color = c.has_color;
        o.has_ir = c.has_ir;
        o.robot_mount = c.mount == Mount::kRobot;
        o.depth = EncodeIntrinsics(c.depth);
        o.color = EncodeIntrinsics(c.color);
        o.T_cam_color = EncodePose(c.T_cam_color);
        o.T_world_cam = EncodePose(c.T_world_cam);
        o.depth_unit_m = c.depth_unit_m;
        CopyString(CalibrationFingerprint({c}), o.fingerprint, "calibration fingerprint");
    }
    msg_.cameras._maximum = msg_.cameras._length = static_cast<std::uint32_t>(cameras_.size());
    msg_.cameras._buffer = cameras_.empty() ? nullptr : cameras_.data();
    msg_.cameras._release = false;
    return msg_;
}

NetworkCalibrationMessage Decode(const percept_msg_NetworkCalibration& in) {
    NetworkCalibrationMessage out;
    out.network.name = ReadString(in.name, "network name");
    out.stamp_ns = in.stamp_ns;
    out.fingerprint = ReadString(in.fingerprint, "calibration fingerprint");
    if (in.cameras._length > 64 || (in.cameras._length > 0 && in.cameras._buffer == nullptr))
        PERCEPT_THROW("message: NetworkCalibration lists {} cameras (at most 64)", in.cameras._length);
    for (std::uint32_t i = 0; i < in.cameras._length; ++i) {
        const percept_msg_CameraCalibration& o = in.cameras._buffer[i];
        CameraInfo c;
        c.id = ReadString(o.id, "camera id");
        const std::string w = "NetworkCalibration camera " + c.id;
        c.sensor = ReadString(o.sensor, "sensor");
        Finite(o.rate_hz, w + " rate");
        Finite(o.depth_unit_m, w + " depth unit");
        c.rate_hz = o.rate_hz;
        c.has_depth = o.has_depth;
        c.has_color = o.has_color;
        c.has_ir = o.has_ir;
        c.mount = o.robot_mount ? Mount::kRobot : Mount::kFixed;
        c.depth = DecodeIntrinsics(o.depth, w + " depth intrinsics");
        c.color = DecodeIntrinsics(o.color, w + " color intrinsics");
        c.T_cam_color = DecodePose(o.T_cam_color, w + " T_cam_color");
        c.T_world_cam = DecodePose(o.T_world_cam, w + " T_world_cam");
        c.depth_unit_m = o.depth_unit_m;
        try {
            c.Validate();
        } catch (const Error& e) {
            PERCEPT_THROW("message: {}: {}", w, e.what());
        }
        if (ReadString(o.fingerprint, "calibration fingerprint") != CalibrationFingerprint({c}))
            PERCEPT_THROW("message: {}: its fingerprint is not the one of the calibration it holds", w);
        out.network.cameras.push_back(std::move(c));
    }
    try {
        out.network.Validate();
    } catch (const Error& e) {
        PERCEPT_THROW("message: NetworkCalibration: {}", e.what());
    }
    if (out.fingerprint != CalibrationFingerprint(out.network.cameras))
        PERCEPT_THROW("message: NetworkCalibration: its fingerprint is not the one of the cameras it holds");
    return out;
}

const percept_msg_ClockRequest& ClockRequestEncoder::Encode(const ClockRequest& in) {
    msg_.seq = in.seq;
    msg_.master_send_ns = in.master_send_ns;
    return msg_;
}

ClockRequest Decode(const percept_msg_ClockRequest& in) { return {in.seq, in.master_send_ns}; }

const percept_msg_ClockReply& ClockReplyEncoder::Encode(const ClockReply& in) {
    CopyString(in.node, msg_.node, "node name");
    msg_.seq = in.seq;
    msg_.master_send_ns = in.master_send_ns;
    msg_.node_receive_ns = in.node_receive_ns;
    msg_.node_send_ns = in.node_send_ns;
    return msg_;
}

ClockReply Decode(const percept_msg_ClockReply& in) {
    ClockReply out;
    out.node = ReadString(in.node, "node name");
    out.seq = in.seq;
    out.master_send_ns = in.master_send_ns;
    out.node_receive_ns = in.node_receive_ns;
    out.node_send_ns = in.node_send_ns;
    // A node answers after it received: t2 >= t1 on its own clock.
    if (out.node_send_ns < out.node_receive_ns) {
        PERCEPT_THROW("message: ClockReply of {} was sent before it was received ({} < {} ns)", out.node, out.node_send_ns,
                      out.node_receive_ns);
    }
    return out;
}

}  // namespace percept::net::internal

