// percept faces: face descriptors of photos (dlib's detector, landmarks and alignment, then the
// 128-D metric ResNet), the likelihood of the Bayesian identifier, the gallery of known people,
// and re-identification sequences of real crops.
#include "Commands.hpp"

#include "percept/core/Error.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/reid/FaceEmbedder.hpp"
#include "percept/reid/FaceFinder.hpp"
#include "percept/reid/FaceIdentifier.hpp"
#include "percept/reid/Gallery.hpp"
#include "percept/eval/Faces.hpp"
#include "percept/eval/Reid.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>

namespace percept::apps {
namespace {

struct EmbedOptions {
    std::vector<std::string> images;
    bool json = false, whole_image = false;
    std::string detector = reid::ToString(reid::FaceFinderConfig{}.detector);
    int upsample = reid::FaceFinderConfig{}.upsample;
    double min_score = reid::FaceFinderConfig{}.min_score;
    std::string landmark_model = reid::FaceFinderConfig{}.landmark_model;
};

int RunEmbed(const EmbedOptions& o) {
    reid::FaceEmbedder embedder;
    reid::FaceFinderConfig fc;
    fc.detector = reid::ParseFaceDetectorKind(o.detector);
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

struct GalleryOptions {
    std::string gallery, name, likelihood, new_name;
    std::vector<std::string> images, dirs, cluster_photos, stranger_photos;
    std::string out;
    bool json = false, largest = false, whole_image = false;
    int sequences = eval::ReidSequenceConfig{}.sequences;
    std::uint64_t seed = 1;
};

reid::FaceLikelihood LoadLikelihood(const std::string& file) {
    return file.empty() ? reid::DefaultFaceLikelihood() : reid::ReadFaceLikelihood(file);
}

// Identities from folders of identity subfolders and from photos whose faces are clustered.
std::vector<std::vector<reid::FaceEmbedding>> CollectIdentities(const std::vector<std::string>& dirs,
                                                                const std::vector<std::string>& cluster_photos,
                                                                reid::FaceEmbedder& embedder, const reid::FaceFinder& finder) {
    std::vector<std::vector<reid::FaceEmbedding>> people;
    for (const auto& d : dirs) {
        auto set = eval::EmbedIdentityFolders(d, embedder, &finder);
        std::cerr << fmt::format("{}: {} identities, {} images ({} with a face found and aligned)\n", d, set.faces.size(),
                                 set.crops(), set.aligned);
        for (auto& f : set.faces) people.push_back(std::move(f));
    }
    for (const auto& photo : cluster_photos) {
        std::vector<reid::FaceEmbedding> e;
        for (const auto& f : finder.Find(io::ReadColor(photo))) e.push_back(embedder.Embed(f.chip));
        auto groups = eval::GroupByLabel(e, eval::ClusterFaces(e));
        std::cerr << fmt::format("{}: {} faces, {} people by clustering\n", photo, e.size(), groups.size());
        for (auto& g : groups) people.push_back(std::move(g));
    }
    return people;
}

int RunFitLikelihood(const GalleryOptions& o) {
    reid::FaceEmbedder embedder;
    const reid::FaceFinder finder;
    const auto fit = reid::FitFaceLikelihood(CollectIdentities(o.dirs, o.cluster_photos, embedder, finder));
    const auto& l = fit.likelihood;
    std::cout << fmt::format("same person: {} pairs, skew-normal location {:.4f} scale {:.4f} shape {:.3f} (mean {:.3f}, "
                             "sd {:.3f})\ndifferent people: {} pairs, location {:.4f} scale {:.4f} shape {:.3f} (mean "
                             "{:.3f}, sd {:.3f})\nthe densities cross at {:.3f}\n",
                             fit.same.size(), l.same.location, l.same.scale, l.same.shape, l.same.Mean(), l.same.StdDev(),
                             fit.different.size(), l.different.location, l.different.scale, l.different.shape,
                             l.different.Mean(), l.different.StdDev(), l.Boundary());
    if (!o.out.empty()) {
        std::string on;
        for (const auto& d : o.dirs) on += (on.empty() ? "" : ", ") + d;
        for (const auto& d : o.cluster_photos) on += (on.empty() ? "" : ", ") + d + " (clustered)";
        reid::WriteFaceLikelihood(o.out, fit, on);
        std::cout << "wrote " << o.out << "\n";
    }
    return kOk;
}

int RunEnroll(const GalleryOptions& o) {
    reid::FaceEmbedder embedder;
    const reid::FaceFinder finder;
    std::vector<reid::FaceEmbedding> faces;
    for (const auto& path : o.images) {  // every image first: a bad one enrols nothing
        const ColorImage im = io::ReadColor(path);
        auto found = finder.Find(im);
        if (found.size() > 1 && !o.largest)
            PERCEPT_THROW("{} shows {} faces: crop it to the person, or pass --largest to take the largest face", path,
                          found.size());
        if (found.empty() && !o.whole_image)
            PERCEPT_THROW("no face found in {} (too small, turned away, or not a face); pass --whole-image if it is a "
                          "face crop", path);
        const ColorImage* chip = &im;
        if (!found.empty()) {
            const auto largest = std::max_element(found.begin(), found.end(), [](const auto& a, const auto& b) {
                return a.box.width * a.box.height < b.box.width * b.box.height;
            });
            chip = &largest->chip;
        }
        faces.push_back(embedder.Embed(*chip));
    }
    reid::Gallery g(o.gallery);
    const auto id = g.Enroll(o.name, faces, fmt::format("{} image(s)", o.images.size()));
    const auto p = g.Find(std::to_string(id));
    std::cout << fmt::format("{} (person {}): {} face{} added, {} in the gallery\n", p->name, id, faces.size(),
                             faces.size() == 1 ? "" : "s", p->faces);
    return kOk;
}

int RunList(const GalleryOptions& o) {
    const reid::Gallery g(o.gallery, reid::Gallery::Mode::kReadOnly);
    const auto people = g.List();
    if (o.json) {
        nlohmann::json j = nlohmann::json::array();
        for (const auto& p : people)
            j.push_back({{"id", p.id}, {"name", p.name}, {"faces", p.faces}, {"created_ns", p.created_ns},
                         {"updated_ns", p.updated_ns}});
        std::cout << j.dump(1) << "\n";
        return kOk;
    }
    std::cout << fmt::format("{}: {} people\n", o.gallery, people.size());
    for (const auto& p : people)
        std::cout << fmt::format("  {:>5}  {:<30} {} face{}\n", p.id, p.name.empty() ? "(unnamed)" : p.name, p.faces,
                                 p.faces == 1 ? "" : "s");
    return kOk;
}

int RunForget(const GalleryOptions& o) {
    reid::Gallery g(o.gallery);
    if (!g.Forget(o.name)) {
        std::cerr << fmt::format("percept: {} has no person '{}' (see percept faces list)\n", o.gallery, o.name);
        return kFailure;
    }
    std::cout << fmt::format("forgot '{}': every face descriptor of them is deleted from {}\n", o.name, o.gallery);
    return kOk;
}

int RunName(const GalleryOptions& o) {
    reid::Gallery g(o.gallery);
    const auto p = g.Find(o.name);
    if (!p) {
        std::cerr << fmt::format("percept: {} has no person '{}' (see percept faces list)\n", o.gallery, o.name);
        return kFailure;
    }
    g.Name(p->id, o.new_name);
    std::cout << fmt::format("person {} is now '{}'\n", p->id, o.new_name);
    return kOk;
}

int RunIdentify(const GalleryOptions& o) {
    const reid::Gallery g(o.gallery, reid::Gallery::Mode::kReadOnly);
    reid::FaceIdentifierConfig cfg;
    cfg.likelihood = LoadLikelihood(o.likelihood);
    reid::FaceEmbedder embedder;
    const reid::FaceFinder finder;
    const auto known = g.Load();
    nlohmann::json all = nlohmann::json::array();
    for (const auto& path : o.images) {
        // Each photo is identified against the whole gallery; its faces are different people,
        // observed as concurrent tracks so that two faces cannot take one name.
        reid::FaceIdentifier identifier(cfg);
        for (const auto& k : known) identifier.AddKnown(k);
        const auto found = finder.Find(io::ReadColor(path));
        nlohmann::json entry = {{"image", path}, {"faces", nlohmann::json::array()}};
        if (!o.json) std::cout << fmt::format("{}: {} face{}\n", path, found.size(), found.size() == 1 ? "" : "s");
        for (std::size_t k = 0; k < found.size(); ++k) identifier.Observe(k + 1, embedder.Embed(found[k].chip));
        for (std::size_t k = 0; k < found.size(); ++k) {
            const auto r = *identifier.Identity(k + 1);
            std::string name, verdict;
            double p = r.probability;
            if (r.state == reid::TrackIdentity::State::kKnown) {
                name = identifier.known().at(r.identity).name;
                verdict = "known";
            } else if (r.state == reid::TrackIdentity::State::kNew) {
                verdict = "not in the gallery";
            } else {
                verdict = "not sure";
                p = 0;
                for (const auto& [id, q] : identifier.Posterior(k + 1))
                    if (q > p) p = q, name = id == 0 ? "" : identifier.known().at(id).name;
            }
            const auto& b = found[k].box;
            entry["faces"].push_back({{"box", {b.x, b.y, b.width, b.height}}, {"name", name}, {"verdict", verdict},
                                      {"probability", p}});
            if (!o.json)
                std::cout << fmt::format("  face {} at ({}, {}) {}x{}: {}{} (p = {:.3f})\n", k, b.x, b.y, b.width, b.height,
                                         verdict, name.empty() ? "" : ": " + name, p);
        }
        all.push_back(entry);
    }
    if (o.json) std::cout << all.dump(1) << "\n";
    return kOk;
}

int RunReidEval(const GalleryOptions& o) {
    reid::FaceEmbedder embedder;
    const reid::FaceFinder finder;
    const auto people = CollectIdentities(o.dirs, {}, embedder, finder);
    const reid::FaceLikelihood likelihood =
        o.cluster_photos.empty() ? LoadLikelihood(o.likelihood)
                                 : reid::FitFaceLikelihood(CollectIdentities({}, o.cluster_photos, embedder, finder)).likelihood;
    eval::ReidSequenceConfig rc;
    rc.sequences = o.sequences;
    rc.seed = o.seed;
    std::vector<std::vector<reid::FaceEmbedding>> strangers;
    for (const auto& photo : o.stranger_photos)
        for (const auto& f : finder.Find(io::ReadColor(photo))) strangers.push_back({embedder.Embed(f.chip)});
    if (!strangers.empty()) std::cerr << fmt::format("{} strangers in the gallery\n", strangers.size());
    const auto scores = eval::RunReidSequences(people, eval::TableMethods(likelihood), rc, strangers);
    std::cout << eval::ReidTable(scores);
    return kOk;
}

}  // namespace

void AddFacesCommand(CLI::App& app, Runner& run) {
    CLI::App* cmd = app.add_subcommand("faces", "Faces for re-identification: descriptors of the faces in photos (docs/reid.md).");
    cmd->require_subcommand(1);
    auto o = std::make_shared<EmbedOptions>();
    CLI::App* embed = cmd->add_subcommand(
        "embed", "Print, per image, the faces found (box, detector score, 68 landmarks) and their 128-D descriptors: "
                 "face-api's SSD MobileNet v1 face detector (dlib's HOG where SSD finds none, or with --detector hog), "
                 "dlib's 68-point landmarks and 150x150 alignment, dlib's metric ResNet (face-api's weights). Two "
                 "faces closer than 0.6 (L2) are typically one person.");
    embed->add_option("images", o->images, "8-bit photos (JPEG, PNG)")->required()->check(CLI::ExistingFile);
    embed->add_flag("--json", o->json, "print JSON: a list of {image, faces: [{box: [x, y, w, h], score, chip, "
                                       "landmarks, embedding: [128 floats]}]}");
    embed->add_flag("--whole-image", o->whole_image,
                    "each image is one face crop: its strongest face aligned, else the whole image as the chip "
                    "(padded to a square and resized to 150x150)");
    embed->add_option("--detector", o->detector, "ssd (face-api's SSD MobileNet v1; HOG where it finds none) or hog "
                                                 "(dlib's HOG + linear SVM)")
        ->capture_default_str()->check(CLI::IsMember({"ssd", "hog"}));
    embed->add_option("--upsample", o->upsample, "HOG: times the image is doubled before detection (its "
                                                 "smallest face is ~80 px; 0..3)")
        ->capture_default_str()->check(CLI::Range(0, 3));
    embed->add_option("--min-score", o->min_score, "HOG: drop detections below this SVM margin")->capture_default_str();
    embed->add_option("--landmark-model", o->landmark_model, "dlib's 68-point shape predictor")->capture_default_str();
    embed->callback([&run, o] { run = [o] { return RunEmbed(*o); }; });

    auto g = std::make_shared<GalleryOptions>();
    CLI::App* fit = cmd->add_subcommand(
        "fit-likelihood", "Fit the identifier's same-person and different-person distance distributions (skew-normals, "
                          "maximum likelihood) to every pair of faces of the given people.");
    fit->add_option("dirs", g->dirs, "folders of identity subfolders (one person each)")->check(CLI::ExistingDirectory);
    fit->add_option("--cluster", g->cluster_photos, "photos of several people, several photos each: their faces are "
                                                    "clustered into people (edges below 0.6)")->check(CLI::ExistingFile);
    fit->add_option("--out", g->out, "write the likelihood file here (for --likelihood)");
    fit->callback([&run, g, fit] {
        if (g->dirs.empty() && g->cluster_photos.empty()) throw CLI::ValidationError("fit-likelihood needs folders or --cluster photos");
        run = [g] { return RunFitLikelihood(*g); };
    });

    CLI::App* enroll = cmd->add_subcommand("enroll", "Add a named person's faces to a gallery (created when missing). "
                                                     "Each image must show one face; nothing is enrolled if one does not.");
    enroll->add_option("--gallery", g->gallery, "the gallery (SQLite)")->required();
    enroll->add_option("--name", g->name, "the person's name (case-insensitive; an existing name gets the new faces)")->required();
    enroll->add_option("images", g->images, "photos of the person")->required()->check(CLI::ExistingFile);
    enroll->add_flag("--largest", g->largest, "take the largest face of an image that shows several");
    enroll->add_flag("--whole-image", g->whole_image, "an image with no face found is taken whole as a face crop");
    enroll->callback([&run, g] { run = [g] { return RunEnroll(*g); }; });

    CLI::App* list = cmd->add_subcommand("list", "List the people of a gallery (id, name, faces).");
    list->add_option("--gallery", g->gallery, "the gallery (SQLite)")->required()->check(CLI::ExistingFile);
    list->add_flag("--json", g->json, "print JSON");
    list->callback([&run, g] { run = [g] { return RunList(*g); }; });

    CLI::App* forget = cmd->add_subcommand("forget", "Delete a person and every face descriptor of them from a gallery, "
                                                     "for good (the file and its log are overwritten).");
    forget->add_option("--gallery", g->gallery, "the gallery (SQLite)")->required()->check(CLI::ExistingFile);
    forget->add_option("person", g->name, "name or id")->required();
    forget->callback([&run, g] { run = [g] { return RunForget(*g); }; });
    CLI::App* name = cmd->add_subcommand("name", "Name (or rename) a person of a gallery, e.g. one the master learnt "
                                                 "online and saved (faces.save_gallery)");
    name->add_option("--gallery", g->gallery, "the gallery (SQLite)")->required()->check(CLI::ExistingFile);
    name->add_option("person", g->name, "current name or id (percept faces list)")->required();
    name->add_option("new-name", g->new_name, "the name to give")->required();
    name->callback([&run, g] { run = [g] { return RunName(*g); }; });

    CLI::App* identify = cmd->add_subcommand("identify", "Name the people in photos from a gallery (Bayesian identifier, "
                                                         "each photo's faces taken as different people).");
    identify->add_option("--gallery", g->gallery, "the gallery (SQLite)")->required()->check(CLI::ExistingFile);
    identify->add_option("images", g->images, "photos")->required()->check(CLI::ExistingFile);
    identify->add_option("--likelihood", g->likelihood, "a likelihood file from fit-likelihood (default: the shipped one)")
        ->check(CLI::ExistingFile);
    identify->add_flag("--json", g->json, "print JSON: [{image, faces: [{box, name, verdict, probability}]}]");
    identify->callback([&run, g] { run = [g] { return RunIdentify(*g); }; });

    CLI::App* ev = cmd->add_subcommand(
        "eval", "Re-identification on sequences built from real face crops: people visit in random order and come back "
                "with other photos; Bayesian identifier against majority vote and nearest neighbour (success, failure, "
                "re-id time, recover rate). Fit the likelihood on other people (--fit-cluster or --likelihood).");
    ev->add_option("dirs", g->dirs, "folders of identity subfolders to score")->required()->check(CLI::ExistingDirectory);
    auto* lik = ev->add_option("--likelihood", g->likelihood, "a likelihood file fitted on other people (default: the "
                                                              "shipped one, fitted on faces_bbt_dev and bald_guys.jpg)")
                    ->check(CLI::ExistingFile);
    ev->add_option("--fit-cluster", g->cluster_photos, "fit the likelihood on the clustered faces of these photos")
        ->check(CLI::ExistingFile)->excludes(lik);
    ev->add_option("--strangers", g->stranger_photos, "photos of other people: each face found is enrolled as a known "
                                                      "person who never visits")->check(CLI::ExistingFile);
    ev->add_option("--sequences", g->sequences, "sequences to run")->capture_default_str()->check(CLI::Range(1, 100000));
    ev->add_option("--seed", g->seed, "seed of the sequences")->capture_default_str();
    ev->callback([&run, g] { run = [g] { return RunReidEval(*g); }; });
}

}  // namespace percept::apps
