#include "percept/io/RosbagImport.hpp"

#include "percept/core/Error.hpp"

#if PERCEPT_WITH_ROSBAG
#include "percept/core/Transform.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/Recording.hpp"
#include "percept/io/internal/RosbagReader.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <deque>
#include <tuple>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#endif

namespace percept::io {

#if !PERCEPT_WITH_ROSBAG

bool RosbagSupported() { return false; }

RosbagImportStats ImportRosbag(const std::filesystem::path& bag, const std::filesystem::path&, const RosbagImportOptions&) {
    PERCEPT_THROW("{}: this percept was built without ROS bag support (install librosbag-storage-dev, "
                  "libsensor-msgs-dev and libtf2-msgs-dev, then rebuild; PERCEPT_WITH_ROSBAG)",
                  bag.string());
}

#else

namespace {

namespace fs = std::filesystem;

std::string FrameId(std::string id) {
    while (!id.empty() && id.front() == '/') id.erase(id.begin());
    return id;
}

using internal::BagCameraInfo;
using internal::BagImage;
using internal::BagTransform;

// The tf tree as the bag first gives it (/tf_static and /tf), and how far each edge moves later.
class TfTree {
public:
    void Add(const BagTransform& t) {
        const std::string child = FrameId(t.child), parent = FrameId(t.parent);
        if (child.empty() || parent.empty() || child == parent) return;
        Eigen::Quaterniond q(t.q[3], t.q[0], t.q[1], t.q[2]);
        const Eigen::Vector3d v(t.t[0], t.t[1], t.t[2]);
        if (!std::isfinite(q.norm()) || q.norm() < 1e-6 || !v.allFinite()) return;
        const Isometry3d T = MakeTransform(v, q.normalized());
        auto it = edges_.find(child);
        if (it == edges_.end()) {
            edges_[child] = {parent, T, 0, 0};
            return;
        }
        if (it->second.parent != parent) return;  // a child re-parented: the first tree stands
        const Isometry3d d = it->second.T.inverse() * T;
        it->second.moved_m = std::max(it->second.moved_m, d.translation().norm());
        it->second.moved_rad = std::max(it->second.moved_rad, Eigen::AngleAxisd(d.linear()).angle());
    }
    bool Has(const std::string& frame) const {
        return edges_.count(frame) > 0 || std::any_of(edges_.begin(), edges_.end(), [&](const auto& e) { return e.second.parent == frame; });
    }
    struct Chain {
        Isometry3d T_root_frame = Isometry3d::Identity();
        std::string root;
        double moved_m = 0, moved_rad = 0;
    };
    /// From `frame` up to `world` (or the root when `world` is not above it).
    std::optional<Chain> Up(const std::string& frame, const std::string& world) const {
        if (!Has(frame)) return std::nullopt;
        Chain c;
        std::string at = frame;
        std::set<std::string> seen;
        while (at != world) {
            const auto it = edges_.find(at);
            if (it == edges_.end() || !seen.insert(at).second) break;
            c.T_root_frame = it->second.T * c.T_root_frame;
            c.moved_m = std::max(c.moved_m, it->second.moved_m);
            c.moved_rad = std::max(c.moved_rad, it->second.moved_rad);
            at = it->second.parent;
        }
        c.root = at;
        return c;
    }

private:
    struct Edge {
        std::string parent;
        Isometry3d T;  // T_parent_child
        double moved_m, moved_rad;
    };
    std::map<std::string, Edge> edges_;
};

enum class Kind { kDepth16, kDepth32, kColor };

std::optional<Kind> KindOf(const std::string& encoding) {
    if (encoding == "16UC1") return Kind::kDepth16;
    if (encoding == "32FC1") return Kind::kDepth32;
    if (encoding == "rgb8" || encoding == "bgr8" || encoding == "rgba8" || encoding == "bgra8" || encoding == "mono8") return Kind::kColor;
    return std::nullopt;
}

struct Stream {
    std::string topic, encoding, frame;
    Kind kind = Kind::kColor;
    int width = 0, height = 0;
    std::size_t count = 0;
    Stamp first = 0, last = 0;  // bag times
};

struct Cam {
    std::string id;
    std::optional<Stream> depth, color;
};

// The camera a topic belongs to: its first path component, as a percept camera id.
std::string CameraOf(const std::string& topic) {
    std::string t = FrameId(topic);
    const auto slash = t.find('/');
    std::string id = slash == std::string::npos ? t : t.substr(0, slash);
    for (char& ch : id)
        if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') ch = '_';
    return id.empty() ? "camera" : id;
}

std::string Parent(const std::string& topic) {
    const auto slash = topic.rfind('/');
    return slash == std::string::npos || slash == 0 ? std::string() : topic.substr(0, slash);
}

Intrinsics IntrinsicsOf(const BagCameraInfo& info, const Stream& s, const std::string& where) {
    Intrinsics::Distortion d{};
    const std::string& model = info.model;
    if (model == "plumb_bob" || model == "rational_polynomial" || model.empty() || model == "none") {
        if (info.D.size() > d.size()) PERCEPT_THROW("{}: {} distortion coefficients (at most 8)", where, info.D.size());
        std::copy(info.D.begin(), info.D.end(), d.begin());
    } else {
        PERCEPT_THROW("{}: distortion model '{}' is not supported (plumb_bob or rational_polynomial)", where, model);
    }
    const int w = info.width ? static_cast<int>(info.width) : s.width, h = info.height ? static_cast<int>(info.height) : s.height;
    if (w != s.width || h != s.height)
        PERCEPT_THROW("{} is {}x{} but {} images are {}x{}", where, w, h, s.topic, s.width, s.height);
    return Intrinsics(w, h, info.K[0], info.K[4], info.K[2], info.K[5], d);
}

// One image message as percept's image; nullopt (with why) when its buffer does not hold it.
std::optional<DepthImage> Depth(const BagImage& m, Kind kind, std::string& why) {
    const std::size_t bpp = kind == Kind::kDepth16 ? 2 : 4;
    if (m.step < m.width * bpp || m.data.size() < static_cast<std::size_t>(m.step) * m.height) {
        why = fmt::format("{}x{} {} image with step {} and {} bytes", m.width, m.height, m.encoding, m.step, m.data.size());
        return std::nullopt;
    }
    DepthImage out(static_cast<int>(m.width), static_cast<int>(m.height));
    for (std::uint32_t y = 0; y < m.height; ++y) {
        const std::uint8_t* row = m.data.data() + static_cast<std::size_t>(y) * m.step;
        std::uint16_t* o = out.Row(static_cast<int>(y));
        for (std::uint32_t x = 0; x < m.width; ++x) {
            const std::uint8_t* p = row + x * bpp;
            if (kind == Kind::kDepth16) {
                o[x] = m.big_endian ? static_cast<std::uint16_t>(p[0] << 8 | p[1]) : static_cast<std::uint16_t>(p[1] << 8 | p[0]);
            } else {
                std::uint8_t b[4] = {p[0], p[1], p[2], p[3]};
                if (m.big_endian) std::reverse(b, b + 4);
                float v;
                std::memcpy(&v, b, 4);
                o[x] = std::isfinite(v) && v > 0 ? static_cast<std::uint16_t>(std::min(65535.0, std::round(v * 1000.0))) : 0;
            }
        }
    }
    return out;
}

std::optional<ColorImage> Color(const BagImage& m, std::string& why) {
    const std::string& e = m.encoding;
    const std::size_t bpp = e == "mono8" ? 1 : (e == "rgba8" || e == "bgra8") ? 4 : 3;
    if (m.step < m.width * bpp || m.data.size() < static_cast<std::size_t>(m.step) * m.height) {
        why = fmt::format("{}x{} {} image with step {} and {} bytes", m.width, m.height, e, m.step, m.data.size());
        return std::nullopt;
    }
    const bool bgr = e == "bgr8" || e == "bgra8";
    ColorImage out(static_cast<int>(m.width), static_cast<int>(m.height), 3);
    for (std::uint32_t y = 0; y < m.height; ++y) {
        const std::uint8_t* row = m.data.data() + static_cast<std::size_t>(y) * m.step;
        std::uint8_t* o = out.Row(static_cast<int>(y));
        for (std::uint32_t x = 0; x < m.width; ++x, o += 3) {
            const std::uint8_t* p = row + x * bpp;
            if (bpp == 1) o[0] = o[1] = o[2] = p[0];
            else if (bgr) o[0] = p[2], o[1] = p[1], o[2] = p[0];
            else o[0] = p[0], o[1] = p[1], o[2] = p[2];
        }
    }
    return out;
}

// Pass 1's image streams (first message of each), keyed by topic.
std::map<std::string, Stream> StreamsOf(const internal::BagSummary& summary) {
    std::map<std::string, Stream> streams;
    for (const auto& [topic, im] : summary.first_image) {
        Stream& s = streams[topic];
        s.topic = topic;
        s.encoding = im.encoding;
        s.frame = FrameId(im.frame);
        s.width = static_cast<int>(im.width);
        s.height = static_cast<int>(im.height);
        if (const auto n = summary.image_count.find(topic); n != summary.image_count.end()) s.count = n->second;
        if (const auto span = summary.image_span.find(topic); span != summary.image_span.end()) {
            s.first = span->second.first;
            s.last = span->second.second;
        }
    }
    return streams;
}

// Cameras: image topics grouped by their first path component; one depth and one color each.
std::map<std::string, Cam> GroupCameras(std::map<std::string, Stream>& streams, RosbagImportStats& stats) {
    std::map<std::string, Cam> cams;
    for (auto& [topic, s] : streams) {
        const auto kind = KindOf(s.encoding);
        if (!kind) {
            stats.notes.push_back(fmt::format("{}: encoding '{}' is not imported", topic, s.encoding));
            continue;
        }
        s.kind = *kind;
        Cam& c = cams[CameraOf(topic)];
        c.id = CameraOf(topic);
        auto& slot = s.kind == Kind::kColor ? c.color : c.depth;
        if (slot) {
            stats.notes.push_back(fmt::format("{}: camera {} already has {} from {}: not imported", topic, c.id,
                                              s.kind == Kind::kColor ? "color" : "depth", slot->topic));
            continue;
        }
        slot = s;
    }
    return cams;
}

// One camera of the recording: intrinsics from the camera infos beside its topics, its pose
// from the tf chain above its main image's frame, its colour offset, its rate.
CameraInfo CameraOfBag(const Cam& c, const internal::BagSummary& summary, const TfTree& tf, const RosbagImportOptions& o,
                       const std::string& name, RosbagImportStats& stats) {
    CameraInfo info;
    info.id = c.id;
    info.sensor = "rosbag";
    info.has_depth = c.depth.has_value();
    info.has_color = c.color.has_value();
    auto intrinsics = [&](const Stream& s) {
        const std::string info_topic = Parent(s.topic) + "/camera_info";
        const auto it = summary.camera_info.find(info_topic);
        if (it == summary.camera_info.end()) PERCEPT_THROW("{}: {} has no camera info on {}", name, s.topic, info_topic);
        return IntrinsicsOf(it->second, s, name + ": " + info_topic);
    };
    const Stream& main = c.depth ? *c.depth : *c.color;
    if (c.depth) info.depth = intrinsics(*c.depth);
    if (c.color) info.color = intrinsics(*c.color);
    if (!c.depth) info.depth = info.color;  // an RGB-only camera: its color imager is its camera
    const std::string world = FrameId(o.world_frame);
    const auto chain = tf.Up(main.frame, world);
    if (!chain) {
        stats.notes.push_back(fmt::format("camera {}: tf does not know frame '{}': its pose is the identity "
                                          "(calibrate it: percept calibrate network)", c.id, main.frame));
    } else {
        info.T_world_cam = chain->T_root_frame;
        if (chain->root != world)
            stats.notes.push_back(fmt::format("camera {}: no tf frame '{}' above '{}': the world is its tf root '{}'",
                                              c.id, world, main.frame, chain->root));
        if (chain->moved_m > 0.01 || chain->moved_rad > 0.0175)
            stats.notes.push_back(fmt::format("camera {}: its tf chain moves (up to {:.2f} m, {:.1f} deg): taken as fixed "
                                              "at the bag's first pose", c.id, chain->moved_m, chain->moved_rad * 180 / M_PI));
    }
    if (c.depth && c.color && c.color->frame != c.depth->frame) {
        const auto dc = tf.Up(c.depth->frame, world), cc = tf.Up(c.color->frame, world);
        if (dc && cc && dc->root == cc->root) {
            info.T_cam_color = dc->T_root_frame.inverse() * cc->T_root_frame;
        } else {
            stats.notes.push_back(fmt::format("camera {}: no tf between '{}' and '{}': color taken as registered to depth", c.id,
                                              c.depth->frame, c.color->frame));
        }
    }
    const double span = ToSeconds(main.last - main.first);
    info.rate_hz = main.count > 1 && span > 0 ? static_cast<double>(main.count - 1) / span : 30.0;
    info.Validate();
    return info;
}

// Pass 2: each image message decoded, a camera's depth and colour paired within the tolerance
// and written; unpaired and malformed images counted.
class FramePairer {
public:
    FramePairer(const NetworkInfo& network, const std::map<std::string, Cam>& cams, RecordingWriter& writer,
                const RosbagImportOptions& o, RosbagImportStats& stats)
        : network_(network), cams_(cams), writer_(writer), o_(o), stats_(stats), pending_(network.cameras.size()),
          tol_(static_cast<Stamp>(o.pair_tolerance_s * 1e9)) {
        for (const auto& c : network.cameras) infos_.push_back(std::make_shared<const CameraInfo>(c));
        stats_.frames.assign(network.cameras.size(), 0);
    }

    // Which camera and image kind a topic feeds.
    void Add(const std::string& topic, std::size_t camera, Kind kind) { slots_[topic] = {camera, kind}; }

    void OnImage(const BagImage& im) {
        const auto slot = slots_.find(im.topic);
        if (slot == slots_.end()) return;
        const auto [cam, kind] = slot->second;
        const CameraInfo& info = network_.cameras[cam];
        const Stamp stamp = im.stamp_ns != 0 ? im.stamp_ns : im.bag_ns;
        const Cam& c = cams_.at(info.id);
        const Intrinsics& k = kind == Kind::kColor ? *info.color : *info.depth;
        const std::string& encoding = kind == Kind::kColor ? c.color->encoding : c.depth->encoding;
        if (static_cast<int>(im.width) != k.width() || static_cast<int>(im.height) != k.height() || im.encoding != encoding) {
            ++malformed_;
            return;
        }
        Pending& p = pending_[cam];
        std::string why;
        if (kind == Kind::kColor) {
            auto color = Color(im, why);
            if (!color) {
                ++malformed_;
                return;
            }
            if (!info.has_depth) {
                Emit(cam, stamp, {}, std::move(*color));
                return;
            }
            const auto d = std::find_if(p.depth.begin(), p.depth.end(), [&](const auto& x) { return std::llabs(x.first - stamp) <= tol_; });
            if (d != p.depth.end()) {
                stats_.images_unpaired += static_cast<std::size_t>(d - p.depth.begin());
                Emit(cam, d->first, std::move(d->second), std::move(*color));
                p.depth.erase(p.depth.begin(), d + 1);
            } else {
                p.color.emplace_back(stamp, std::move(*color));
            }
        } else {
            auto depth = Depth(im, kind, why);
            if (!depth) {
                ++malformed_;
                return;
            }
            if (!info.has_color) {
                Emit(cam, stamp, std::move(*depth), {});
                return;
            }
            const auto m = std::find_if(p.color.begin(), p.color.end(), [&](const auto& x) { return std::llabs(x.first - stamp) <= tol_; });
            if (m != p.color.end()) {
                stats_.images_unpaired += static_cast<std::size_t>(m - p.color.begin());
                Emit(cam, stamp, std::move(*depth), std::move(m->second));
                p.color.erase(p.color.begin(), m + 1);
            } else {
                p.depth.emplace_back(stamp, std::move(*depth));
            }
        }
        // Images too old to find a partner any more.
        while (!p.depth.empty() && stamp - p.depth.front().first > 2 * tol_) p.depth.pop_front(), ++stats_.images_unpaired;
        while (!p.color.empty() && stamp - p.color.front().first > 2 * tol_) p.color.pop_front(), ++stats_.images_unpaired;
    }

    // The images still waiting for a partner, and the notes.
    void Finish() {
        for (const Pending& p : pending_) stats_.images_unpaired += p.depth.size() + p.color.size();
        if (malformed_)
            stats_.notes.push_back(fmt::format("{} image message(s) whose size, encoding or buffer did not match their topic "
                                               "were skipped", malformed_));
        if (stats_.images_unpaired)
            stats_.notes.push_back(fmt::format("{} depth or color image(s) had no partner within {:.0f} ms and were left out",
                                               stats_.images_unpaired, o_.pair_tolerance_s * 1e3));
    }

private:
    struct Pending {
        std::deque<std::pair<Stamp, DepthImage>> depth;
        std::deque<std::pair<Stamp, ColorImage>> color;
        Stamp last = std::numeric_limits<Stamp>::min();
    };

    void Emit(std::size_t cam, Stamp stamp, DepthImage depth, ColorImage color) {
        Pending& p = pending_[cam];
        if (stamp <= p.last || (o_.max_frames && stats_.frames[cam] >= o_.max_frames)) return;
        Frame f;
        f.camera = infos_[cam];
        f.camera_id = network_.cameras[cam].id;
        f.stamp_ns = stamp;
        f.index = static_cast<std::int64_t>(stats_.frames[cam]);
        f.depth = std::move(depth);
        f.color = std::move(color);
        f.T_world_cam = network_.cameras[cam].T_world_cam;
        writer_.Write(f);
        p.last = stamp;
        ++stats_.frames[cam];
    }

    const NetworkInfo& network_;
    const std::map<std::string, Cam>& cams_;
    RecordingWriter& writer_;
    const RosbagImportOptions& o_;
    RosbagImportStats& stats_;
    std::vector<std::shared_ptr<const CameraInfo>> infos_;
    std::map<std::string, std::pair<std::size_t, Kind>> slots_;  // topic -> camera index, kind
    std::vector<Pending> pending_;
    const Stamp tol_;
    std::size_t malformed_ = 0;
};

}  // namespace

bool RosbagSupported() { return true; }

RosbagImportStats ImportRosbag(const fs::path& file, const fs::path& out, const RosbagImportOptions& o) {
    const std::string name = file.string();
    if (!fs::is_regular_file(file)) PERCEPT_THROW("{}: not a file", name);
    if (!(o.pair_tolerance_s > 0 && o.pair_tolerance_s < 1)) PERCEPT_THROW("the pairing tolerance is in (0, 1) s, not {}", o.pair_tolerance_s);
    RosbagImportStats stats;
    // Pass 1: the image streams, the camera infos, the tf tree.
    internal::BagSummary summary;
    try {
        summary = internal::ReadBagSummary(name);
    } catch (const std::exception& e) {
        PERCEPT_THROW("{}: not a readable ROS 1 bag ({})", name, e.what());
    }
    stats.messages = summary.messages;
    std::map<std::string, Stream> streams = StreamsOf(summary);
    TfTree tf;
    for (const BagTransform& t : summary.transforms) tf.Add(t);
    if (streams.empty()) PERCEPT_THROW("{}: no sensor_msgs/Image topic", name);
    const std::map<std::string, Cam> cams = GroupCameras(streams, stats);
    if (cams.empty()) PERCEPT_THROW("{}: no image topic with a depth or color encoding percept reads", name);

    NetworkInfo network;
    network.name = file.stem().string();
    std::vector<std::string> topics;
    std::vector<std::tuple<std::string, std::size_t, Kind>> slots;
    for (const auto& [id, c] : cams) {
        const std::size_t index = network.cameras.size();
        network.cameras.push_back(CameraOfBag(c, summary, tf, o, name, stats));
        for (const auto* s : {c.depth ? &*c.depth : nullptr, c.color ? &*c.color : nullptr}) {
            if (!s) continue;
            topics.push_back(s->topic);
            slots.emplace_back(s->topic, index, s->kind);
        }
    }

    // Pass 2: the images.
    RecordingWriterOptions wo;
    wo.overwrite = o.overwrite;
    wo.color_extension = o.color_extension;
    RecordingWriter writer(out, network, wo);
    stats.network = network;
    FramePairer pairer(network, cams, writer, o, stats);
    for (const auto& [topic, index, kind] : slots) pairer.Add(topic, index, kind);
    try {
        internal::ForEachImage(name, topics, [&](BagImage& image) { pairer.OnImage(image); });
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        PERCEPT_THROW("{}: reading the bag's images failed: {}", name, e.what());
    }
    pairer.Finish();
    writer.Close();
    return stats;
}

#endif

}  // namespace percept::io
