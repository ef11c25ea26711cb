// Real data and PCL's people detector: the real desk frame (no people) gives zero people with
// percept's detector and with PCL's GroundBasedPeopleDetectionApp on the same inputs; on a
// simulated frame both find the people.
#include "percept/cloud/CloudGenerator.hpp"
#include "percept/detect/ClassifierImage.hpp"
#include "percept/detect/PclPeople.hpp"
#include "percept/detect/PeopleDetector.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/sim/Simulator.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

namespace percept::detect {
namespace {

struct Desk {
    Frame frame;
    Intrinsics K;
    PointCloud cloud;
};

Desk LoadDesk(const std::filesystem::path& dir) {
    Desk d;
    const std::string stem = (dir / "frame_20121214T142255.814212").string();
    d.frame.depth = io::ReadImage16(stem + "_depth.tiff");
    d.frame.color = io::ReadColor(stem + "_rgb.tiff", {d.frame.depth.width(), d.frame.depth.height()});
    d.K = io::ReadIntrinsics(stem + ".xml", {d.frame.depth.width(), d.frame.depth.height()});
    cloud::CloudGenerator(d.K).Process(d.frame.depth, nullptr, nullptr, d.cloud);
    return d;
}

TEST(RealPeople, TheDeskFrameHasNoPeopleForPerceptAndForPcl) {
    PERCEPT_REQUIRE_DATA(dir, "pcl_people");
    const Desk d = LoadDesk(dir / "grabber_sequences");
    const auto classifier = HogSvmClassifier::Load(nn::FindModelFile("percept/person_hog_color.yaml"));
    PeopleDetector det(d.K, {}, classifier);
    ByteImage image(d.frame.color.data(), d.frame.color.width(), d.frame.color.height(), 3);
    const auto r = det.Detect(d.cloud, &image, std::nullopt);
    std::cout << "percept: " << ToString(r.status) << ", ground " << ToString(r.ground) << " (camera "
              << (r.plane ? r.plane->CameraHeight() : 0) << " m above it), " << r.clusters << " clusters, "
              << r.candidates.size() << " candidates, " << r.people.size() << " people\n";
    ASSERT_EQ(r.status, DetectStatus::kOk);
    ASSERT_TRUE(r.plane);
    EXPECT_TRUE(r.people.empty());

    // PCL's app with its own SVM, on the same cloud and colors, with the floor percept found.
    PclPeopleDetector pcl(d.K, dir / "trainedLinearSVMForPeopleDetectionWithHOG.yaml");
    pcl.SetInput(d.cloud, image);
    std::vector<Candidate> pc;
    ASSERT_TRUE(pcl.Detect(*r.plane, pc));
    std::size_t people = 0;
    for (const auto& c : pc) people += c.accepted;
    std::cout << "PCL: " << pc.size() << " person clusters, " << people << " above its threshold -1.5\n";
    EXPECT_EQ(people, 0u);
}

TEST(RealPeople, PerceptAndPclFindTheSimulatedPeopleOnTheSameFrames) {
    PERCEPT_REQUIRE_DATA(dir, "pcl_people");
    auto s = sim::LoadScenario(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/scenarios/office-4cam.yaml");
    s.duration_s = 8;
    sim::Simulator sim(std::move(s), sim::SimOptions{.labels = false});
    const auto classifier = HogSvmClassifier::Load(nn::FindModelFile("percept/person_hog_color.yaml"));
    std::size_t truth_n = 0, ours = 0, theirs = 0;
    for (std::size_t cam = 0; cam < sim.network().cameras.size(); ++cam) {
        const Intrinsics K = *sim.network().cameras[cam].depth;
        PeopleDetector det(K, {}, classifier);
        PclPeopleDetector pcl(K, dir / "trainedLinearSVMForPeopleDetectionWithHOG.yaml");
        for (double t = 2; t < 8; t += 2) {
            const auto f = sim.Render(cam, static_cast<std::int64_t>(t * 30), t);
            PointCloud pc;
            cloud::CloudGenerator(K).Process(f.frame.depth, nullptr, nullptr, pc);
            const ByteImage image(f.frame.color.data(), f.frame.color.width(), f.frame.color.height(), 3);
            const Plane ground = Plane::FromCalibration(f.frame.T_world_cam);
            const auto truth = sim.TruthAt(t);
            auto count = [&](const std::vector<Eigen::Vector3d>& tops) {
                std::size_t n = 0;
                for (const auto& p : truth.people)
                    for (const auto& top : tops)
                        if ((p.position.head<2>() - (f.frame.T_world_cam * top).head<2>()).norm() < 0.5) {
                            ++n;
                            break;
                        }
                return n;
            };
            for (const auto& pp : f.truth.people) {
                int n = 0;
                for (const auto& j : pp.joints) n += j.state == JointProjection::kVisible;
                truth_n += n >= 14;
            }
            std::vector<Eigen::Vector3d> a, b;
            for (const auto& d : det.Detect(pc, &image, ground).people) a.push_back(d.top_cam);
            pcl.SetInput(pc, image);
            std::vector<Candidate> cands;
            ASSERT_TRUE(pcl.Detect(ground, cands));
            for (const auto& c : cands)
                if (c.accepted) b.push_back(c.detection.top_cam);
            ours += count(a);
            theirs += count(b);
        }
    }
    std::cout << "people well seen: " << truth_n << "; found by percept " << ours << ", by PCL " << theirs << "\n";
    EXPECT_GT(theirs, 0u);  // PCL's pipeline does run on percept's clouds
    EXPECT_GE(ours, theirs);
}

}  // namespace
}  // namespace percept::detect
