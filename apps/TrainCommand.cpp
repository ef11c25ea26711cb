// percept train person-classifier: trains the people detector's HOG + linear SVM on simulated
// scenarios and writes the classifier file percept ships (models/percept/).
#include "Commands.hpp"
#include "Paths.hpp"

#include "percept/core/Error.hpp"
#include "percept/pose/MoveNet.hpp"
#include "percept/train/BodyPartTraining.hpp"
#include "percept/train/PersonTraining.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <memory>

namespace percept::apps {
namespace {

struct Options {
    std::vector<std::string> scenarios = {"office-4cam", "crowd-8cam", "home-patrol"};
    std::string image = "color", out;
    double duration_s = 0, step_s = 0.5, c = 0.01;
    unsigned long long seed_offset = 1000;
    std::vector<std::string> real_negatives, real_positives;
    double hard_negative_score = -0.5;
    int real_positive_step = 10, real_positive_copies = 1;
    bool calibrate_on_real = false;
    float real_positive_min_score = 0.3f;
};

int Train(const Options& o) {
    train::PersonTrainingConfig cfg;
    for (const auto& s : o.scenarios) cfg.scenarios.push_back(FindScenario(s));
    cfg.image = o.image == "ir" ? detect::ImageKind::kIr : detect::ImageKind::kColor;
    cfg.duration_s = o.duration_s;
    cfg.step_s = o.step_s;
    cfg.c = o.c;
    cfg.seed_offset = o.seed_offset;
    cfg.real_negatives.assign(o.real_negatives.begin(), o.real_negatives.end());
    cfg.hard_negative_score = o.hard_negative_score;
    cfg.real_positives.assign(o.real_positives.begin(), o.real_positives.end());
    cfg.real_positive_frame_step = o.real_positive_step;
    cfg.real_positive_min_score = o.real_positive_min_score;
    cfg.real_positive_copies = o.real_positive_copies;
    cfg.calibrate_on_real = o.calibrate_on_real;
    std::unique_ptr<pose::MoveNetEstimator> movenet;
    if (!cfg.real_positives.empty()) {
        movenet = std::make_unique<pose::MoveNetEstimator>();
        cfg.real_pose = [&movenet](const ColorImage& im) { return movenet->Estimate(im); };
    }
    const auto r = train::TrainPersonClassifier(cfg, [](const std::string& s) { std::cout << s << '\n'; });
    r.classifier->Save(o.out);
    std::cout << fmt::format(
        "{} frames, {} positives ({} from real images), {} negatives ({} from real images, {} mined); held-out samples: accuracy {:.4f}, precision {:.4f}, recall "
        "{:.4f} (tp {}, fp {}, tn {}, fn {})\nwrote {}\n",
        r.frames, r.positives, r.real_positives, r.negatives, r.real_negatives, r.hard_negatives, r.TestAccuracy(), r.TestPrecision(), r.TestRecall(), r.test_tp, r.test_fp,
        r.test_tn, r.test_fn, o.out);
    return kOk;
}

struct BodyPartOptions {
    std::vector<std::string> scenarios = {"office-4cam", "crowd-8cam", "dark-2cam", "calib-walk-4cam"};
    std::string out, confusion, report, offsets_from;
    train::BodyPartDataConfig data;
    fusion::ForestTrainingConfig forest;
};

int TrainBodyParts(BodyPartOptions o) {
    for (const auto& s : o.scenarios) o.data.scenarios.push_back(FindScenario(s));
    const auto say = [](const std::string& s) { std::cout << s << std::endl; };
    const train::BodyPartData data = train::MakeBodyPartData(o.data, say);
    std::cout << fmt::format("{} training images, {} held out, from {} instants\n", data.train.size(), data.holdout.size(),
                             data.instants);
    fusion::ForestTrainingStats st;
    // --offsets-from: the trees of an existing forest, only the joint offsets measured again.
    auto forest = o.offsets_from.empty() ? fusion::BodyPartForest::Train(data.train, o.forest, &st, say)
                                         : fusion::BodyPartForest::Load(o.offsets_from);
    if (!o.offsets_from.empty()) {
        st.images = data.train.size();
        st.nodes = forest.NodeCount();
        for (const auto& t : forest.tree_data()) st.leaves += t.leaves.size() / fusion::kNumLabels;
        std::cout << "trees from " << o.offsets_from << "; only the joint offsets are measured again\n";
    }
    forest.set_joint_offsets(data.offsets);
    forest.Save(o.out);
    const train::PartScores scores = train::ScoreForest(forest, data.holdout);
    std::string report = fmt::format(
        "{} images ({} pixels sampled), {} trees, {} nodes, {} leaves, depth {}, {:.0f} s; {:.2f} MB in memory\n"
        "held out: {} images, pixel accuracy {:.4f}, mean per-part accuracy {:.4f}\n",
        st.images, st.pixels, forest.trees(), st.nodes, st.leaves, st.depth, st.seconds, forest.MemoryBytes() / 1e6,
        data.holdout.size(), scores.Accuracy(), scores.MeanPartAccuracy());
    for (int l = 1; l < fusion::kNumLabels; ++l)
        report += fmt::format("  {:<16} {:.3f}\n", fusion::PartName(l), scores.PartAccuracy(l));
    report += "joint offsets (m along the horizontal viewing ray, m up; from the true labels):\n";
    for (int j = 0; j < kNumJoints; ++j)
        if (data.offset_samples[static_cast<std::size_t>(j)] > 0)
            report += fmt::format("  {:<16} {:+.3f} {:+.3f} ({} samples)\n", JointName(static_cast<Joint>(j)),
                                  data.offsets[static_cast<std::size_t>(j)][0], data.offsets[static_cast<std::size_t>(j)][1],
                                  data.offset_samples[static_cast<std::size_t>(j)]);
    std::cout << report << "wrote " << o.out << '\n';
    if (!o.confusion.empty()) {
        train::WriteConfusionImage(scores, o.confusion);
        std::cout << "wrote " << o.confusion << '\n';
    }
    if (!o.report.empty()) {
        std::ofstream(o.report) << report;
        std::cout << "wrote " << o.report << '\n';
    }
    return kOk;
}

}  // namespace

void AddTrainCommand(CLI::App& app, Runner& run) {
    CLI::App* train = app.add_subcommand("train", "Train percept's models on simulated scenarios.");
    train->require_subcommand(1);
    auto o = std::make_shared<Options>();
    CLI::App* cmd = train->add_subcommand(
        "person-classifier",
        "Train the people detector's HOG + linear SVM person classifier: candidates of the detector on "
        "rendered frames, labelled by the ground truth, plus background windows. The scenarios' seeds "
        "are offset so that the evaluation's people are never seen in training.");
    cmd->add_option("--scenario", o->scenarios, "scenario names or files (repeatable)")->capture_default_str();
    cmd->add_option("--image", o->image, "learn from the color or the IR images")
        ->check(CLI::IsMember({"color", "ir"}))->capture_default_str();
    cmd->add_option("--duration", o->duration_s, "seconds per scenario (0: the scenario's own)")->capture_default_str()->check(Seconds());
    cmd->add_option("--step", o->step_s, "one frame per camera every this many seconds")->capture_default_str();
    cmd->add_option("--c", o->c, "SVM C")->capture_default_str();
    cmd->add_option("--seed-offset", o->seed_offset, "added to every scenario's seed")->capture_default_str();
    cmd->add_option("--real-negatives", o->real_negatives,
                    "real images that hold nobody (repeatable): their sliding person boxes are negatives, with one "
                    "round of hard-negative mining (docs/detect.md lists the shipped classifier's)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--real-positives", o->real_positives,
                    "real photos, image folders or videos of people (repeatable): the whole standing people MoveNet "
                    "finds in them are positives, and their mirror images")
        ->check(CLI::ExistingPath);
    cmd->add_option("--real-positive-step", o->real_positive_step, "use every n-th frame of a --real-positives video")
        ->capture_default_str()->check(Positive());
    cmd->add_option("--real-positive-min-score", o->real_positive_min_score,
                    "MoveNet pose score a real positive needs")->capture_default_str();
    cmd->add_option("--real-positive-copies", o->real_positive_copies,
                    "each training real positive counts this many times")->capture_default_str()->check(Positive());
    cmd->add_flag("--calibrate-on-real", o->calibrate_on_real,
                  "move the classifier's 0 to the equal-error score of the held-out real samples (every 5th block "
                  "of 50 video frames, every 5th image)");
    cmd->add_option("--hard-negative-score", o->hard_negative_score,
                    "real boxes scoring above this after the first training are added and the SVM trained again")
        ->capture_default_str();
    cmd->add_option("--out", o->out, "classifier file to write (.yaml)")->required();
    cmd->callback([&run, o] { run = [o] { return Train(*o); }; });

    auto b = std::make_shared<BodyPartOptions>();
    CLI::App* bp = train->add_subcommand(
        "body-parts",
        "Train the depth-only skeleton's body-part forest (Shotton et al. 2011) on simulated people: each camera's "
        "masked depth image and the fused frontal virtual image of every person, mirrored too; every 5th instant is "
        "held out and scored (docs/skeleton-depth.md).");
    bp->add_option("--scenario", b->scenarios, "scenario names or files (repeatable)")->capture_default_str();
    bp->add_option("--duration", b->data.duration_s, "seconds per scenario (0: the scenario's own)")->capture_default_str()->check(Seconds());
    bp->add_option("--step", b->data.step_s, "one instant every this many seconds")->capture_default_str();
    bp->add_option("--seed-offset", b->data.seed_offset, "added to every scenario's seed")->capture_default_str();
    bp->add_option("--trees", b->forest.trees, "trees")->capture_default_str()->check(CLI::Range(1, 64));
    bp->add_option("--depth", b->forest.max_depth, "largest tree depth")->capture_default_str()->check(CLI::Range(1, 30));
    bp->add_option("--candidates", b->forest.candidates, "split candidates per node")->capture_default_str();
    bp->add_option("--node-samples", b->forest.node_samples, "pixels a split is chosen on")->capture_default_str();
    bp->add_option("--pixels-per-image", b->forest.pixels_per_image, "pixels sampled per image")->capture_default_str();
    bp->add_option("--min-leaf", b->forest.min_leaf, "fewest pixels of a node that is split")->capture_default_str();
    bp->add_option("--seed", b->forest.seed, "training seed")->capture_default_str();
    bp->add_option("--threads", b->forest.threads, "trees trained in parallel (0: one per core)")->capture_default_str();
    bp->add_option("--offsets-from", b->offsets_from,
                   "keep this forest's trees and measure only the joint offsets again (after a change of the joint "
                   "rules; the same data options as the forest's training)")->check(CLI::ExistingFile);
    bp->add_option("--confusion", b->confusion, "write the held-out confusion matrix as a PNG here");
    bp->add_option("--report", b->report, "write the training summary here");
    bp->add_option("--out", b->out, "forest file to write")->required();
    bp->callback([&run, b] { run = [b] { return TrainBodyParts(*b); }; });
}

}  // namespace percept::apps
