#include "percept/pose/Triangulation.hpp"

#include "percept/core/Error.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace percept::pose {
namespace {

struct Prepared {
    Eigen::Matrix<double, 3, 4> P;  // world -> camera (normalized)
    Eigen::Vector2d n;              // undistorted normalized coordinates
    const Intrinsics* K;
    Eigen::Vector2d pixel;
    double score;
};

Eigen::Vector3d SolveDlt(const std::vector<Prepared>& obs, const std::vector<double>& w) {
    Eigen::MatrixXd A(2 * obs.size(), 4);
    for (std::size_t i = 0; i < obs.size(); ++i) {
        const auto& o = obs[i];
        A.row(2 * i) = w[i] * (o.n.x() * o.P.row(2) - o.P.row(0));
        A.row(2 * i + 1) = w[i] * (o.n.y() * o.P.row(2) - o.P.row(1));
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
    const Eigen::Vector4d X = svd.matrixV().col(3);
    if (std::abs(X(3)) < 1e-12) return Eigen::Vector3d::Constant(std::nan(""));
    return X.head<3>() / X(3);
}

// The pixel residual of an observation on the undistorted image plane, (f x/z - f n), and its
// Jacobian with respect to the world point.
bool Residual(const Prepared& o, const Eigen::Vector3d& X, Eigen::Vector2d& r, Eigen::Matrix<double, 2, 3>& J) {
    const Eigen::Vector3d pc = o.P.leftCols<3>() * X + o.P.col(3);
    const double z = pc.z();
    if (z <= 1e-6) return false;
    const double fx = o.K->fx(), fy = o.K->fy();
    r = {fx * (pc.x() / z - o.n.x()), fy * (pc.y() / z - o.n.y())};
    Eigen::Matrix<double, 2, 3> Jp;  // d(pixel)/d(p_cam), pinhole part
    Jp << fx / z, 0, -fx * pc.x() / (z * z), 0, fy / z, -fy * pc.y() / (z * z);
    J = Jp * o.P.leftCols<3>();
    return true;
}

double Sigma(const Prepared& o, const TriangulationConfig& c) {
    return c.pixel_sigma_px / std::clamp(o.score, 0.05, 1.0);
}

// Gauss-Newton on the reprojection error (in pixels of the undistorted image plane), each
// observation weighted by 1 / sigma^2 and the Cauchy weight 1 / (1 + (|r| / c)^2) of its
// residual (iteratively reweighted): the maximum-likelihood point for Gaussian pixel noise, with
// a mismatched view's influence bounded. The DLT only starts it.
Eigen::Vector3d RefineGaussNewton(const std::vector<Prepared>& obs, Eigen::Vector3d X, const TriangulationConfig& c) {
    for (int it = 0; it < std::max(1, c.iterations); ++it) {
        Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
        Eigen::Vector3d g = Eigen::Vector3d::Zero();
        for (const auto& o : obs) {
            Eigen::Vector2d r;
            Eigen::Matrix<double, 2, 3> J;
            if (!Residual(o, X, r, J)) return X;  // behind a camera: the caller rejects it
            const double e = r.norm() / c.cauchy_scale_px;
            const double w = 1.0 / (1.0 + e * e) / (Sigma(o, c) * Sigma(o, c));
            H += w * J.transpose() * J;
            g += w * J.transpose() * r;
        }
        const Eigen::Vector3d step = H.ldlt().solve(-g);
        if (!step.allFinite()) return X;
        X += step;
        if (step.norm() < 1e-7) break;
    }
    return X;
}

}  // namespace

std::optional<TriangulatedPoint> TriangulatePoint(const std::vector<CalibratedView>& views,
                                                  const std::vector<Observation>& observations,
                                                  const TriangulationConfig& c) {
    std::vector<Prepared> obs;
    for (const auto& o : observations) {
        PERCEPT_ENSURE(o.view >= 0 && o.view < static_cast<int>(views.size()),
                       "triangulation: observation of view {} but there are {} views", o.view, views.size());
        if (!(o.score > 0) || !o.pixel.allFinite()) continue;
        const auto& v = views[o.view];
        const Isometry3d T_cam_world = v.T_world_cam.inverse();
        Prepared p;
        p.P.leftCols<3>() = T_cam_world.linear();
        p.P.col(3) = T_cam_world.translation();
        p.n = v.intrinsics.Normalize(o.pixel);
        p.K = &v.intrinsics;
        p.pixel = o.pixel;
        p.score = o.score;
        obs.push_back(p);
    }
    if (static_cast<int>(obs.size()) < std::max(2, c.min_views)) return std::nullopt;

    std::vector<double> w(obs.size());
    for (std::size_t i = 0; i < obs.size(); ++i) w[i] = obs[i].score;
    Eigen::Vector3d X = SolveDlt(obs, w);
    std::vector<double> err(obs.size());
    auto reproject = [&](const Eigen::Vector3d& p) {
        bool in_front = true;
        for (std::size_t i = 0; i < obs.size(); ++i) {
            const Eigen::Vector3d pc = obs[i].P.leftCols<3>() * p + obs[i].P.col(3);
            if (pc.z() <= 0) {
                in_front = false;
                err[i] = 1e9;
                continue;
            }
            err[i] = (obs[i].K->Project(pc) - obs[i].pixel).norm();
        }
        return in_front;
    };
    for (int it = 0; it < c.iterations && X.allFinite(); ++it) {
        reproject(X);
        for (std::size_t i = 0; i < obs.size(); ++i) {
            const Eigen::Vector3d pc = obs[i].P.leftCols<3>() * X + obs[i].P.col(3);
            const double depth = std::max(std::abs(pc.z()), 1e-3);
            const double e = err[i] / c.cauchy_scale_px;
            // Dividing by depth turns the algebraic DLT residual into an image-plane one.
            w[i] = obs[i].score / (1.0 + e * e) / depth;
        }
        X = SolveDlt(obs, w);
    }
    if (!X.allFinite()) return std::nullopt;
    X = RefineGaussNewton(obs, X, c);
    if (!X.allFinite()) return std::nullopt;
    reproject(X);
    std::vector<Prepared> kept;
    for (std::size_t i = 0; i < obs.size(); ++i)
        if (err[i] <= c.max_error_px) kept.push_back(obs[i]);
    if (static_cast<int>(kept.size()) < std::max(2, c.min_views)) return std::nullopt;
    if (kept.size() != obs.size()) {
        obs = kept;
        w.assign(obs.size(), 0);
        for (std::size_t i = 0; i < obs.size(); ++i) w[i] = obs[i].score;
        X = SolveDlt(obs, w);
        if (X.allFinite()) X = RefineGaussNewton(obs, X, c);
        err.resize(obs.size());
        if (!X.allFinite()) return std::nullopt;
    }
    if (!reproject(X)) return std::nullopt;

    TriangulatedPoint out;
    out.position = X;
    Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
    double sq = 0, score = 0;
    for (std::size_t i = 0; i < obs.size(); ++i) {
        Eigen::Vector2d r;
        Eigen::Matrix<double, 2, 3> J;
        if (!Residual(obs[i], X, r, J)) return std::nullopt;
        const double sigma = Sigma(obs[i], c);
        info += J.transpose() * J / (sigma * sigma);
        sq += err[i] * err[i];
        score += obs[i].score;
    }
    out.mean_score = score / double(obs.size());
    out.covariance = info.inverse();
    if (!out.covariance.allFinite()) return std::nullopt;
    out.rms_error_px = std::sqrt(sq / obs.size());
    out.views_used = static_cast<int>(obs.size());
    return out;
}

Skeleton3D TriangulateSkeleton(const std::vector<CalibratedView>& views,
                               const std::vector<Skeleton2D>& skeletons, const TriangulationConfig& c) {
    PERCEPT_ENSURE(views.size() == skeletons.size(),
                   "triangulation: {} views but {} skeletons (one per view, empty where unseen)",
                   views.size(), skeletons.size());
    Skeleton3D out;
    float score = 0;
    int seen = 0;
    for (const auto& s : skeletons)
        if (s.CountValid() > 0) score += s.score, ++seen;
    out.score = seen ? score / seen : 0.f;
    for (int j = 0; j < kNumCocoJoints; ++j) {
        std::vector<Observation> obs;
        for (std::size_t v = 0; v < skeletons.size(); ++v) {
            const Joint2D& jt = skeletons[v].joints[j];
            if (!jt.valid) continue;
            obs.push_back({static_cast<int>(v), jt.pixel, jt.score});
        }
        const auto p = TriangulatePoint(views, obs, c);
        if (!p) continue;
        Joint3D& o = out.joints[j];
        o.position = p->position;
        o.covariance = p->covariance;
        o.confidence = static_cast<float>(p->mean_score);  // of the views kept, not the dropped ones
        o.valid = true;
    }
    out.DeriveChest();
    return out;
}

}  // namespace percept::pose
