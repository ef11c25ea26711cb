#include "percept/core/Error.hpp"
#include "percept/io/Recording.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace percept::io {

std::string GroundTruthToJson(const GroundTruthFrame& truth) {
    nlohmann::json j;
    j["stamp_ns"] = truth.stamp_ns;
    j["people"] = nlohmann::json::array();
    for (const PersonTruth& p : truth.people) {
        nlohmann::json person;
        person["id"] = p.id;
        person["name"] = p.name;
        person["fallen"] = p.fallen;
        person["position"] = {p.position.x(), p.position.y()};
        nlohmann::json joints = nlohmann::json::object();
        for (int i = 0; i < kNumJoints; ++i) {
            const Joint3D& joint = p.skeleton.joints[i];
            if (!joint.valid) continue;
            joints[std::string(JointName(static_cast<Joint>(i)))] = {
                joint.position.x(), joint.position.y(), joint.position.z()};
        }
        person["joints"] = std::move(joints);
        j["people"].push_back(std::move(person));
    }
    return j.dump();
}

GroundTruthFrame GroundTruthFromJson(const std::string& line, const std::string& where) {
    try {
        const nlohmann::json j = nlohmann::json::parse(line);
        GroundTruthFrame truth;
        truth.stamp_ns = j.at("stamp_ns").get<Stamp>();
        for (const auto& person : j.at("people")) {
            PersonTruth p;
            p.id = person.at("id").get<std::int64_t>();
            p.name = person.value("name", "");
            p.fallen = person.value("fallen", false);
            if (person.contains("position")) {
                const auto& xy = person.at("position");
                if (!xy.is_array() || xy.size() != 2) PERCEPT_THROW("{}: position must be [x, y]", where);
                p.position = {xy[0].get<double>(), xy[1].get<double>(), 0.0};
            }
            for (const auto& [name, xyz] : person.at("joints").items()) {
                const auto joint = JointFromName(name);
                if (!joint) PERCEPT_THROW("{}: unknown joint '{}'", where, name);
                if (!xyz.is_array() || xyz.size() != 3) {
                    PERCEPT_THROW("{}: joint '{}' must be [x, y, z]", where, name);
                }
                Joint3D& out = p.skeleton[*joint];
                out.position = {xyz[0].get<double>(), xyz[1].get<double>(), xyz[2].get<double>()};
                if (!out.position.allFinite()) {
                    PERCEPT_THROW("{}: joint '{}' is not finite", where, name);
                }
                out.valid = true;
                out.confidence = 1.0f;
                out.covariance.setZero();
            }
            truth.people.push_back(std::move(p));
        }
        return truth;
    } catch (const nlohmann::json::exception& e) {
        PERCEPT_THROW("{}: malformed ground truth line: {}", where, e.what());
    }
}

std::string CameraTruthToJson(const CameraTruthFrame& t) {
    nlohmann::json j;
    j["index"] = t.index;
    j["stamp_ns"] = t.stamp_ns;
    j["true_ns"] = t.true_ns;
    j["people"] = nlohmann::json::array();
    for (const PersonProjection& p : t.people) {
        nlohmann::json person;
        person["id"] = p.id;
        person["fallen"] = p.fallen;
        person["pixels"] = p.pixels;
        person["bbox"] = p.bbox;
        nlohmann::json joints = nlohmann::json::object();
        for (int i = 0; i < kNumJoints; ++i) {
            const JointProjection& jp = p.joints[i];
            if (jp.state == JointProjection::kOutside) continue;
            // Pixels to 0.01 px, depth to 0.1 mm: enough for any evaluation, half the bytes.
            joints[std::string(JointName(static_cast<Joint>(i)))] = {
                std::round(jp.pixel.x() * 100) / 100, std::round(jp.pixel.y() * 100) / 100,
                std::round(jp.depth_m * 1e4) / 1e4, static_cast<int>(jp.state)};
        }
        person["joints"] = std::move(joints);
        j["people"].push_back(std::move(person));
    }
    return j.dump();
}

CameraTruthFrame CameraTruthFromJson(const std::string& line, const std::string& where) {
    try {
        const nlohmann::json j = nlohmann::json::parse(line);
        CameraTruthFrame t;
        t.index = j.at("index").get<std::int64_t>();
        t.stamp_ns = j.at("stamp_ns").get<Stamp>();
        t.true_ns = j.at("true_ns").get<Stamp>();
        for (const auto& person : j.at("people")) {
            PersonProjection p;
            p.id = person.at("id").get<std::int64_t>();
            p.fallen = person.value("fallen", false);
            p.pixels = person.value("pixels", 0);
            p.bbox = person.at("bbox").get<std::array<int, 4>>();
            for (const auto& [name, v] : person.at("joints").items()) {
                const auto joint = JointFromName(name);
                if (!joint) PERCEPT_THROW("{}: unknown joint '{}'", where, name);
                if (!v.is_array() || v.size() != 4) {
                    PERCEPT_THROW("{}: joint '{}' must be [u, v, depth, state]", where, name);
                }
                JointProjection& jp = p.joints[Index(*joint)];
                jp.pixel = {v[0].get<double>(), v[1].get<double>()};
                jp.depth_m = v[2].get<double>();
                const int state = v[3].get<int>();
                if (state < 0 || state > 2) PERCEPT_THROW("{}: joint '{}' has state {}", where, name, state);
                jp.state = static_cast<JointProjection::State>(state);
            }
            t.people.push_back(std::move(p));
        }
        return t;
    } catch (const nlohmann::json::exception& e) {
        PERCEPT_THROW("{}: malformed camera ground truth line: {}", where, e.what());
    }
}

}  // namespace percept::io
