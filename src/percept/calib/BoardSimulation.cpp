#include "percept/calib/BoardSimulation.hpp"

#include "percept/calib/NetworkCalibration.hpp"
#include "percept/core/Error.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace percept::calib {
namespace {

constexpr int kTexturePx = 48;  // texture pixels per square

// Low-frequency background, as a wall or a room would give: a product of a sine along x and a
// cosine along y (tabulated per column and row) and a gradient.
struct Background {
    Background(int width, int height, std::uint64_t salt) : x(static_cast<std::size_t>(width)), y(static_cast<std::size_t>(height)) {
        const double a = 0.002 + 0.001 * static_cast<double>(salt % 7), phase = 0.3 * static_cast<double>(salt % 5);
        for (int u = 0; u < width; ++u) x[static_cast<std::size_t>(u)] = 40 * std::sin(a * u + phase);
        for (int v = 0; v < height; ++v) y[static_cast<std::size_t>(v)] = std::cos(0.7 * a * v);
    }
    double operator()(int u, int v) const { return 120 + x[static_cast<std::size_t>(u)] * y[static_cast<std::size_t>(v)] + 0.03 * v; }
    std::vector<double> x, y;
};

}  // namespace

const Intrinsics& BoardImager(const CameraInfo& camera) {
    PERCEPT_ENSURE(camera.color || camera.depth, "camera '{}' has no imager", camera.id);
    return camera.has_color && camera.color ? *camera.color : *camera.depth;
}

Isometry3d BoardImagerPose(const CameraInfo& camera) {
    return camera.has_color && camera.color ? camera.T_world_cam * camera.T_cam_color : camera.T_world_cam;
}

Image<std::uint8_t> RenderBoardView(const BoardSpec& board, const Intrinsics& k, const Isometry3d& T_cam_board,
                                    Rng& rng, const BoardRenderOptions& options) {
    const Image<std::uint8_t> texture = DrawBoard(board, kTexturePx);
    const Background background(k.width(), k.height(), rng.Next());
    Image<std::uint8_t> out(k.width(), k.height(), 1);
    const Eigen::Matrix3d R = T_cam_board.linear();
    const Eigen::Vector3d t = T_cam_board.translation();
    const Eigen::Vector3d normal = R.col(2);
    const double plane = normal.dot(t);

    // The board's bounding box in the image, from points along its outer edge (margin included).
    const double w = (board.squares_x + 2) * board.square_m, h = (board.squares_y + 2) * board.square_m;
    double u0 = k.width(), v0 = k.height(), u1 = -1, v1 = -1;
    for (int i = 0; i <= 40; ++i) {
        const double s = i / 40.0;
        for (const Eigen::Vector2d& q : {Eigen::Vector2d(s * w, 0), Eigen::Vector2d(s * w, h),
                                         Eigen::Vector2d(0, s * h), Eigen::Vector2d(w, s * h)}) {
            const Eigen::Vector3d p = T_cam_board * Eigen::Vector3d(q.x() - board.square_m, q.y() - board.square_m, 0);
            if (p.z() <= 0.01) continue;
            const Eigen::Vector2d px = k.Project(p);
            u0 = std::min(u0, px.x());
            v0 = std::min(v0, px.y());
            u1 = std::max(u1, px.x());
            v1 = std::max(v1, px.y());
        }
    }
    const int x0 = std::max(0, static_cast<int>(std::floor(u0)) - 2), x1 = std::min(k.width() - 1, static_cast<int>(std::ceil(u1)) + 2);
    const int y0 = std::max(0, static_cast<int>(std::floor(v0)) - 2), y1 = std::min(k.height() - 1, static_cast<int>(std::ceil(v1)) + 2);
    const int n = std::max(1, options.supersample);
    const double scale = options.white - options.black;
    for (int y = 0; y < k.height(); ++y) {
        for (int x = 0; x < k.width(); ++x) {
            double value = 0;
            if (x >= x0 && x <= x1 && y >= y0 && y <= y1) {
                double sum = 0;
                for (int sy = 0; sy < n; ++sy) {
                    for (int sx = 0; sx < n; ++sx) {
                        const Eigen::Vector2d pixel(x - 0.5 + (sx + 0.5) / n, y - 0.5 + (sy + 0.5) / n);
                        const Eigen::Vector2d m = k.Normalize(pixel);
                        const Eigen::Vector3d ray(m.x(), m.y(), 1.0);
                        const double denom = normal.dot(ray);
                        double sample = background(x, y);
                        if (std::abs(denom) > 1e-9 && plane / denom > 0) {
                            const Eigen::Vector3d b = R.transpose() * (ray * (plane / denom) - t);
                            const double tu = (b.x() / board.square_m + 1.0) * kTexturePx;
                            const double tv = (b.y() / board.square_m + 1.0) * kTexturePx;
                            if (tu >= 0 && tv >= 0 && tu < texture.width() && tv < texture.height()) {
                                // The printed side faces away from the board's z axis; the back
                                // is plain.
                                sample = denom > 0 ? options.black + scale * texture(static_cast<int>(tu), static_cast<int>(tv)) / 255.0
                                                   : 0.5 * (options.black + options.white);
                            }
                        }
                        sum += sample;
                    }
                }
                value = sum / (n * n);
            } else {
                value = background(x, y);
            }
            value += options.noise_sigma * rng.QuickGaussian();
            out(x, y) = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
        }
    }
    return out;
}

DepthImage RenderBoardDepth(const BoardSpec& board, const Intrinsics& k, const Isometry3d& T_cam_board) {
    DepthImage out(k.width(), k.height(), 1, 0);
    const Eigen::Matrix3d R = T_cam_board.linear();
    const Eigen::Vector3d t = T_cam_board.translation();
    const Eigen::Vector3d normal = R.col(2);
    const double plane = normal.dot(t);
    for (int y = 0; y < k.height(); ++y) {
        for (int x = 0; x < k.width(); ++x) {
            const Eigen::Vector2d m = k.Normalize(Eigen::Vector2d(x, y));
            const Eigen::Vector3d ray(m.x(), m.y(), 1.0);
            const double denom = normal.dot(ray);
            if (std::abs(denom) < 1e-9 || plane / denom <= 0) continue;
            const Eigen::Vector3d hit = ray * (plane / denom);
            const Eigen::Vector3d b = R.transpose() * (hit - t);
            if (b.x() < -board.square_m || b.y() < -board.square_m || b.x() > board.WidthM() + board.square_m ||
                b.y() > board.HeightM() + board.square_m) {
                continue;
            }
            out(x, y) = static_cast<std::uint16_t>(std::clamp(std::lround(hit.z() * 1000.0), 0L, 65535L));
        }
    }
    return out;
}

void AddFloorDepth(const Intrinsics& k, const Isometry3d& T_world_cam, DepthImage& depth) {
    PERCEPT_ENSURE(depth.width() == k.width() && depth.height() == k.height(), "depth image {}x{} for a {}x{} camera",
                   depth.width(), depth.height(), k.width(), k.height());
    const Eigen::Vector3d up = T_world_cam.linear().row(2).transpose();  // world z in the camera
    const double height = T_world_cam.translation().z();
    for (int y = 0; y < k.height(); ++y) {
        for (int x = 0; x < k.width(); ++x) {
            if (depth(x, y) != 0) continue;
            const Eigen::Vector2d m = k.Normalize(Eigen::Vector2d(x, y));
            const Eigen::Vector3d ray(m.x(), m.y(), 1.0);
            const double down = -up.dot(ray);  // how fast the ray descends per unit of z
            if (down <= 1e-6) continue;
            const double z = height / down;
            if (z * ray.norm() > 8.0) continue;
            depth(x, y) = static_cast<std::uint16_t>(std::lround(z * 1000.0));
        }
    }
}

bool BoardVisible(const BoardSpec& board, const Intrinsics& k, const Isometry3d& T_cam_board, double max_angle_deg,
                  double min_square_px) {
    const Eigen::Vector3d centre = T_cam_board * Eigen::Vector3d(board.WidthM() / 2, board.HeightM() / 2, 0);
    const Eigen::Vector3d into = T_cam_board.linear().col(2);
    if (centre.z() <= 0.1 || into.dot(centre.normalized()) < std::cos(max_angle_deg * M_PI / 180.0)) return false;
    const double margin = 10;
    std::vector<Eigen::Vector2d> px;
    for (int id = 0; id < board.CornerCount(); ++id) {
        const Eigen::Vector3d p = T_cam_board * board.Corner(id);
        if (p.z() <= 0.1) return false;
        px.push_back(k.Project(p));
        if (px.back().x() < margin || px.back().y() < margin || px.back().x() > k.width() - 1 - margin ||
            px.back().y() > k.height() - 1 - margin) {
            return false;
        }
    }
    // The outer margin (quiet zone) must be in the image too.
    for (const Eigen::Vector3d& q : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(board.WidthM(), 0, 0),
                                     Eigen::Vector3d(0, board.HeightM(), 0), Eigen::Vector3d(board.WidthM(), board.HeightM(), 0)}) {
        const Eigen::Vector3d p = T_cam_board * q;
        if (p.z() <= 0.1 || !k.Contains(k.Project(p))) return false;
    }
    const int nx = board.InnerCornersX();
    double spacing = 1e9;
    for (int id = 0; id + 1 < board.CornerCount(); ++id) {
        if (id % nx != nx - 1) spacing = std::min(spacing, (px[static_cast<std::size_t>(id + 1)] - px[static_cast<std::size_t>(id)]).norm());
        if (id + nx < board.CornerCount()) spacing = std::min(spacing, (px[static_cast<std::size_t>(id + nx)] - px[static_cast<std::size_t>(id)]).norm());
    }
    return spacing >= min_square_px;
}

std::vector<Isometry3d> SweepBoard(const Intrinsics& k, const BoardSpec& board, int count, std::uint64_t seed) {
    board.Validate();
    Rng rng(SubSeed(seed, 0x5EE9));
    std::vector<Isometry3d> out;
    int attempts = 0;
    while (static_cast<int>(out.size()) < count) {
        PERCEPT_ENSURE(++attempts < 1000 * count, "only {} of {} board views fit the {} image", out.size(), count,
                       k.ToString());
        const double fill = rng.Uniform(0.25, 0.6);
        const double z = k.fx() * board.WidthM() / (fill * k.width());
        const Eigen::Vector2d pixel(rng.Uniform(0.15, 0.85) * k.width(), rng.Uniform(0.15, 0.85) * k.height());
        const Eigen::Vector3d centre = k.Unproject(pixel, z);
        const double tilt = rng.Uniform(0, 45) * M_PI / 180, direction = rng.Uniform(0, 2 * M_PI);
        Isometry3d T = Isometry3d::Identity();
        T.linear() = (Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(direction), std::sin(direction), 0)) *
                      Eigen::AngleAxisd(rng.Uniform(-30, 30) * M_PI / 180, Eigen::Vector3d::UnitZ()))
                         .toRotationMatrix();
        T.translation() = centre - T.linear() * Eigen::Vector3d(board.WidthM() / 2, board.HeightM() / 2, 0);
        if (BoardVisible(board, k, T)) out.push_back(T);
    }
    return out;
}

std::vector<BoardPlacement> PlaceBoards(const NetworkInfo& network, const BoardSpec& board, int count,
                                        std::uint64_t seed) {
    board.Validate();
    std::vector<const CameraInfo*> cams;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
    for (const auto& c : network.cameras) {
        if (c.mount != Mount::kFixed) continue;
        cams.push_back(&c);
        lo = lo.cwiseMin(c.T_world_cam.translation());
        hi = hi.cwiseMax(c.T_world_cam.translation());
        // Where the camera looks: its optical axis at the floor (or 4 m out).
        const Eigen::Vector3d axis = c.T_world_cam.linear().col(2);
        const double reach = axis.z() < -0.05 ? std::min(4.0, c.T_world_cam.translation().z() / -axis.z()) : 4.0;
        const Eigen::Vector3d seen = c.T_world_cam.translation() + reach * axis;
        lo = lo.cwiseMin(seen);
        hi = hi.cwiseMax(seen);
    }
    PERCEPT_ENSURE(cams.size() >= 2, "board placements need at least two fixed cameras");
    Rng rng(SubSeed(seed, 0xB0A4D));
    auto seen_by = [&](const Isometry3d& T_world_board) {
        int n = 0;
        for (const auto* c : cams) {
            n += BoardVisible(board, BoardImager(*c), BoardImagerPose(*c).inverse() * T_world_board) ? 1 : 0;
        }
        return n;
    };
    const Eigen::Vector3d centre_offset(board.WidthM() / 2, board.HeightM() / 2, 0);
    std::vector<BoardPlacement> out;

    // The floor board: the spot seen by the most cameras, on a grid over the cameras' extent.
    BoardPlacement floor;
    floor.on_floor = true;
    int best = -1;
    for (int i = 0; i <= 20; ++i) {
        for (int j = 0; j <= 20; ++j) {
            for (int yaw = 0; yaw < 4; ++yaw) {
                const Eigen::Vector3d c(lo.x() + (hi.x() - lo.x()) * i / 20.0, lo.y() + (hi.y() - lo.y()) * j / 20.0, 0);
                // World from board: z up means board z down; yaw about world z.
                Isometry3d T = Isometry3d::Identity();
                T.linear() = Eigen::AngleAxisd(yaw * M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                             FloorBoardToWorld().inverse().linear();
                T.translation() = c - T.linear() * centre_offset;
                const int n = seen_by(T);
                if (n > best) {
                    best = n;
                    floor.T_world_board = T;
                }
            }
        }
    }
    PERCEPT_ENSURE(best >= 1, "no camera sees the floor well enough for a board laid on it");
    out.push_back(floor);

    // Placements go round the pairs of cameras in turn (a person walking the board from one
    // pair to the next); a pair that cannot share a view after many tries is left out.
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t i = 0; i < cams.size(); ++i) {
        for (std::size_t j = i + 1; j < cams.size(); ++j) pairs.emplace_back(i, j);
    }
    std::vector<int> failures(pairs.size(), 0);
    constexpr int kTriesPerPair = 400;
    std::size_t turn = 0;
    while (static_cast<int>(out.size()) < count) {
        std::size_t pair = turn++ % pairs.size();
        if (failures[pair] >= kTriesPerPair) {
            PERCEPT_ENSURE(std::any_of(failures.begin(), failures.end(), [](int f) { return f < kTriesPerPair; }),
                           "only {} of {} board placements are seen by two cameras", out.size(), count);
            continue;
        }
        const auto [a, b] = pairs[pair];
        const Eigen::Vector3d p(rng.Uniform(lo.x(), hi.x()), rng.Uniform(lo.y(), hi.y()), rng.Uniform(0.7, 1.9));
        const Eigen::Vector3d ca = BoardImagerPose(*cams[a]).translation(), cb = BoardImagerPose(*cams[b]).translation();
        Eigen::Vector3d towards = ((ca - p).normalized() + (cb - p).normalized()).normalized();
        // Extra tilt up to 25 degrees about a random horizontal axis, roll up to 30 degrees.
        const Eigen::Vector3d axis = Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1)).normalized();
        towards = Eigen::AngleAxisd(rng.Uniform(-25, 25) * M_PI / 180, axis) * towards;
        const Eigen::Vector3d z = -towards;  // into the board
        Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(z);
        if (x.norm() < 0.2) {
            ++failures[pair];
            --turn;
            continue;
        }
        x.normalize();
        x = Eigen::AngleAxisd(rng.Uniform(-30, 30) * M_PI / 180, z) * x;
        const Eigen::Vector3d y = z.cross(x);
        Isometry3d T = Isometry3d::Identity();
        T.linear().col(0) = x;
        T.linear().col(1) = y;
        T.linear().col(2) = z;
        T.translation() = p - T.linear() * centre_offset;
        if (seen_by(T) >= 2) {
            out.push_back({T, false});
            failures[pair] = 0;
        } else {
            ++failures[pair];
            --turn;  // the same pair again
        }
    }
    return out;
}

}  // namespace percept::calib
