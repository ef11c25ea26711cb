#include "percept/core/Skeleton.hpp"

#include <algorithm>

namespace percept {
namespace {

template <typename JointT>
int CountValidJoints(const std::array<JointT, kNumJoints>& joints) {
    return static_cast<int>(
        std::count_if(joints.begin(), joints.end(), [](const JointT& j) { return j.valid; }));
}

}  // namespace

int Skeleton2D::CountValid() const { return CountValidJoints(joints); }

void Skeleton2D::DeriveChest() {
    const Joint2D& l = (*this)[Joint::kLeftShoulder];
    const Joint2D& r = (*this)[Joint::kRightShoulder];
    Joint2D& chest = (*this)[Joint::kChest];
    chest = Joint2D{};
    if (!l.valid || !r.valid) return;
    chest.pixel = 0.5 * (l.pixel + r.pixel);
    chest.score = std::min(l.score, r.score);
    chest.valid = true;
}

int Skeleton3D::CountValid() const { return CountValidJoints(joints); }

void Skeleton3D::DeriveChest() {
    const Joint3D& l = (*this)[Joint::kLeftShoulder];
    const Joint3D& r = (*this)[Joint::kRightShoulder];
    Joint3D& chest = (*this)[Joint::kChest];
    chest = Joint3D{};
    if (!l.valid || !r.valid) return;
    chest.position = 0.5 * (l.position + r.position);
    chest.covariance = 0.25 * (l.covariance + r.covariance);
    chest.confidence = std::min(l.confidence, r.confidence);
    chest.valid = true;
}

Skeleton3D Skeleton3D::Transformed(const Isometry3d& T) const {
    Skeleton3D out = *this;
    const Eigen::Matrix3d R = T.linear();
    for (Joint3D& j : out.joints) {
        j.position = T * j.position;
        j.covariance = R * j.covariance * R.transpose();
    }
    return out;
}

int Skeleton2D::DropNonFiniteJoints() {
    int n = 0;
    for (Joint2D& j : joints)
        if (j.valid && !j.pixel.allFinite()) j.valid = false, ++n;
    return n;
}

int Skeleton3D::DropNonFiniteJoints(bool covariance_too) {
    int n = 0;
    for (Joint3D& j : joints)
        if (j.valid && !(j.position.allFinite() && (!covariance_too || j.covariance.allFinite()))) j.valid = false, ++n;
    return n;
}

std::optional<Eigen::Vector3d> Skeleton3D::MeanPosition(std::initializer_list<Joint> among) const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    auto add = [&](const Joint3D& j) {
        if (j.valid && j.position.allFinite()) {
            sum += j.position;
            ++n;
        }
    };
    if (among.size() == 0) {
        for (const Joint3D& j : joints) add(j);
    } else {
        for (const Joint j : among) add((*this)[j]);
    }
    if (n == 0) return std::nullopt;
    return Eigen::Vector3d(sum / n);
}

}  // namespace percept
