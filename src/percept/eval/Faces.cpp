#include "percept/eval/Faces.hpp"

#include "percept/eval/Reid.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Statistics.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/reid/HeadRegion.hpp"

#include <dlib/clustering.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <regex>

namespace percept::eval {
namespace fs = std::filesystem;

const std::vector<reid::PixelBox>& BbtGroupShotBoxes() {
    static const std::vector<reid::PixelBox> boxes = {{48, 253, 104, 129}, {260, 227, 76, 117}, {466, 165, 88, 130},
                                                      {234, 36, 84, 119},  {577, 65, 84, 105},  {84, 14, 79, 132}};
    return boxes;
}

std::vector<unsigned long> ClusterFaces(const std::vector<reid::FaceEmbedding>& faces, double threshold) {
    std::vector<dlib::sample_pair> edges;
    for (std::size_t i = 0; i < faces.size(); ++i)
        for (std::size_t j = i; j < faces.size(); ++j)
            if (reid::EmbeddingDistance(faces[i], faces[j]) < threshold) edges.emplace_back(i, j);
    std::vector<unsigned long> labels;
    dlib::chinese_whispers(edges, labels);  // deterministic: dlib seeds its own generator
    labels.resize(faces.size());
    return labels;
}

FaceIdentityScore ScoreFaceIdentities(const fs::path& dir, reid::FaceEmbedder& embedder, const reid::FaceFinder* finder,
                                      double threshold) {
    const FaceIdentitySet set = EmbedIdentityFolders(dir, embedder, finder);
    FaceIdentityScore s;
    s.threshold = threshold;
    s.identities = set.faces.size();
    s.aligned = set.aligned;
    std::vector<reid::FaceEmbedding> faces;
    std::vector<int> who;
    for (std::size_t p = 0; p < set.faces.size(); ++p)
        for (const auto& f : set.faces[p]) faces.push_back(f), who.push_back(static_cast<int>(p));
    const double seconds = set.seconds;
    s.crops = faces.size();
    std::vector<double> same, different;  // -distance, so that higher means "same"
    std::size_t right = 0, pairs = 0;
    for (std::size_t i = 0; i < faces.size(); ++i)
        for (std::size_t j = i + 1; j < faces.size(); ++j) {
            const double d = reid::EmbeddingDistance(faces[i], faces[j]);
            const bool is_same = who[i] == who[j];
            (is_same ? s.same : s.different).Add(d);
            (is_same ? same : different).push_back(-d);
            right += (d < threshold) == is_same;
            ++pairs;
        }
    s.auc = RocAuc(same, different);
    s.accuracy_at_threshold = pairs ? double(right) / double(pairs) : 0.0;
    const auto labels = ClusterFaces(faces, threshold);
    std::map<unsigned long, std::map<int, std::size_t>> members;
    for (std::size_t i = 0; i < labels.size(); ++i) ++members[labels[i]][who[i]];
    s.clusters = members.size();
    std::size_t pure = 0;
    for (const auto& [label, m] : members) {
        std::size_t best = 0;
        for (const auto& [id, n] : m) best = std::max(best, n);
        pure += best;
    }
    s.cluster_purity = faces.empty() ? 0.0 : double(pure) / double(faces.size());
    s.ms_per_face = faces.empty() ? 0.0 : 1000 * seconds / double(faces.size());
    return s;
}

std::vector<LabelledFaces> ReadImglabXml(const fs::path& xml) {
    std::ifstream in(xml);
    if (!in) PERCEPT_THROW("cannot read {}", xml.string());
    static const std::regex image_re(R"(<image\s+file='([^']+)')");
    static const std::regex box_re(R"(<box\s+top='(-?\d+)'\s+left='(-?\d+)'\s+width='(\d+)'\s+height='(\d+)')");
    static const std::regex part_re(R"(<part\s+name='(\d+)'\s+x='(-?\d+)'\s+y='(-?\d+)')");
    std::vector<LabelledFaces> out;
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.size() > 4096) PERCEPT_THROW("{}:{}: a line of over 4096 characters: not an imglab file", xml.string(), n);
        std::smatch m;
        if (std::regex_search(line, m, image_re)) {
            const fs::path rel(m[1].str());
            if (rel.is_absolute() || std::any_of(rel.begin(), rel.end(), [](const fs::path& c) { return c == ".."; }))
                PERCEPT_THROW("{}:{}: image path '{}' is not beside the file", xml.string(), n, rel.string());
            out.push_back({xml.parent_path() / rel, {}, {}});
        } else if (std::regex_search(line, m, box_re)) {
            if (out.empty()) PERCEPT_THROW("{}:{}: a box before any image", xml.string(), n);
            out.back().boxes.push_back({std::stoi(m[2]), std::stoi(m[1]), std::stoi(m[3]), std::stoi(m[4])});
            out.back().landmarks.emplace_back();
        } else if (std::regex_search(line, m, part_re)) {
            if (out.empty() || out.back().boxes.empty()) PERCEPT_THROW("{}:{}: a part outside a box", xml.string(), n);
            out.back().landmarks.back().emplace_back(std::stof(m[2]), std::stof(m[3]));
        }
    }
    for (const auto& f : out)
        for (const auto& l : f.landmarks)
            if (!l.empty() && l.size() != 68)
                PERCEPT_THROW("{}: a box of {} has {} parts, not 68", xml.string(), f.image.filename().string(), l.size());
    return out;
}

namespace {
// The labelled box `found` matches: the unmatched one of highest IoU >= 0.5, or -1.
int MatchLabelled(const reid::PixelBox& found, const std::vector<reid::PixelBox>& boxes, std::vector<char>& taken,
                  double* iou_out = nullptr) {
    int best = -1;
    double best_iou = 0.5;
    for (std::size_t k = 0; k < boxes.size(); ++k)
        if (const double iou = reid::BoxIou(found, boxes[k]); !taken[k] && iou >= best_iou) best_iou = iou, best = static_cast<int>(k);
    if (best >= 0) taken[static_cast<std::size_t>(best)] = 1;
    if (iou_out) *iou_out = best_iou;
    return best;
}
double SecondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

HeadRegionFaceScore ScoreHeadRegionFaces(const std::vector<LabelledFaces>& images,
                                         const std::vector<std::vector<Skeleton2D>>& people,
                                         const reid::FaceFinder& finder) {
    PERCEPT_ENSURE(images.size() == people.size(), "head region faces: {} images, {} skeleton lists", images.size(),
                   people.size());
    HeadRegionFaceScore s;
    double seconds = 0;
    for (std::size_t i = 0; i < images.size(); ++i) {
        const ColorImage im = io::ReadColor(images[i].image);
        std::vector<char> taken(images[i].boxes.size(), 0);
        ++s.images;
        for (const auto& person : people[i]) {
            ++s.people;
            const auto region = reid::HeadRegionFromJoints(person, im.width(), im.height());
            if (!region) continue;
            ++s.regions;
            const auto t0 = std::chrono::steady_clock::now();
            const auto found = finder.Find(im, region);
            seconds += SecondsSince(t0);
            if (found.empty()) continue;
            ++s.found;
            if (images[i].boxes.empty()) continue;
            (MatchLabelled(found.front().box, images[i].boxes, taken) >= 0 ? s.matched : s.unmatched) += 1;
        }
    }
    s.ms_per_region = s.regions ? 1000 * seconds / double(s.regions) : 0.0;
    return s;
}

FaceDetectionScore ScoreFaceDetection(const std::vector<LabelledFaces>& truth, const reid::FaceFinder& finder,
                                      std::vector<ColorImage>* chips) {
    FaceDetectionScore s;
    double seconds = 0;
    for (const auto& t : truth) {
        const ColorImage im = io::ReadColor(t.image);
        const auto t0 = std::chrono::steady_clock::now();
        const auto found = finder.Find(im);
        seconds += SecondsSince(t0);
        ++s.images;
        s.labelled += t.boxes.size();
        s.detections += found.size();
        if (chips)
            for (const auto& f : found) chips->push_back(f.chip);
        std::vector<char> taken(t.boxes.size(), 0);
        for (const auto& f : found) {  // strongest first
            double best_iou = 0;
            const int best = MatchLabelled(f.box, t.boxes, taken, &best_iou);
            if (best < 0) continue;
            ++s.matched;
            s.iou.Add(best_iou);
            const auto& lm = t.landmarks[static_cast<std::size_t>(best)];
            if (lm.size() == 68) {
                double sum = 0;
                for (int k = 0; k < 68; ++k) sum += (f.landmarks[static_cast<std::size_t>(k)] - lm[static_cast<std::size_t>(k)]).norm();
                const auto& b = t.boxes[static_cast<std::size_t>(best)];
                s.landmark_error_rel.Add(sum / 68 / std::max(1.0, std::sqrt(double(b.width) * b.height)));
            }
        }
    }
    s.ms_per_image = s.images ? 1000 * seconds / double(s.images) : 0.0;
    return s;
}

}  // namespace percept::eval
