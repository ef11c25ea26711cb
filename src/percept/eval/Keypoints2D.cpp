#include "percept/eval/Keypoints2D.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Files.hpp"
#include "percept/io/ImageIo.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>

namespace percept::eval {
namespace {

// The COCO-17 index of each keypoint name, for the layouts read here.
int CocoIndex(const std::string& name) {
    static const std::map<std::string, int> k = {
        {"nose", 0},         {"left_eye", 1},       {"right_eye", 2},  {"left_ear", 3},     {"right_ear", 4},
        {"left_shoulder", 5}, {"right_shoulder", 6}, {"left_elbow", 7}, {"right_elbow", 8}, {"left_wrist", 9},
        {"right_wrist", 10}, {"left_hip", 11},      {"right_hip", 12}, {"left_knee", 13},   {"right_knee", 14},
        {"left_ankle", 15},  {"right_ankle", 16}};
    const auto it = k.find(name);
    return it == k.end() ? -1 : it->second;
}

}  // namespace

KeypointScore& KeypointScore::operator+=(const KeypointScore& o) {
    annotated += o.annotated;
    detections += o.detections;
    matched += o.matched;
    duplicates += o.duplicates;
    unmatched += o.unmatched;
    oks_sum += o.oks_sum;
    return *this;
}

std::vector<AnnotatedImage> LoadKeypointAnnotations(const std::filesystem::path& json) {
    RequireRegularFile(json, "annotation file");
    std::ifstream in(json);
    if (!in) PERCEPT_THROW("cannot open {}", json.string());
    std::vector<AnnotatedImage> images;
    try {
        const nlohmann::json j = nlohmann::json::parse(in);
        const auto& cats = j.at("categories");
        if (!cats.is_array() || cats.empty()) PERCEPT_THROW("no categories");
        std::vector<int> to_coco;
        for (const auto& name : cats.at(0).at("keypoints")) to_coco.push_back(CocoIndex(name.get<std::string>()));
        if (std::count_if(to_coco.begin(), to_coco.end(), [](int i) { return i >= 0; }) < 12)
            PERCEPT_THROW("the keypoints are neither COCO's nor CrowdPose's");
        std::map<std::int64_t, std::size_t> by_id;
        for (const auto& im : j.at("images")) {
            AnnotatedImage a;
            a.file = json.parent_path() / im.at("file_name").get<std::string>();
            a.width = im.at("width").get<int>();
            a.height = im.at("height").get<int>();
            if (a.width <= 0 || a.height <= 0) PERCEPT_THROW("image {} has no size", a.file.string());
            by_id[im.at("id").get<std::int64_t>()] = images.size();
            images.push_back(std::move(a));
        }
        for (const auto& an : j.at("annotations")) {
            const auto it = by_id.find(an.at("image_id").get<std::int64_t>());
            if (it == by_id.end()) PERCEPT_THROW("annotation {} names an unknown image", an.value("id", -1));
            const auto kp = an.at("keypoints").get<std::vector<double>>();
            if (kp.size() != 3 * to_coco.size())
                PERCEPT_THROW("annotation {} has {} keypoint values, not {}", an.value("id", -1), kp.size(),
                              3 * to_coco.size());
            AnnotatedPerson p;
            for (std::size_t k = 0; k < to_coco.size(); ++k) {
                if (to_coco[k] < 0) continue;
                const auto c = static_cast<std::size_t>(to_coco[k]);
                p.keypoints[c] = {kp[3 * k], kp[3 * k + 1]};
                p.visibility[c] = static_cast<int>(kp[3 * k + 2]);
                if (!p.keypoints[c].allFinite()) PERCEPT_THROW("annotation {} has a non-finite keypoint", an.value("id", -1));
                p.labelled += p.visibility[c] > 0;
            }
            const auto box = an.at("bbox").get<std::vector<double>>();
            if (box.size() != 4) PERCEPT_THROW("annotation {}: bbox needs 4 values", an.value("id", -1));
            p.box = {box[0], box[1], box[2], box[3]};
            if (!p.box.allFinite() || box[2] < 0 || box[3] < 0)
                PERCEPT_THROW("annotation {}: bbox must be finite with a non-negative size", an.value("id", -1));
            p.area = an.contains("area") && an["area"].is_number() ? an["area"].get<double>() : 0.53 * box[2] * box[3];
            if (p.labelled > 0 && !(p.area > 0)) PERCEPT_THROW("annotation {} has no area", an.value("id", -1));
            if (p.labelled > 0) images[it->second].people.push_back(p);
        }
    } catch (const nlohmann::json::exception& e) {
        PERCEPT_THROW("{}: {}", json.string(), e.what());
    } catch (const Error& e) {
        PERCEPT_THROW("{}: {}", json.string(), e.what());
    }
    return images;
}

double Oks(const AnnotatedPerson& t, const Skeleton2D& d) {
    if (t.labelled == 0) return 0.0;
    double sum = 0;
    for (int j = 0; j < kNumCocoJoints; ++j) {
        if (t.visibility[j] <= 0 || !d.joints[j].valid) continue;
        const double k = 2 * kCocoKeypointSigma[static_cast<std::size_t>(j)];
        sum += std::exp(-(d.joints[j].pixel - t.keypoints[j]).squaredNorm() / (2 * t.area * k * k));
    }
    return sum / t.labelled;
}

KeypointScore ScoreImage(const AnnotatedImage& truth, const std::vector<Skeleton2D>& poses, double min_oks) {
    KeypointScore s;
    s.annotated = truth.people.size();
    s.detections = poses.size();
    std::vector<std::size_t> order(poses.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return poses[a].score > poses[b].score; });
    std::vector<char> taken(truth.people.size(), 0);
    for (std::size_t i : order) {
        int best = -1;
        double best_oks = min_oks;
        bool near_taken = false;
        for (std::size_t g = 0; g < truth.people.size(); ++g) {
            const double o = Oks(truth.people[g], poses[i]);
            if (o < min_oks) continue;
            if (taken[g]) {
                near_taken = true;
                continue;
            }
            if (o >= best_oks) best_oks = o, best = static_cast<int>(g);
        }
        if (best >= 0) {
            taken[static_cast<std::size_t>(best)] = 1;
            ++s.matched;
            s.oks_sum += best_oks;
        } else if (near_taken) {
            ++s.duplicates;
        } else {
            ++s.unmatched;
        }
    }
    return s;
}

std::vector<ImageScore> ScoreEstimator(const std::filesystem::path& annotations,
                                       const std::function<std::vector<Skeleton2D>(const ColorImage&)>& estimate,
                                       double min_oks) {
    std::vector<ImageScore> out;
    for (const AnnotatedImage& im : LoadKeypointAnnotations(annotations)) {
        const ColorImage rgb = io::ReadColor(im.file);
        if (rgb.width() != im.width || rgb.height() != im.height)
            PERCEPT_THROW("{} is {}x{}, its annotation says {}x{}", im.file.string(), rgb.width(), rgb.height(),
                          im.width, im.height);
        const auto t0 = std::chrono::steady_clock::now();
        const auto poses = estimate(rgb);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        out.push_back({im.file, im.width, im.height, ScoreImage(im, poses, min_oks), s});
    }
    return out;
}

std::vector<std::pair<std::string, std::vector<std::filesystem::path>>> Pose2dSets(const std::filesystem::path& data) {
    namespace fs = std::filesystem;
    std::vector<fs::path> dirs;
    for (const auto& e : fs::directory_iterator(data))
        if (e.is_directory()) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
    std::vector<std::pair<std::string, std::vector<fs::path>>> sets;
    for (const fs::path& dir : dirs) {
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(dir))
            if (e.path().extension() == ".json") files.push_back(e.path());
        if (files.empty()) continue;
        std::sort(files.begin(), files.end());
        sets.emplace_back(dir.filename().string(), std::move(files));
    }
    return sets;
}

Pose2dReport RunPose2d(const std::filesystem::path& data, const Estimate2D& estimate,
                       const std::vector<std::pair<std::filesystem::path, int>>& counted, double min_oks) {
    Pose2dReport r;
    for (const auto& [name, files] : Pose2dSets(data)) {
        Pose2dSet set;
        set.name = name;
        for (const auto& file : files)
            for (auto& image : ScoreEstimator(file, estimate, min_oks)) {
                set.total += image.score;
                r.seconds += image.seconds;
                ++r.images;
                set.images.push_back(std::move(image));
            }
        r.total += set.total;
        r.sets.push_back(std::move(set));
    }
    if (r.images == 0) PERCEPT_THROW("{} holds no folder with a COCO-style .json annotation file", data.string());
    for (const auto& [photo, people] : counted)
        r.counted.push_back({photo, people, estimate(io::ReadColor(photo)).size()});
    return r;
}

std::string Pose2dMarkdown(const Pose2dReport& r) {
    std::string md = "| set | image | size | annotated | matched | mean OKS | twice | other | ms |\n"
                     "|---|---|---|---|---|---|---|---|---|\n";
    auto totals = [](const std::string& name, const KeypointScore& s, const std::string& ms) {
        return fmt::format("| **{}** | | | **{}** | **{}** | **{:.2f}** | **{}** | **{}** |{}|\n", name, s.annotated,
                           s.matched, s.MeanOks(), s.duplicates, s.unmatched, ms);
    };
    for (const Pose2dSet& set : r.sets) {
        for (const ImageScore& i : set.images)
            md += fmt::format("| {} | {} | {}x{} | {} | {} | {:.2f} | {} | {} | {:.0f} |\n", set.name,
                              i.file.filename().string(), i.width, i.height, i.score.annotated, i.score.matched,
                              i.score.MeanOks(), i.score.duplicates, i.score.unmatched, 1000 * i.seconds);
        md += totals(set.name, set.total, " ");
    }
    md += totals("all", r.total, fmt::format(" **{:.0f}** ", r.MsPerImage())) + "\n";
    if (!r.counted.empty()) {
        std::string counts;
        int right = 0;
        for (const CountedPhoto& c : r.counted) {
            counts += fmt::format("{}{} of {}", counts.empty() ? "" : ", ", c.found, c.people);
            right += static_cast<int>(c.found) == c.people;
        }
        md += fmt::format("The six face-api sample photos (group photos, people counted): {} — {} of {} counted right.\n",
                          counts, right, r.counted.size());
    }
    return md;
}

}  // namespace percept::eval
