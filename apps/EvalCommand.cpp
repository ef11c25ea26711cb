// percept eval: the accuracy of the main job against ground truth on a simulated scenario, for
// 1, 2, 4 cameras and the UKF tracker against the seed's baselines.
#include "Commands.hpp"
#include "JsonStats.hpp"
#include "Paths.hpp"

#include "percept/core/BuildInfo.hpp"
#include "percept/core/Error.hpp"
#include "percept/eval/Experiment.hpp"
#include "percept/eval/PeopleExperiment.hpp"
#include "percept/detect/PclPeople.hpp"
#include "percept/detect/PersonClassifier.hpp"
#include "percept/eval/Keypoints2D.hpp"
#include "percept/eval/PersonWindows.hpp"
#include "percept/eval/Shelf.hpp"
#include "percept/eval/Faces.hpp"
#include "percept/eval/Reid.hpp"
#include "percept/reid/FaceEmbedder.hpp"
#include "percept/reid/FaceFinder.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/pose/MoveNet.hpp"
#include "percept/pose/PoseNet.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <memory>
#include <numeric>
#include <thread>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;

struct Options {
    std::string scenario = "office-4cam", config, out, json;
    double duration_s = 30;
    std::vector<int> cameras = {1, 2, 4};
    bool rgb_only = false;
    int reference = 0;
    bool people = false;
    std::vector<std::string> people_scenarios = {"office-4cam", "crowd-8cam", "dark-2cam"};
    // eval shelf
    std::string shelf_data, scored = "tracks", estimates;
    double shelf_rate_hz = 25.0;
    bool detector_stats = false;
    std::size_t first_frame = 0, frame_count = 0;
    // eval pose2d
    std::string pose_data;
    pose::PoseNetConfig posenet;
    pose::MoveNetConfig movenet;
    std::string estimator2d = "movenet";
    float pose_threshold = -1, duplicate_oks = -1;  // < 0: the estimator's default
    bool squash = false;
    // eval --skeleton-depth
    bool skeleton_depth = false;
    SkeletonDepthEvalOptions skeleton;
    // eval person-classifier
    std::vector<std::string> classifiers, people_free;
    std::string pcl_classifier;
    // eval faces
    std::string bbt_data, dlib_data;
};

// The Markdown report into --out and the numbers into --json, when asked for.
void WriteReports(const Options& o, const std::string& md, const nlohmann::json& j) {
    for (const auto& [file, text] : {std::pair{o.out, md}, std::pair{o.json, j.dump(2) + "\n"}}) {
        if (file.empty()) continue;
        std::ofstream f(file);
        if (!f) PERCEPT_THROW("cannot write {}", file);
        f << text;
    }
}

// The six sample photos of @vladmandic/face-api and the people in each (counted by eye; the
// PoseNet test uses the same counts).
constexpr int kSamplePeople[6] = {3, 3, 3, 4, 5, 4};

// The face-api sample photos as labelled images without boxes (the people counted by eye).
std::vector<eval::LabelledFaces> SamplePhotos() {
    std::vector<eval::LabelledFaces> out;
    for (int i = 1; i <= 6; ++i) {
        const fs::path photo = nn::TryFindModelFile(fs::path(nn::kSamplePhotosDir) / fmt::format("sample{}.jpg", i));
        if (!photo.empty()) out.push_back({photo, {}, {}});
    }
    return out;
}

// The two face detectors side by side on the real photos: whole images (the group shot, the VOC
// faces, the sample photos) and MoveNet's head regions (the sample photos, where the region
// settings were chosen, and the VOC photos, where they are checked).
std::string CompareFaceDetectors(const Options& o, nlohmann::json& j) {
    std::vector<eval::LabelledFaces> voc;
    if (!o.dlib_data.empty())
        for (const char* set : {"training", "testing"})
            for (auto& t : eval::ReadImglabXml(fs::path(o.dlib_data) / (std::string(set) + "_with_face_landmarks.xml")))
                voc.push_back(std::move(t));
    const auto samples = SamplePhotos();
    pose::MoveNetEstimator movenet;
    auto skeletons = [&](const std::vector<eval::LabelledFaces>& images) {
        std::vector<std::vector<Skeleton2D>> out;
        for (const auto& t : images) out.push_back(movenet.Estimate(io::ReadColor(t.image)));
        return out;
    };
    const auto voc_people = skeletons(voc), sample_people = skeletons(samples);
    std::string md = "## Face detectors compared\n\n"
                     "face-api's SSD MobileNet v1 (whole images at face-api's 512 input; head regions at a 160 input, "
                     "in a window where the face is 40 px) against dlib's HOG (image doubled once). Head regions are MoveNet's (2.2x the spread of "
                     "the head joints). The SSD region settings were chosen on the sample photos and are checked on the "
                     "VOC photos. Times are wall time on this machine, all threads.\n\n"
                     "| detector | bbt4 group shot | VOC faces found (IoU >= 0.5) | VOC detections | sample photos | "
                     "head regions with a face: sample photos | head regions: VOC faces found / other | ms per head region |\n"
                     "|---|---|---|---|---|---|---|---|\n";
    for (const auto kind : {reid::FaceDetectorKind::kSsd, reid::FaceDetectorKind::kHog}) {
        reid::FaceFinderConfig fc;
        fc.detector = kind;
        const reid::FaceFinder finder(fc);
        std::string group = "-";
        if (!o.bbt_data.empty()) {
            const eval::LabelledFaces g{fs::path(o.bbt_data) / "images/bbt4.jpg", eval::BbtGroupShotBoxes(),
                                        std::vector<std::vector<Eigen::Vector2f>>(eval::BbtGroupShotBoxes().size())};
            const auto d = eval::ScoreFaceDetection({g}, finder);
            group = fmt::format("{} of {} ({} detections)", d.matched, d.labelled, d.detections);
        }
        const auto v = eval::ScoreFaceDetection(voc, finder);
        std::size_t sample_faces = 0;
        for (const auto& t : samples) sample_faces += finder.Find(io::ReadColor(t.image)).size();
        const auto hs = eval::ScoreHeadRegionFaces(samples, sample_people, finder);
        const auto hv = eval::ScoreHeadRegionFaces(voc, voc_people, finder);
        md += fmt::format("| {} | {} | {} of {} | {} | {} faces, {} people | {} of {} ({} people) | {} / {} of {} regions ({} labelled) | {:.0f} |\n",
                          reid::ToString(kind), group, v.matched, v.labelled, v.detections, sample_faces,
                          std::accumulate(std::begin(kSamplePeople), std::end(kSamplePeople), 0), hs.found, hs.regions,
                          hs.people, hv.matched, hv.unmatched, hv.regions, v.labelled,
                          (hs.ms_per_region * double(hs.regions) + hv.ms_per_region * double(hv.regions)) /
                              std::max<double>(1.0, double(hs.regions + hv.regions)));
        j["detectors"][reid::ToString(kind)] = {
            {"voc_matched", v.matched}, {"voc_labelled", v.labelled}, {"voc_detections", v.detections},
            {"sample_faces", sample_faces}, {"sample_regions", hs.regions}, {"sample_regions_with_face", hs.found},
            {"voc_regions", hv.regions}, {"voc_regions_matched", hv.matched}, {"voc_regions_unmatched", hv.unmatched}};
    }
    return md + "\n";
}

// The face stages on real photos: the detectors compared, identities of face crops (whole and
// aligned), detection of labelled faces, clustering of the collage of four actors.
int RunFacesEval(const Options& o) {
    reid::FaceEmbedder embedder;
    const reid::FaceFinder finder;
    std::string md = "# Results: face detection and descriptors on real photos\n\nMade by `percept eval faces --bbt "
                     "../shared/data/faces_bbt_dev --dlib ../shared/data/faces_dlib --out docs/results-faces.md` "
                     "(deterministic but for the times). Detector (the default, chosen below): face-api's SSD MobileNet "
                     "v1; landmarks: dlib's 68-point predictor; chips: dlib's alignment (150x150, padding 0.25); "
                     "descriptor: dlib's metric ResNet with face-api's weights, built in OpenCV DNN (docs/reid.md). "
                     "Distances are L2; 0.6 is dlib's documented same-person threshold, not tuned here.\n\n";
    nlohmann::json j = nlohmann::json::object();
    md += CompareFaceDetectors(o, j);
    std::vector<eval::NamedPeople> reid_sets;
    std::vector<std::vector<reid::FaceEmbedding>> strangers;  // one face each: VOC people, sample photos
    if (!o.bbt_data.empty()) {
        md += "## Identities: faces_bbt_dev (4 people x 5 grey 150x150 crops)\n\n"
              "| chips | aligned | same-person L2 | different-person L2 | ROC AUC | pairs right at 0.6 | clusters (4 people) | "
              "purity | ms per face |\n|---|---|---|---|---|---|---|---|---|\n";
        for (const bool align : {false, true}) {
            const auto s = eval::ScoreFaceIdentities(fs::path(o.bbt_data) / "images", embedder, align ? &finder : nullptr);
            md += fmt::format("| {} | {} of {} | {:.3f} ± {:.3f} | {:.3f} ± {:.3f} | {:.3f} | {:.1f} % | {} | {:.0f} % | {:.0f} |\n",
                              align ? "face found and aligned (else whole)" : "the crop whole", s.aligned, s.crops,
                              s.same.mean, s.same.Std(), s.different.mean, s.different.Std(), s.auc,
                              100 * s.accuracy_at_threshold, s.clusters, 100 * s.cluster_purity, s.ms_per_face);
            j[align ? "bbt_aligned" : "bbt_whole"] = {
                {"crops", s.crops}, {"aligned", s.aligned}, {"same", apps::ToJson(s.same)}, {"different", apps::ToJson(s.different)},
                {"auc", s.auc}, {"accuracy_at_0_6", s.accuracy_at_threshold}, {"clusters", s.clusters},
                {"purity", s.cluster_purity}, {"ms_per_face", s.ms_per_face}};
        }
        reid_sets.push_back({"faces_bbt_dev (4 people x 5 crops)",
                             eval::EmbedIdentityFolders(fs::path(o.bbt_data) / "images", embedder, &finder).faces});
        const eval::LabelledFaces group{fs::path(o.bbt_data) / "images/bbt4.jpg", eval::BbtGroupShotBoxes(),
                                        std::vector<std::vector<Eigen::Vector2f>>(eval::BbtGroupShotBoxes().size())};
        const auto d = eval::ScoreFaceDetection({group}, finder);
        md += fmt::format("\nGroup shot bbt4.jpg against face-api's expected boxes: {} of {} faces found at IoU >= 0.5 "
                          "(mean IoU {:.2f}), {} detections, {:.0f} ms.\n",
                          d.matched, d.labelled, d.iou.mean, d.detections, d.ms_per_image);
        j["bbt4"] = {{"labelled", d.labelled}, {"matched", d.matched}, {"detections", d.detections}, {"iou", apps::ToJson(d.iou)}};
    }
    if (!o.dlib_data.empty()) {
        md += "\n## Detection and landmarks: faces_dlib (PASCAL VOC photos, hand-labelled boxes)\n\n"
              "| set | images | labelled faces | found (IoU >= 0.5) | detections | mean IoU | landmark error / box size | ms per image |\n"
              "|---|---|---|---|---|---|---|---|\n";
        for (const char* set : {"training", "testing"}) {
            const auto truth = eval::ReadImglabXml(fs::path(o.dlib_data) / (std::string(set) + "_with_face_landmarks.xml"));
            std::vector<ColorImage> chips;
            const auto d = eval::ScoreFaceDetection(truth, finder, &chips);
            for (const auto& c : chips) strangers.push_back({embedder.Embed(c)});
            md += fmt::format("| {} | {} | {} | {} | {} | {:.2f} | {:.3f} | {:.0f} |\n", set, d.images, d.labelled, d.matched,
                              d.detections, d.iou.mean, d.landmark_error_rel.mean, d.ms_per_image);
            j[std::string("voc_") + set] = {{"images", d.images}, {"labelled", d.labelled}, {"matched", d.matched},
                                            {"detections", d.detections}, {"iou", apps::ToJson(d.iou)},
                                            {"landmark_error_rel", apps::ToJson(d.landmark_error_rel)}};
        }
        md += "\n(The XML's landmarks were made by the same dlib predictor from the labelled boxes, so the landmark "
              "error mostly measures the detector's box against the labelled one.)\n";
        const ColorImage collage = io::ReadColor(fs::path(o.dlib_data) / "bald_guys.jpg");
        const auto faces = finder.Find(collage);
        std::vector<reid::FaceEmbedding> e;
        for (const auto& f : faces) e.push_back(embedder.Embed(f.chip));
        const auto labels = eval::ClusterFaces(e);
        const std::size_t clusters = labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end()) + 1;
        md += fmt::format("\nbald_guys.jpg (a collage of four actors; dlib's example finds 4 people): {} faces, {} clusters "
                          "(chinese whispers, edges below 0.6).\n", faces.size(), clusters);
        j["bald_guys"] = {{"faces", faces.size()}, {"clusters", clusters}};
        reid_sets.push_back({fmt::format("bald_guys.jpg ({} people by clustering, {} faces)", clusters, faces.size()),
                             eval::GroupByLabel(e, labels)});
    }
    std::string counts;
    std::size_t found_total = 0, people_total = 0;
    for (const auto& t : SamplePhotos()) {
        const fs::path& photo = t.image;
        const int i = photo.stem().string().back() - '0';
        const auto found = finder.Find(io::ReadColor(photo));
        for (const auto& f : found) strangers.push_back({embedder.Embed(f.chip)});
        const std::size_t n = found.size();
        counts += fmt::format("{}{} of {}", counts.empty() ? "" : ", ", n, kSamplePeople[i - 1]);
        j["samples"].push_back({{"photo", photo.filename().string()}, {"faces", n}, {"people", kSamplePeople[i - 1]}});
        found_total += n;
        people_total += static_cast<std::size_t>(kSamplePeople[i - 1]);
    }
    if (!counts.empty())
        md += fmt::format("\nThe six face-api sample photos (faces found against people in the photo, some turned away "
                          "or in profile): {}; {} faces for {} people.\n", counts, found_total, people_total);
    if (reid_sets.size() == 2) {
        const eval::ReidSequenceConfig rc;
        md += "\n## Re-identification on sequences of the real crops (cross-validated)\n\n" + eval::ReidProtocolText(rc) +
              fmt::format(" The likelihood is fitted on the other set, never on the scored one. The gallery also holds {} "
                          "strangers from the start, one real face each (every face found in the VOC photos and the "
                          "face-api sample photos): known people who never visit, so that a wrong name is possible.\n",
                          strangers.size());
        const auto folds = eval::CrossValidateReid(reid_sets, rc, strangers);
        md += eval::ReidFoldsMarkdown(folds);
        for (const auto& f : folds)
            for (const auto& s : f.scores)
                j["reid"].push_back({{"fit_on", f.fit_on}, {"scored_on", f.scored_on}, {"method", s.method},
                                     {"tracks", s.tracks}, {"returns", s.returns}, {"success", s.success},
                                     {"failure", s.failure}, {"duplicate", s.duplicate}, {"undecided", s.undecided},
                                     {"reid_faces", s.reid_faces.mean}, {"recover_rate", s.recover_rate()}});
    }
    md += fmt::format("\nMachine: {} hardware threads, percept {} ({} build).\n", std::thread::hardware_concurrency(),
                      build::kVersion, build::kBuildType);
    std::cout << md;
    WriteReports(o, md, j);
    return kOk;
}

int RunPeople(const Options& o) {
    std::vector<eval::PeopleExperimentResult> results;
    nlohmann::json j;
    for (const auto& name : o.people_scenarios) {
        eval::PeopleExperimentConfig c;
        c.scenario = FindScenario(name);
        c.duration_s = o.duration_s;
        c.reference_camera = static_cast<std::size_t>(o.reference);
        if (!o.config.empty()) c.pipeline = pipeline::LoadPipelineConfig(o.config);
        results.push_back(eval::RunPeopleExperiment(c, [](const std::string& s) { std::cerr << "eval: " << s << "\n"; }));
        const auto& r = results.back();
        nlohmann::json e = {{"scenario", r.scenario_name}, {"duration_s", r.duration_s}, {"dark", r.dark},
                            {"precision", r.all.Precision()}, {"recall", r.all.Recall()}, {"mot", apps::ToJson(r.mot)},
                            {"frames", r.frames}, {"detect_seconds", r.detect_seconds}};
        for (std::size_t k = 0; k < r.cameras.size(); ++k)
            e["cameras"].push_back({{"camera", r.cameras[k]}, {"tp", r.per_camera[k].tp}, {"fp", r.per_camera[k].fp},
                                    {"fn", r.per_camera[k].fn}, {"frames", r.per_camera[k].frames}});
        j["results"].push_back(e);
    }
    std::string md =
        "# People detection and tracking results\n\nGenerated by `percept eval --people" +
        (o.duration_s > 0 ? fmt::format(" --duration {}", o.duration_s) : std::string(" --duration 0")) +
        " --out docs/results-people.md` (deterministic; the oracle's skeletons are not involved). Detections "
        "are scored per camera against the people it sees (>= 8 visible joints with depth, head included; "
        "people seen less are don't care), within 0.5 m on the floor; the people tracks by CLEAR MOT at every frame of the "
        "reference camera (0.5 m). The person classifiers were trained with `percept train person-classifier` "
        "on office-4cam, crowd-8cam and home-patrol with their seeds offset by 1000 (other people, same rooms); "
        "dark-2cam was never used in training. See docs/detect.md.\n\n" +
        eval::PeopleMarkdownReport(results);
    std::cout << md;
    WriteReports(o, md, j);
    return kOk;
}

nlohmann::json ToJson(const eval::ExperimentResult& r) {
    nlohmann::json j = {{"scenario", r.scenario_name}, {"duration_s", r.duration_s}, {"frames", r.frames},
                        {"render_seconds", r.render_seconds}, {"master_seconds", r.master_seconds}};
    for (const auto& m : r.results)
        j["results"].push_back({{"cameras", m.cameras}, {"method", m.method}, {"mpjpe_m", apps::ToJson(m.mpjpe_m)},
                                {"reprojection_px", apps::ToJson(m.reprojection_px)}, {"mot", apps::ToJson(m.mot)}});
    for (const auto& st : r.settings)
        j["settings"].push_back({{"cameras", st.cameras}, {"tracker", apps::ToJson(st.tracker)},
                                 {"master", apps::ToJson(st.master)}});
    return j;
}

int Run(const Options& o) {
    eval::ExperimentConfig c;
    c.scenario = FindScenario(o.scenario);
    c.duration_s = o.duration_s;
    c.camera_counts = o.cameras;
    c.reference_camera = static_cast<std::size_t>(o.reference);
    c.rgb_only = o.rgb_only;
    if (!o.config.empty()) c.pipeline = pipeline::LoadPipelineConfig(o.config);
    c.command = "percept eval";
    if (o.scenario != "office-4cam") c.command += " --scenario " + o.scenario;
    if (o.rgb_only) c.command += fmt::format(" --rgb-only --cameras {}", fmt::join(o.cameras, ","));
    if (!o.config.empty()) c.command += " --config " + o.config;
    c.command += o.duration_s > 0 ? fmt::format(" --duration {}", o.duration_s) : std::string(" --duration 0");
    if (!o.out.empty()) c.command += " --out " + o.out;
    const auto r = eval::RunExperiment(c, [](const std::string& s) { std::cerr << "eval: " << s << "\n"; });
    const std::string md = eval::MarkdownReport(r, c);
    std::cout << md;
    std::cout << fmt::format("\n{} frames rendered and run through the nodes in {:.1f} s; all master runs {:.1f} s\n",
                             r.frames, r.render_seconds, r.master_seconds);
    WriteReports(o, md, ToJson(r));
    return kOk;
}

int RunShelfEval(const Options& o) {
    eval::ShelfConfig c;
    if (!o.config.empty()) c.pipeline = pipeline::LoadPipelineConfig(o.config);
    c.rate_hz = o.shelf_rate_hz;
    c.first_frame = o.first_frame;
    c.frame_count = o.frame_count;
    c.scored = o.scored;
    const eval::ShelfData data = eval::LoadShelf(o.shelf_data);
    std::ofstream estimates;
    if (!o.estimates.empty()) {
        estimates.open(o.estimates);
        if (!estimates) PERCEPT_THROW("cannot write {}", o.estimates);
        // One line per frame: the truth's actors and every estimate scored, world frame, metres.
        c.on_frame = [&](std::size_t f, const std::vector<Skeleton3D>& est, const std::vector<std::int64_t>& ids) {
            nlohmann::json line = {{"frame", f}, {"truth", nlohmann::json::array()}, {"estimates", nlohmann::json::array()}};
            for (const eval::ShelfPerson& p : data.truth[f]) {
                nlohmann::json joints = nlohmann::json::array();
                for (int k = 0; k < eval::kShelfJoints; ++k) {
                    const auto& q = p.joints[static_cast<std::size_t>(k)];
                    joints.push_back(p.valid[static_cast<std::size_t>(k)] ? nlohmann::json{q.x(), q.y(), q.z()}
                                                                          : nlohmann::json());
                }
                line["truth"].push_back({{"id", p.id}, {"joints", joints}});
            }
            for (std::size_t i = 0; i < est.size(); ++i) {
                nlohmann::json joints = nlohmann::json::object();
                for (int j = 0; j < kNumJoints; ++j)
                    if (est[i].joints[static_cast<std::size_t>(j)].valid) {
                        const Eigen::Vector3d& q = est[i].joints[static_cast<std::size_t>(j)].position;
                        joints[std::string(JointName(static_cast<Joint>(j)))] = {q.x(), q.y(), q.z()};
                    }
                line["estimates"].push_back({{"id", ids[i]}, {"joints", joints}});
            }
            estimates << line.dump() << '\n';
        };
    }
    if (o.detector_stats) {
        const eval::DetectorBehaviour b = eval::MeasureShelfDetector(data);
        std::string md = "# The real detector on Shelf, against the projected truth\n\nMade by `percept eval shelf --data "
                         "../shared/data/shelf_4dassoc --detector-behaviour --out docs/detector-shelf.md`: the OpenPose "
                         "BODY_25 detections of the 4D Association release, grouped per view by percept, against the "
                         "3D ground truth projected into each camera. The oracle parameters below are what "
                         "config/oracle-shelf.yaml holds.\n\n" +
                         eval::DetectorBehaviourMarkdown(b) + "\n```yaml\n" + eval::DetectorBehaviourOracleYaml(b) + "```\n";
        std::cout << md;
        nlohmann::json j = {{"actor_views", b.actor_views},         {"actor_views_missed", b.actor_views_missed},
                            {"whole_swaps", b.whole_swaps},         {"skeletons", b.skeletons},
                            {"unmatched_skeletons", b.unmatched_skeletons}, {"size_px", apps::ToJson(b.size_px)},
                            {"gross_rel", apps::ToJson(b.gross_rel)}, {"joints", nlohmann::json::object()}};
        for (std::size_t k = 0; k < 12; ++k)
            j["joints"][std::string(JointName(static_cast<Joint>(eval::DetectorBehaviourJoint(static_cast<int>(k)))))] = {
                {"seen", b.joints[k]},          {"missed", b.missed[k]}, {"gross", b.gross[k]},
                {"sigma_rel", b.sigma_rel[k]}, {"error_rel", apps::ToJson(b.error_rel[k])}};
        WriteReports(o, md, j);
        return kOk;
    }
    const eval::ShelfResult r = eval::RunShelf(data, c, [](const std::string& s) { std::cerr << "eval shelf: " << s << "\n"; });
    std::string md = "# Results: the Shelf benchmark (real OpenPose detections, 5 RGB cameras)\n\n"
                     "Made by `percept eval shelf --data ../shared/data/shelf_4dassoc --out docs/results-shelf.md`"
                     " (deterministic). How it is run and scored: docs/shelf.md.\n\n" +
                     eval::ShelfMarkdownReport(r, c) +
                     fmt::format("Machine: {} hardware threads, percept {} ({} build).\n",
                                 std::thread::hardware_concurrency(), build::kVersion, build::kBuildType);
    std::cout << md;
    nlohmann::json j = {{"frames", r.frames},
                        {"scored", c.scored},
                        {"pcp", {{"actor1", r.Pcp(0)}, {"actor2", r.Pcp(1)}, {"actor3", r.Pcp(2)}, {"average", r.PcpAverage()}}},
                        {"pcp_4d_association_protocol",
                         {{"actor1", r.four_d_protocol.Pcp(0)},
                          {"actor2", r.four_d_protocol.Pcp(1)},
                          {"actor3", r.four_d_protocol.Pcp(2)},
                          {"average", r.four_d_protocol.Average()}}},
                        {"mpjpe_m", {{"mean", r.mpjpe_m.mean}, {"std", r.mpjpe_m.Std()}, {"n", r.mpjpe_m.n}}},
                        {"mot", apps::ToJson(r.mot)},
                        {"frames_per_second", r.FramesPerSecond()},
                        {"seconds_grouping", r.seconds_grouping},
                        {"seconds_master", r.seconds_master},
                        {"master", apps::ToJson(r.master)},
                        {"tracker", apps::ToJson(r.tracker)}};
    static const char* kNames[eval::kShelfJoints] = {"r_ankle", "r_knee", "r_hip", "l_hip", "l_knee",
                                                      "l_ankle", "r_wrist", "r_elbow", "r_shoulder", "l_shoulder",
                                                      "l_elbow", "l_wrist", "head_bottom", "head_top", "pelvis"};
    for (int k = 0; k < eval::kShelfJoints; ++k)
        j["joint_error_m"][kNames[k]] = apps::ToJson(r.joint_error_m[static_cast<std::size_t>(k)]);
    WriteReports(o, md, j);
    return kOk;
}

int RunPose2dEval(const Options& o) {
    std::unique_ptr<pose::PoseEstimator2D> estimator;
    std::string described;
    if (o.estimator2d == "movenet") {
        pose::MoveNetConfig c = o.movenet;
        if (o.pose_threshold >= 0) c.pose_score_threshold = o.pose_threshold;
        if (o.duplicate_oks >= 0) c.duplicate_oks = o.duplicate_oks;
        described = fmt::format("MoveNet MultiPose Lightning, input {} on the longer side, pose score >= {}, "
                                "duplicate OKS {}.\n\n", c.input_size, c.pose_score_threshold, c.duplicate_oks);
        estimator = std::make_unique<pose::MoveNetEstimator>(c);
    } else {
        pose::PoseNetConfig c = o.posenet;
        c.letterbox = !o.squash;
        if (o.pose_threshold >= 0) c.pose_score_threshold = o.pose_threshold;
        if (o.duplicate_oks >= 0) c.duplicate_oks = o.duplicate_oks;
        described = fmt::format("PoseNet MobileNetV1, input {}, {}, pose score >= {}, duplicate OKS {}.\n\n",
                                fmt::join(c.input_sizes, "+"), c.letterbox ? "letterboxed" : "squashed to the square",
                                c.pose_score_threshold, c.duplicate_oks);
        estimator = std::make_unique<pose::PoseNetEstimator>(c);
    }
    pose::PoseEstimator2D& est = *estimator;
    auto estimate = [&](const ColorImage& rgb) { return est.Estimate(rgb); };
    std::string md = fmt::format("# Results: 2D pose on real photos ({})\n\nMade by `percept eval pose2d --data "
                                 "../shared/data/pose2d_mmpose --estimator {} --out docs/results-pose2d{}.md`.",
                                 est.Name(), est.Name(), est.Name() == "movenet" ? "" : "-" + est.Name()) +
                     " People matched at OKS >= 0.5 by COCO's greedy matching (COCO's "
                     "keypoint constants; area from the annotation, else 0.53 x box); \"twice\": poses whose best "
                     "match was already taken (a person drawn twice); \"other\": poses near no annotated person "
                     "(unannotated people, or false). docs/pose.md.\n\n";
    md += described;
    std::vector<std::pair<fs::path, int>> counted;  // the six face-api sample photos, when fetched
    for (int i = 1; i <= 6; ++i) {
        const fs::path photo = nn::TryFindModelFile(fs::path(nn::kSamplePhotosDir) / fmt::format("sample{}.jpg", i));
        if (!photo.empty()) counted.emplace_back(photo, kSamplePeople[i - 1]);
    }
    const eval::Pose2dReport r = eval::RunPose2d(o.pose_data, estimate, counted);
    md += eval::Pose2dMarkdown(r);
    auto score_json = [](const eval::KeypointScore& s) {
        return nlohmann::json{{"annotated", s.annotated}, {"matched", s.matched}, {"mean_oks", s.MeanOks()},
                              {"duplicates", s.duplicates}, {"unmatched", s.unmatched}};
    };
    nlohmann::json j;
    for (const eval::Pose2dSet& set : r.sets) j["sets"][set.name] = score_json(set.total);
    j["all"] = score_json(r.total);
    j["all"]["ms_per_image"] = r.MsPerImage();
    for (const eval::CountedPhoto& c : r.counted)
        j["samples"].push_back({{"photo", c.photo.filename().string()}, {"found", c.found}, {"people", c.people}});
    md += fmt::format("Machine: {} hardware threads, percept {} ({} build).\n", std::thread::hardware_concurrency(),
                      build::kVersion, build::kBuildType);
    std::cout << md;
    WriteReports(o, md, j);
    return kOk;
}

int RunPersonClassifierEval(const Options& o) {
    std::vector<eval::NamedClassifier> named;
    std::vector<std::string> files = o.classifiers;
    if (files.empty()) files = {nn::FindModelFile("percept/person_hog_color.yaml").string()};
    for (const auto& f : files)
        named.push_back({fs::path(f).filename().string(), detect::HogSvmClassifier::Load(f), 0.f});
    if (!o.pcl_classifier.empty())  // OpenPTrack's threshold for PCL's SVM
        named.push_back({fs::path(o.pcl_classifier).filename().string() + " (PCL)",
                         detect::LoadPclPersonClassifier(o.pcl_classifier), -1.5f});
    std::vector<fs::path> people_free(o.people_free.begin(), o.people_free.end());
    const auto windows = eval::RealPersonWindows(o.pose_data, people_free);
    const auto r = eval::ScorePersonWindows(windows, named);
    std::string md = "# Results: the person classifier on real photos\n\nMade by `percept eval person-classifier "
                     "--data ../shared/data/pose2d_mmpose --people-free ../shared/data/pcl_people/derived/grabber_"
                     "frame_20121214T142255.814212_rgb.png --pcl-classifier ../shared/data/pcl_people/"
                     "trainedLinearSVMForPeopleDetectionWithHOG.yaml [--classifier FILE ...] --out "
                     "docs/results-person-classifier.md` "
                     "(docs/detect.md). Each window is placed from the annotated box with the detector's geometry "
                     "(the person's height fills 75 % of a 64x128 window); thresholds are each classifier's "
                     "operating point in `percept detect` (percept's 0, PCL's -1.5 as in OpenPTrack).\n\n";
    md += eval::PersonWindowMarkdown(r);
    for (const auto& c : r.classifiers) md += fmt::format("\n- {}: {}", c.name, c.describe);
    md += "\n";
    nlohmann::json j;
    for (const auto& c : r.classifiers)
        j["classifiers"].push_back({{"name", c.name}, {"threshold", c.threshold}, {"people", c.people.size()},
                                    {"people_accepted", c.Accepted(c.people)}, {"desk", c.desk.size()},
                                    {"desk_accepted", c.Accepted(c.desk)}, {"background", c.background.size()},
                                    {"background_accepted", c.Accepted(c.background)}, {"auc", c.Auc()}});
    std::cout << md;
    WriteReports(o, md, j);
    return kOk;
}

}  // namespace

void AddEvalCommand(CLI::App& app, Runner& run) {
    auto o = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand(
        "eval", "Score the main job against ground truth on a simulated scenario: MPJPE, reprojection error on a "
                "reference camera, CLEAR MOT; for several camera counts; the UKF tracker against MAF_30, MAF_40 "
                "and the per-frame average of single-view skeletons (same association).");
    cmd->add_option("--scenario", o->scenario, "scenario name or YAML file")->capture_default_str();
    cmd->add_option("--duration", o->duration_s, "seconds of the scenario to run (0: all of it)")->capture_default_str()->check(Seconds());
    cmd->add_option("--cameras", o->cameras, "camera counts to compare (the first n cameras)")
        ->delimiter(',')->capture_default_str();
    cmd->add_option("--reference", o->reference, "index of the reference camera")->capture_default_str();
    cmd->add_flag("--rgb-only", o->rgb_only, "run the cameras as RGB-only (2D skeletons triangulated by the master; "
                                             "each setting needs 2 or more cameras)");
    cmd->add_option("--config", o->config, "pipeline YAML (config/pipeline.yaml)")->check(CLI::ExistingFile);
    cmd->add_option("--out", o->out, "also write the Markdown report here");
    cmd->add_option("--json", o->json, "also write every number as JSON here");
    cmd->add_flag("--people", o->people,
                  "score people detection (precision, recall per camera) and the people tracker (CLEAR MOT) "
                  "instead, on --people-scenario");
    cmd->add_option("--people-scenario", o->people_scenarios, "scenarios for --people (repeatable)")->capture_default_str();
    cmd->add_flag("--skeleton-depth", o->skeleton_depth,
                  "score the depth-only skeleton instead (seed thesis Table 3.1's rows, per person and joint, with 1, 2 and "
                  "4 cameras of the first scenario with four) on --skeleton-scenario; --out writes the report "
                  "(docs/results-skeleton.md)");
    cmd->add_option("--skeleton-scenario", o->skeleton.scenarios, "scenarios for --skeleton-depth (repeatable)")
        ->capture_default_str();
    cmd->add_option("--forest", o->skeleton.forest, "body-part forest (default: models/percept/body_parts_forest.bpf)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--step", o->skeleton.step_s, "--skeleton-depth: one instant every this many seconds")
        ->capture_default_str()->check(CLI::Range(0.02, 60.0));
    CLI::App* shelf = cmd->add_subcommand(
        "shelf", "Score the master on the Shelf benchmark's real OpenPose detections (5 RGB cameras, 3D ground truth): "
                 "PCP per actor beside the published results, MPJPE, CLEAR MOT, speed after the CNN (docs/shelf.md).");
    shelf->add_option("--data", o->shelf_data, "the Shelf folder (calibration.json, detection/, gt.txt)")
        ->required()->check(CLI::ExistingDirectory);
    shelf->add_option("--config", o->config, "pipeline YAML (config/pipeline.yaml)")->check(CLI::ExistingFile);
    shelf->add_option("--out", o->out, "also write the Markdown report here");
    shelf->add_option("--json", o->json, "also write every number as JSON here (pcp.actor1 .. pcp.average in %)");
    shelf->add_option("--estimates", o->estimates,
                      "also write every frame's truth and scored estimates here, one JSON line per frame");
    shelf->add_option("--rate", o->shelf_rate_hz, "frame rate used for the stamps (Hz)")->capture_default_str()
        ->check(Positive());
    shelf->add_flag("--detector-behaviour", o->detector_stats,
                    "measure the real detector per view against the projected truth instead (errors relative to "
                    "person size, misses, swaps) and print the oracle parameters that reproduce it");
    shelf->add_option("--first-frame", o->first_frame, "first frame scored")->capture_default_str();
    shelf->add_option("--frames", o->frame_count, "frames scored (0: to the end)")->capture_default_str();
    shelf->add_option("--scored", o->scored, "the estimate scored: tracks (the skeleton tracker) or triangulated "
                                             "(each frame's triangulation, no tracking)")
        ->capture_default_str()->check(CLI::IsMember({"tracks", "triangulated"}));
    CLI::App* p2d = cmd->add_subcommand(
        "pose2d", "Score the 2D pose CNN on real photos with COCO-style keypoint annotations (a folder of sets, each "
                  "with a .json and its images, e.g. ../shared/data/pose2d_mmpose): people matched at OKS >= 0.5, "
                  "mean OKS, people drawn twice; and people counted on the six face-api sample photos.");
    p2d->add_option("--data", o->pose_data, "folder of annotated sets")->required()->check(CLI::ExistingDirectory);
    p2d->add_option("--estimator", o->estimator2d, "movenet (MoveNet MultiPose Lightning) or posenet")
        ->capture_default_str()->check(CLI::IsMember({"posenet", "movenet"}));
    p2d->add_option("--input-size", o->posenet.input_sizes, "PoseNet input size(s), 16k+1")->capture_default_str();
    p2d->add_option("--movenet-input-size", o->movenet.input_size, "MoveNet input's longer side, 32k")
        ->capture_default_str();
    p2d->add_option("--threshold", o->pose_threshold, "pose score threshold (default: the estimator's, "
                                                       "PoseNet 0.25, MoveNet " +
                                                           fmt::format("{}", pose::MoveNetConfig{}.pose_score_threshold) + ")");
    p2d->add_option("--duplicate-oks", o->duplicate_oks, "pose-to-pose OKS above which the weaker pose is "
                                                                 "a duplicate (0: off)")->capture_default_str();
    p2d->add_flag("--squash", o->squash, "resize to the square input without keeping the aspect (the old behaviour)");
    p2d->add_option("--out", o->out, "also write the Markdown report here");
    p2d->add_option("--json", o->json, "also write the numbers as JSON here");
    CLI::App* pc = cmd->add_subcommand(
        "person-classifier",
        "Score the people detector's person classifier on real photos: windows of annotated whole, upright people "
        "(COCO-style sets, e.g. ../shared/data/pose2d_mmpose) against windows of scenes without people and of the "
        "photos' backgrounds; acceptance at each classifier's threshold and ROC AUC (docs/detect.md).");
    pc->add_option("--data", o->pose_data, "folder of annotated sets")->required()->check(CLI::ExistingDirectory);
    pc->add_option("--people-free", o->people_free, "real images known to hold no person (repeatable)")
        ->check(CLI::ExistingFile);
    pc->add_option("--classifier", o->classifiers,
                   "percept classifier file(s) (default: models/percept/person_hog_color.yaml)")
        ->check(CLI::ExistingFile);
    pc->add_option("--pcl-classifier", o->pcl_classifier, "also score PCL's trainedLinearSVMForPeopleDetectionWithHOG.yaml")
        ->check(CLI::ExistingFile);
    pc->add_option("--out", o->out, "also write the Markdown report here");
    pc->add_option("--json", o->json, "also write the numbers as JSON here");
    CLI::App* faces = cmd->add_subcommand(
        "faces", "Score face detection and the face descriptor on real photos: identities of face crops (same and "
                 "different-person distances, ROC AUC, clusters), labelled faces found, the four-actor collage "
                 "(docs/reid.md).");
    faces->add_option("--bbt", o->bbt_data, "faces_bbt_dev folder (images/<person>/ crops, images/bbt4.jpg)")
        ->check(CLI::ExistingDirectory);
    faces->add_option("--dlib", o->dlib_data, "faces_dlib folder (imglab XML of VOC photos, bald_guys.jpg)")
        ->check(CLI::ExistingDirectory);
    faces->add_option("--out", o->out, "also write the Markdown report here");
    faces->add_option("--json", o->json, "also write the numbers as JSON here");
    cmd->callback([&run, o, shelf, p2d, pc, faces] {
        if (faces->parsed()) {
            if (o->bbt_data.empty() && o->dlib_data.empty()) throw CLI::ValidationError("eval faces needs --bbt or --dlib");
            run = [o] { return RunFacesEval(*o); };
        } else if (pc->parsed()) run = [o] { return RunPersonClassifierEval(*o); };
        else if (p2d->parsed()) run = [o] { return RunPose2dEval(*o); };
        else if (shelf->parsed()) run = [o] { return RunShelfEval(*o); };
        else if (o->skeleton_depth) {
            o->skeleton.out = o->out;
            o->skeleton.duration_s = o->duration_s;
            run = [o] { return RunSkeletonDepthEval(o->skeleton); };
        } else run = [o] { return o->people ? RunPeople(*o) : Run(*o); };
    });
}

}  // namespace percept::apps
