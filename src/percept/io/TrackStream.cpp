#include "percept/io/TrackStream.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/JointModel.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace percept::io {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

double Number(const json& j, const char* what) {
    if (!j.is_number()) PERCEPT_THROW("{} is not a number", what);
    const double v = j.get<double>();
    if (!std::isfinite(v)) PERCEPT_THROW("{} is not finite", what);
    return v;
}

Eigen::Vector3d Vector(const json& j, std::size_t n, const char* what) {
    if (!j.is_array() || j.size() != n) PERCEPT_THROW("{} is not an array of {} numbers", what, n);
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) v[static_cast<Eigen::Index>(i)] = Number(j[i], what);
    return v;
}

std::int64_t Id(const json& j) {
    if (!j.contains("id") || !j["id"].is_number_integer()) PERCEPT_THROW("a track has no integer id");
    return j["id"].get<std::int64_t>();
}

}  // namespace

std::string TrackStreamLine(Stamp stamp_ns, const std::string& camera_id, const std::vector<Track>& tracks,
                            const std::vector<Track>& people) {
    json line = {{"stamp_ns", stamp_ns}, {"camera", camera_id}, {"tracks", json::array()}, {"people", json::array()}};
    // The people tracker's stream, like OpenPTrack's: id, floor position, height, age, confidence.
    for (const Track& t : people)
        line["people"].push_back({{"id", t.id},
                                  {"x", t.position.x()},
                                  {"y", t.position.y()},
                                  {"height", t.height_m},
                                  {"velocity", {t.velocity.x(), t.velocity.y()}},
                                  {"age_s", t.AgeSeconds(stamp_ns)},
                                  {"confidence", t.confidence}});
    for (const Track& t : tracks) {
        json jt = {{"id", t.id}, {"confidence", t.confidence}, {"position", Vec(t.position)},
                   {"velocity", Vec(t.velocity)}, {"joints", json::object()}};
        if (t.stable_id >= 0) jt["stable_id"] = t.stable_id;  // face re-identification
        if (!t.name.empty()) jt["name"] = t.name;
        if (t.fallen) jt["fallen"] = true;
        if (t.skeleton)
            for (int j = 0; j < kNumJoints; ++j)
                if (t.skeleton->joints[j].valid)
                    jt["joints"][std::string(JointName(static_cast<Joint>(j)))] = Vec(t.skeleton->joints[j].position);
        line["tracks"].push_back(std::move(jt));
    }
    return line.dump();
}

TrackStreamRecord ParseTrackStreamLine(const std::string& text) {
    TrackStreamRecord r;
    try {
        const json line = json::parse(text);
        if (!line.is_object()) PERCEPT_THROW("a track stream line must be a JSON object");
        if (!line.contains("stamp_ns") || !line["stamp_ns"].is_number_integer())
            PERCEPT_THROW("the line has no integer stamp_ns");
        r.stamp_ns = line["stamp_ns"].get<Stamp>();
        if (!line.contains("camera") || !line["camera"].is_string()) PERCEPT_THROW("the line has no camera");
        r.camera_id = line["camera"].get<std::string>();
        for (const char* key : {"tracks", "people"})
            if (!line.contains(key) || !line[key].is_array()) PERCEPT_THROW("the line has no '{}' array", key);
        for (const json& jp : line["people"]) {
            Track t;
            t.id = Id(jp);
            t.position = {Number(jp.value("x", json()), "people x"), Number(jp.value("y", json()), "people y"), 0};
            t.height_m = Number(jp.value("height", json()), "people height");
            t.velocity = Vector(jp.value("velocity", json()), 2, "people velocity");
            t.first_seen_ns = r.stamp_ns - FromSeconds(Number(jp.value("age_s", json()), "people age_s"));
            t.confidence = static_cast<float>(Number(jp.value("confidence", json()), "people confidence"));
            r.people.push_back(std::move(t));
        }
        for (const json& jt : line["tracks"]) {
            Track t;
            t.id = Id(jt);
            t.confidence = static_cast<float>(Number(jt.value("confidence", json()), "track confidence"));
            t.position = Vector(jt.value("position", json()), 3, "track position");
            t.velocity = Vector(jt.value("velocity", json()), 3, "track velocity");
            if (jt.contains("stable_id")) {
                if (!jt["stable_id"].is_number_integer() || jt["stable_id"].get<std::int64_t>() < 0)
                    PERCEPT_THROW("track {}: stable_id is not an integer >= 0", t.id);
                t.stable_id = jt["stable_id"].get<std::int64_t>();
            }
            if (jt.contains("name")) {
                if (!jt["name"].is_string()) PERCEPT_THROW("track {}: name is not a string", t.id);
                t.name = jt["name"].get<std::string>();
            }
            if (jt.contains("fallen")) {
                if (!jt["fallen"].is_boolean()) PERCEPT_THROW("track {}: fallen is not true or false", t.id);
                t.fallen = jt["fallen"].get<bool>();
            }
            const json joints = jt.value("joints", json::object());
            if (!joints.is_object()) PERCEPT_THROW("track {}: joints is not an object", t.id);
            Skeleton3D s;
            for (const auto& [name, value] : joints.items()) {
                const auto joint = JointFromName(name);
                if (!joint) PERCEPT_THROW("track {}: unknown joint '{}'", t.id, name);
                s[*joint].position = Vector(value, 3, "joint position");
                s[*joint].valid = true;
            }
            t.skeleton = s;
            r.tracks.push_back(std::move(t));
        }
    } catch (const json::exception& e) {
        PERCEPT_THROW("not a track stream line: {}", e.what());
    }
    return r;
}

TrackStreamWriter::TrackStreamWriter(const std::filesystem::path& file) : path_(file), out_(file) {
    if (!out_) PERCEPT_THROW("cannot write {}", file.string());
}

void TrackStreamWriter::Write(Stamp stamp_ns, const std::string& camera_id, const std::vector<Track>& tracks,
                              const std::vector<Track>& people) {
    out_ << TrackStreamLine(stamp_ns, camera_id, tracks, people) << '\n';
    if (!out_) PERCEPT_THROW("writing {} failed", path_.string());
    ++lines_;
}

void TrackStreamWriter::Close() {
    out_.flush();
    if (!out_) PERCEPT_THROW("writing {} failed", path_.string());
}

}  // namespace percept::io
