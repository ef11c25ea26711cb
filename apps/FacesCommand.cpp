// percept faces: face descriptors of photos (dlib's detector, landmarks and alignment, then the
// 128-D metric ResNet), as text or JSON.
#include "Commands.hpp"

#include "percept/core/Error.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/reid/FaceEmbedder.hpp"
#include "percept/reid/FaceFinder.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>

namespace percept::apps {
namespace {

struct EmbedOptions {
    std::vector<std::string> images;
    bool json = false, whole_image = false;
    int upsample = reid::FaceFinderConfig{}.upsample;
    double min_score = reid::FaceFinderConfig{}.min_score;
    std::string landmark_model = reid::FaceFinderConfig{}.landmark_model;
};

int RunEmbed(const EmbedOptions& o) {
    reid::FaceEmbedder embedder;
    reid::FaceFinderConfig fc;
    fc.upsample = o.upsample;
    fc.min_score = o.min_score;
    fc.landmark_model = o.landmark_model;
    const reid::FaceFinder finder(fc);
    nlohmann::json all = nlohmann::json::array();
    for (const auto& path : o.images) {
        const ColorImage im = io::ReadColor(path);
        auto found = finder.Find(im);
        nlohmann::json entry = {{"image", path}, {"faces", nlohmann::json::array()}};
        std::vector<std::string> how;
        if (o.whole_image) {
            // One face crop: its strongest face aligned, else the whole image as the chip.
            if (found.size() > 1) found.resize(1);
            if (found.empty()) {
                reid::FoundFace whole;
                whole.box = {0, 0, im.width(), im.height()};
                whole.chip = im;
                found.push_back(std::move(whole));
                how.push_back("whole");
            } else {
                how.push_back("aligned");
            }
        } else {
            how.assign(found.size(), "aligned");
        }
        std::vector<const ColorImage*> chips;
        for (const auto& f : found) chips.push_back(&f.chip);
        const auto emb = embedder.Embed(chips);
        if (!o.json) std::cout << fmt::format("{}: {} face{}\n", path, found.size(), found.size() == 1 ? "" : "s");
        for (std::size_t k = 0; k < found.size(); ++k) {
            const auto& f = found[k];
            nlohmann::json face = {{"box", {f.box.x, f.box.y, f.box.width, f.box.height}},
                                   {"score", f.score},
                                   {"chip", how[k]},
                                   {"embedding", std::vector<float>(emb[k].begin(), emb[k].end())}};
            if (how[k] == "aligned") {
                nlohmann::json lm = nlohmann::json::array();
                for (const auto& p : f.landmarks) lm.push_back({p.x(), p.y()});
                face["landmarks"] = lm;
            }
            entry["faces"].push_back(face);
            if (!o.json)
                std::cout << fmt::format("  face {}: box ({}, {}) {}x{}, score {:.2f}, {} chip, embedding [{:.4f}, {:.4f}, "
                                         "{:.4f}, ...]\n",
                                         k, f.box.x, f.box.y, f.box.width, f.box.height, f.score, how[k], emb[k][0],
                                         emb[k][1], emb[k][2]);
        }
        all.push_back(entry);
    }
    if (o.json) std::cout << all.dump(1) << "\n";
    return kOk;
}

}  // namespace

void AddFacesCommand(CLI::App& app, Runner& run) {
    CLI::App* cmd = app.add_subcommand("faces", "Faces for re-identification: descriptors of the faces in photos (docs/reid.md).");
    cmd->require_subcommand(1);
    auto o = std::make_shared<EmbedOptions>();
    CLI::App* embed = cmd->add_subcommand(
        "embed", "Print, per image, the faces found (box, detector score, 68 landmarks) and their 128-D descriptors: "
                 "dlib's HOG face detector, its 68-point landmarks and 150x150 alignment, dlib's metric ResNet "
                 "(face-api's weights). Two faces closer than 0.6 (L2) are typically one person.");
    embed->add_option("images", o->images, "8-bit photos (JPEG, PNG)")->required()->check(CLI::ExistingFile);
    embed->add_flag("--json", o->json, "print JSON: a list of {image, faces: [{box: [x, y, w, h], score, chip, "
                                       "landmarks, embedding: [128 floats]}]}");
    embed->add_flag("--whole-image", o->whole_image,
                    "each image is one face crop: its strongest face aligned, else the whole image as the chip "
                    "(padded to a square and resized to 150x150)");
    embed->add_option("--upsample", o->upsample, "times the image is doubled before detection (the detector's "
                                                 "smallest face is ~80 px; 0..3)")
        ->capture_default_str()->check(CLI::Range(0, 3));
    embed->add_option("--min-score", o->min_score, "drop detections below this SVM margin")->capture_default_str();
    embed->add_option("--landmark-model", o->landmark_model, "dlib's 68-point shape predictor")->capture_default_str();
    embed->callback([&run, o] { run = [o] { return RunEmbed(*o); }; });
}

}  // namespace percept::apps
