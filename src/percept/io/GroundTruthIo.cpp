#include "percept/core/Error.hpp"
#include "percept/io/Recording.hpp"

#include <nlohmann/json.hpp>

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

}  // namespace percept::io
