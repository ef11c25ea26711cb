#include "percept/core/Transform.hpp"

#include "percept/core/Error.hpp"

namespace percept {

Isometry3d MakeTransform(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation) {
    PERCEPT_ENSURE(translation.allFinite() && rotation.coeffs().allFinite(),
                   "transform has non-finite values");
    PERCEPT_ENSURE(rotation.norm() > 1e-9, "rotation quaternion has zero norm");
    Isometry3d t = Isometry3d::Identity();
    t.linear() = rotation.normalized().toRotationMatrix();
    t.translation() = translation;
    return t;
}

bool IsRotation(const Eigen::Matrix3d& r, double tolerance) {
    if (!r.allFinite()) return false;
    const double orthogonality =
        (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    return orthogonality <= tolerance && std::abs(r.determinant() - 1.0) <= tolerance;
}

Isometry3d TransformFromMatrix(const Eigen::Matrix4d& m, double tolerance) {
    PERCEPT_ENSURE(m.allFinite(), "transform matrix has non-finite values");
    PERCEPT_ENSURE(IsRotation(m.topLeftCorner<3, 3>(), tolerance),
                   "transform rotation is not orthonormal with determinant 1 (tolerance {})",
                   tolerance);
    PERCEPT_ENSURE((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() <= 1e-9,
                   "transform matrix last row must be 0 0 0 1");
    Isometry3d t = Isometry3d::Identity();
    // Re-orthonormalize so that accumulated rounding in a file does not propagate.
    t.linear() = Eigen::Quaterniond(m.topLeftCorner<3, 3>()).normalized().toRotationMatrix();
    t.translation() = m.topRightCorner<3, 1>();
    return t;
}

Isometry3d Interpolate(const Isometry3d& a, const Isometry3d& b, double s) {
    const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
    Isometry3d t = Isometry3d::Identity();
    t.linear() = qa.slerp(s, qb).toRotationMatrix();
    t.translation() = (1 - s) * a.translation() + s * b.translation();
    return t;
}

double RotationDistance(const Isometry3d& a, const Isometry3d& b) {
    return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

double TranslationDistance(const Isometry3d& a, const Isometry3d& b) {
    return (a.translation() - b.translation()).norm();
}

Isometry3d PlanarPose(double x, double y, double yaw) {
    Isometry3d t = Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.translation() = Eigen::Vector3d(x, y, 0);
    return t;
}

}  // namespace percept
