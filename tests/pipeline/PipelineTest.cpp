// The main job end to end on the simulated office: camera nodes, master, tracker.
#include "percept/core/Error.hpp"
#include "percept/eval/SimSource.hpp"
#include "percept/pipeline/Pipeline.hpp"
#include "percept/sim/Simulator.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <iostream>
#include <set>

namespace percept::pipeline {
namespace {
using eval::SimSource;

sim::Simulator Office(double seconds) {
    sim::Scenario s = sim::LoadScenario(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/scenarios/office-4cam.yaml");
    s.duration_s = seconds;
    sim::SimOptions o;
    o.labels = false;
    return sim::Simulator(std::move(s), o);
}

// Every track's id and joints, to compare runs.
std::string Fingerprint(const Master& m) {
    std::string s;
    for (const Track& t : m.Tracks()) {
        s += std::to_string(t.id) + ":";
        for (const Joint3D& j : t.skeleton->joints)
            if (j.valid) s += std::to_string(j.position.x()) + "," + std::to_string(j.position.y()) + ";";
    }
    return s;
}

TEST(Pipeline, TracksTheThreePeopleAndThreadedRunsEqualDeterministicOnes) {
    std::string prints[2];
    for (int threaded = 0; threaded < 2; ++threaded) {
        sim::Simulator sim = Office(3.0);
        SimSource source(sim);
        PipelineConfig config;
        config.deterministic = threaded == 0;
        Master master(sim.network(), config);
        const RunStats run = RunPipeline(source, config, master);
        EXPECT_EQ(run.frames, sim.FrameCount());
        EXPECT_EQ(run.failed_frames, 0u);
        EXPECT_EQ(run.master.processed, run.frames);
        EXPECT_EQ(run.master.late, 0u);
        ASSERT_EQ(run.nodes.size(), 4u);
        for (const NodeStats& n : run.nodes) EXPECT_GT(n.people_3d, 0u);
        // Three people in the room, each tracked, each within 10 cm (chest) of the truth.
        const auto tracks = master.Tracks();
        const auto truth = sim.TruthAt(ToSeconds(master.tracker().newest_ns() - sim::kEpochNs));
        EXPECT_EQ(tracks.size(), 3u);
        for (const PersonTruth& p : truth.people) {
            double best = 1e9;
            for (const Track& t : tracks)
                best = std::min(best, ((*t.skeleton)[Joint::kChest].position - p.skeleton[Joint::kChest].position).norm());
            EXPECT_LT(best, 0.10) << p.name;
        }
        prints[threaded] = Fingerprint(master);
    }
    EXPECT_EQ(prints[0], prints[1]);
}

// Two of three people leave for 15-20 s and come back under new track ids; the simulated faces
// the nodes send must give each returning person their first identity, and nobody another's.
TEST(Pipeline, PeopleWhoLeaveAndComeBackGetTheirIdentityBack) {
    sim::Scenario scenario =
        sim::LoadScenario(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/scenarios/office-return.yaml");
    sim::SimOptions so;
    so.labels = false;
    sim::Simulator sim(std::move(scenario), so);
    SimSource source(sim);
    PipelineConfig config;
    config.people_detection = false;  // not needed here; halves the run
    std::map<std::int64_t, std::set<std::int64_t>> stable_of_person, person_of_stable, tracks_of_person;
    const Master* master_ptr = nullptr;
    Master master(sim.network(), config, [&](const NodeOutput&, const track::SkeletonTracker& tracker) {
        const auto truth = sim.TruthAt(ToSeconds(tracker.newest_ns() - sim::kEpochNs));
        for (const Track& t : master_ptr->Tracks()) {
            const PersonTruth* who = nullptr;
            double best = 0.3;
            for (const PersonTruth& p : truth.people)
                if (const double d = ((*t.skeleton)[Joint::kChest].position - p.skeleton[Joint::kChest].position).norm();
                    (*t.skeleton)[Joint::kChest].valid && d < best)
                    best = d, who = &p;
            if (!who) continue;
            tracks_of_person[who->id].insert(t.id);
            if (t.stable_id < 0) continue;
            stable_of_person[who->id].insert(t.stable_id);
            person_of_stable[t.stable_id].insert(who->id);
        }
    });
    master_ptr = &master;
    RunPipeline(source, config, master);
    for (const auto& [stable, people] : person_of_stable) EXPECT_EQ(people.size(), 1u) << "identity " << stable;
    for (const std::int64_t person : {1, 2, 3}) {
        EXPECT_EQ(stable_of_person[person].size(), 1u) << "person " << person;
    }
    for (const std::int64_t person : {1, 2}) EXPECT_GE(tracks_of_person[person].size(), 2u) << "person " << person;
    EXPECT_GT(master.face_reid()->stats().assigned, 0u);
    EXPECT_GE(master.face_reid()->stats().tracks_ended, 2u);
}

// Cameras 2 and 3 without depth: their 2D skeletons are triangulated by the master.
class WithoutDepth final : public FrameSource {
public:
    WithoutDepth(sim::Simulator& sim, std::set<std::size_t> rgb_only) : inner_(sim), network_(sim.network()) {
        for (std::size_t i : rgb_only) network_.cameras[i].has_depth = false;
    }
    const NetworkInfo& network() const override { return network_; }
    std::optional<Ticket> Next() override { return inner_.Next(); }
    void Load(Ticket& t, SourceFrame& out) const override {
        inner_.Load(t, out);
        if (!network_.cameras[t.camera].has_depth) out.frame.depth = {};
    }
    std::size_t FrameCount() const override { return inner_.FrameCount(); }

private:
    SimSource inner_;
    NetworkInfo network_;
};

TEST(Pipeline, CamerasWithoutDepthJoinThroughTriangulation) {
    std::size_t identified_with_depth = 0;  // the first run: every camera with depth
    for (const auto& rgb_only : {std::set<std::size_t>{}, std::set<std::size_t>{2, 3}, std::set<std::size_t>{0, 1, 2, 3}}) {
        sim::Simulator sim = Office(3.0);
        WithoutDepth source(sim, rgb_only);
        PipelineConfig config;
        config.deterministic = true;
        Master master(source.network(), config);
        const RunStats run = RunPipeline(source, config, master);
        const auto tracks = master.Tracks();
        // Faces arrive from every camera, as rays from those without depth, and find their tracks
        // as well as the cameras with depth make them.
        const auto& f = master.face_reid()->stats();
        std::size_t identified = 0;
        for (const Track& t : tracks) identified += t.stable_id >= 0;
        std::cout << rgb_only.size() << " cameras without depth: " << f.faces << " faces, " << f.assigned
                  << " assigned, " << f.ambiguous << " ambiguous, " << identified << " of " << tracks.size()
                  << " tracks identified\n";
        EXPECT_GT(f.faces, 0u);
        EXPECT_GT(f.assigned, 0.8 * double(f.faces));
        if (rgb_only.empty()) {
            identified_with_depth = identified;
            EXPECT_GE(identified, 2u);
            continue;
        }
        EXPECT_EQ(identified, identified_with_depth);
        EXPECT_GT(run.master.triangulated, 100u);
        for (std::size_t i : rgb_only) EXPECT_EQ(run.nodes[i].people_3d, 0u);  // 2D only
        const auto truth = sim.TruthAt(ToSeconds(master.tracker().newest_ns() - sim::kEpochNs));
        EXPECT_EQ(tracks.size(), 3u) << rgb_only.size() << " cameras without depth";
        for (const PersonTruth& p : truth.people) {
            double best = 1e9;
            for (const Track& t : tracks)
                best = std::min(best, ((*t.skeleton)[Joint::kChest].position - p.skeleton[Joint::kChest].position).norm());
            EXPECT_LT(best, 0.15) << p.name << " with " << rgb_only.size() << " cameras without depth";
        }
    }
}

// ColorOnlySource: every camera RGB-only; with bearing-only joint updates and with the
// triangulated joints, the three people are tracked.
TEST(Pipeline, ColorOnlySourceRunsTheRgbPathOnRgbdCameras) {
    for (const bool bearing : {true, false}) {
        sim::Simulator sim = Office(3.0);
        SimSource inner(sim);
        ColorOnlySource source(inner);
        for (const CameraInfo& c : source.network().cameras) {
            EXPECT_FALSE(c.has_depth);
            ASSERT_TRUE(c.color);
            EXPECT_EQ(c.color->width(), sim.network().Find(c.id)->depth->width());
        }
        PipelineConfig config;
        config.deterministic = true;
        config.tracker.bearing_update = bearing;
        Master master(source.network(), config);
        const RunStats run = RunPipeline(source, config, master);
        EXPECT_GT(run.master.triangulated, 100u);
        for (const NodeStats& n : run.nodes) EXPECT_EQ(n.people_3d, 0u);
        EXPECT_EQ(master.tracker().stats().bearing_updates > 0, bearing);
        const auto tracks = master.Tracks();
        const auto truth = sim.TruthAt(ToSeconds(master.tracker().newest_ns() - sim::kEpochNs));
        EXPECT_EQ(tracks.size(), 3u) << (bearing ? "bearing-only" : "triangulated");
        for (const PersonTruth& p : truth.people) {
            double best = 1e9;
            for (const Track& t : tracks)
                best = std::min(best, ((*t.skeleton)[Joint::kChest].position - p.skeleton[Joint::kChest].position).norm());
            EXPECT_LT(best, 0.15) << p.name << (bearing ? " bearing-only" : " triangulated");
        }
    }
}

// A source whose frames sometimes fail to load (a corrupt file): counted, the run goes on.
class Flaky final : public FrameSource {
public:
    explicit Flaky(sim::Simulator& sim) : inner_(sim) {}
    const NetworkInfo& network() const override { return inner_.network(); }
    std::optional<Ticket> Next() override { return inner_.Next(); }
    void Load(Ticket& t, SourceFrame& out) const override {
        if (t.index % 10 == 3) PERCEPT_THROW("frame {} is corrupt", t.index);
        inner_.Load(t, out);
    }
    std::size_t FrameCount() const override { return inner_.FrameCount(); }

private:
    SimSource inner_;
};

// A source that fails for good after some frames (an index it cannot read on), and a sink that
// throws: in both modes the error comes back to the caller once every thread has been joined
// (it used to meet joinable threads and abort the process).
class Breaks final : public FrameSource {
public:
    explicit Breaks(sim::Simulator& sim) : inner_(sim) {}
    const NetworkInfo& network() const override { return inner_.network(); }
    std::optional<Ticket> Next() override {
        if (++n_ > 40) PERCEPT_THROW("the recording's index is unreadable after line {}", n_);
        return inner_.Next();
    }
    void Load(Ticket& t, SourceFrame& out) const override { inner_.Load(t, out); }
    std::size_t FrameCount() const override { return inner_.FrameCount(); }

private:
    SimSource inner_;
    int n_ = 0;
};

TEST(Pipeline, ErrorsOfTheSourceAndTheSinkReachTheCallerAfterTheThreadsJoin) {
    for (bool deterministic : {true, false}) {
        PipelineConfig config;
        config.deterministic = deterministic;
        sim::Simulator a = Office(1.0);
        Breaks source(a);
        EXPECT_ERROR_CONTAINS(RunNodes(source, config, [](NodeOutput) {}), "unreadable after line 41");
        sim::Simulator b = Office(1.0);
        SimSource fine(b);
        int seen = 0;
        EXPECT_ERROR_CONTAINS(RunNodes(fine, config,
                                       [&](NodeOutput) {
                                           if (++seen == 5) PERCEPT_THROW("the sink is full");
                                       }),
                              "the sink is full");
    }
}

TEST(Pipeline, FramesThatFailAreCountedAndTheRunGoesOn) {
    for (bool deterministic : {true, false}) {
        sim::Simulator sim = Office(1.5);
        Flaky source(sim);
        PipelineConfig config;
        config.deterministic = deterministic;
        Master master(sim.network(), config);
        const RunStats run = RunPipeline(source, config, master);
        EXPECT_GT(run.failed_frames, 10u);
        EXPECT_EQ(run.master.processed + run.failed_frames, run.frames);
        EXPECT_EQ(master.Tracks().size(), 3u);
    }
}

TEST(Pipeline, OracleLatencyInsideTheReorderWindowLosesNothing) {
    for (double step : {0.02, 0.06}) {  // camera 3 is 0.03 + 3 * step late: 90 ms, then 210 ms
        sim::Simulator sim = Office(2.0);
        SimSource source(sim);
        PipelineConfig config;
        config.deterministic = true;
        config.oracle.latency_ns = 30'000'000;
        config.oracle.latency_step_ns = static_cast<Stamp>(step * 1e9);
        Master master(sim.network(), config);
        const RunStats run = RunPipeline(source, config, master);
        if (step < 0.05) {
            EXPECT_EQ(run.master.late, 0u);
        } else {
            EXPECT_GT(run.master.late, 0u);  // beyond the 100 ms window: dropped and counted
        }
        EXPECT_EQ(run.master.processed + run.master.late, run.frames);
    }
}

}  // namespace
}  // namespace percept::pipeline
