// 30 simulated minutes through the master: four cameras at 30 Hz, people coming and going
// (about 150 of them, up to 6 at once). The tracker's state and the process's resident memory
// must stay flat: tracks are removed after their timeout, lost ids forgotten after theirs.
// Synthetic skeletons (no rendering) so the 216,000 inputs run in well under a minute; label
// "long" (ctest -L long).
#include "percept/pipeline/Master.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <random>

namespace percept::pipeline {
namespace {

std::size_t ResidentBytes() {
    std::ifstream f("/proc/self/statm");
    std::size_t pages = 0, resident = 0;
    f >> pages >> resident;
    return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

struct Walker {
    double t_in, t_out;
    Eigen::Vector2d from, to;
    Eigen::Vector3d At(double t) const {
        const double a = std::clamp((t - t_in) / (t_out - t_in), 0.0, 1.0);
        const Eigen::Vector2d p = from + a * (to - from);
        return {p.x(), p.y(), 0};
    }
};

TEST(MasterMemory, StaysFlatOverThirtyMinutesOfPeopleComingAndGoing) {
    NetworkInfo net;
    for (int c = 0; c < 4; ++c) {
        CameraInfo cam;
        cam.id = "cam" + std::to_string(c);
        cam.depth = Intrinsics(512, 424, 365, 365, 256, 212);
        net.cameras.push_back(cam);
    }
    PipelineConfig config;
    Master master(net, config);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(0.5, 7.5), uy(0.5, 5.5), stay(5, 60);
    std::normal_distribution<double> noise(0, 0.02);
    std::vector<Walker> walkers;
    const double duration = 30 * 60;
    for (double t = 0; t < duration; t += 12) {  // a newcomer every 12 s on average
        const double in = t + std::uniform_real_distribution<double>(0, 12)(rng);
        walkers.push_back({in, in + stay(rng), {ux(rng), uy(rng)}, {ux(rng), uy(rng)}});
    }
    std::size_t rss_5min = 0, max_tracks = 0, max_lost = 0;
    const int frames = static_cast<int>(duration * 30);
    for (int f = 0; f < frames; ++f) {
        for (int c = 0; c < 4; ++c) {
            const double t = f / 30.0 + c * 0.008;
            NodeOutput out;
            out.camera_id = net.cameras[static_cast<std::size_t>(c)].id;
            out.stamp_ns = 1'000'000'000 + static_cast<Stamp>(t * 1e9);
            for (const Walker& w : walkers) {
                if (t < w.t_in || t > w.t_out) continue;
                Skeleton3D s;
                const Eigen::Vector3d base = w.At(t);
                for (int j = 0; j < kNumJoints; ++j) {
                    Joint3D& q = s.joints[static_cast<std::size_t>(j)];
                    q.position = base + Eigen::Vector3d(0.04 * (j % 3), 0.03 * (j % 2), 0.1 * j) +
                                 Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
                    q.covariance = 4e-4 * Eigen::Matrix3d::Identity();
                    q.valid = true;
                }
                out.skeletons.push_back(s);
            }
            master.Push(std::move(out));
        }
        max_tracks = std::max(max_tracks, master.tracker().size());
        max_lost = std::max(max_lost, master.tracker().lost_size());
        if (f == 5 * 60 * 30) rss_5min = ResidentBytes();
        if (f % (5 * 60 * 30) == 0)
            std::cout << "minute " << f / 1800 << ": resident " << ResidentBytes() / 1024 << " KiB, tracks "
                      << master.tracker().size() << ", remembered lost ids " << master.tracker().lost_size() << "\n";
    }
    master.Finish();
    const std::size_t rss_end = ResidentBytes();
    std::cout << walkers.size() << " people came and went; " << master.tracker().stats().tracks_created
              << " tracks created; at most " << max_tracks << " tracks and " << max_lost
              << " lost ids held; resident memory " << rss_5min / 1024 << " KiB at 5 min, " << rss_end / 1024
              << " KiB at 30 min\n";
    EXPECT_LE(max_tracks, 12u);  // at most 6 people at once, plus tentative tracks
    EXPECT_LE(max_lost, 20u);    // bounded by reacquire_timeout_s
    EXPECT_LT(rss_end, rss_5min + 1024 * 1024) << "resident memory grew by more than 1 MiB in 25 minutes";
}

}  // namespace
}  // namespace percept::pipeline
