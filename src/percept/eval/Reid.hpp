#pragma once
/// Long-term re-identification on sequences built from real face crops (`percept faces eval`,
/// `percept eval faces`): people come and go, each return a new track that shows other photos of
/// the same person; the identifier must give back the person's identity, and a first-time
/// visitor a new one. Scored as the seed's Table 5.2: success, failure, re-id time, recover
/// rate; Bayesian against the thresholding (majority vote) and nearest-neighbour baselines.

#include "percept/eval/Metrics.hpp"
#include "percept/reid/FaceEmbedder.hpp"
#include "percept/reid/FaceIdentifier.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace percept::reid {
class FaceFinder;
}

namespace percept::eval {

/// Descriptors of people, one list per identity.
struct FaceIdentitySet {
    std::vector<std::string> names;
    std::vector<std::vector<reid::FaceEmbedding>> faces;
    std::size_t aligned = 0;  ///< crops in which a face was found and aligned (the rest taken whole)
    double seconds = 0;       ///< detection, alignment and embedding, wall time
    std::size_t crops() const;
};
/// A folder of identity subfolders (one person each, photos or face crops): per image, its
/// strongest face aligned (`finder` given), else the whole image as the chip. Unreadable
/// images throw percept::Error naming the file.
FaceIdentitySet EmbedIdentityFolders(const std::filesystem::path& dir, reid::FaceEmbedder& embedder,
                                     const reid::FaceFinder* finder);

struct ReidSequenceConfig {
    int sequences = 300;
    std::uint64_t seed = 1;
    /// Visits per person (the first and the returns), each showing photos the earlier visits
    /// did not show (so a return is never matched by a photo seen before).
    int max_visits = 3;
    int min_frames = 4, max_frames = 12;  ///< frames per visit
    double face_visible = 0.6;            ///< chance that a frame of a visit shows a face
    int concurrent = 2;                   ///< people in the room at once
};

/// Per method, over every sequence.
struct ReidScore {
    std::string method;
    std::size_t tracks = 0;
    std::size_t returns = 0;    ///< tracks of a person who already has an identity
    std::size_t success = 0;    ///< returns given their own identity
    std::size_t failure = 0;    ///< tracks given another person's identity
    std::size_t duplicate = 0;  ///< returns declared a new person (a second identity)
    std::size_t undecided = 0;  ///< tracks that ended without a decision
    std::size_t first_right = 0;  ///< first visits declared a new person
    RunningStat reid_faces;     ///< faces seen until a successful re-identification
    RunningStat reid_frames;    ///< frames from a successful return's start to its decision
    double recover_rate() const { return returns ? double(success) / double(returns) : 0.0; }
};

/// Runs every method on the same sequences. `people` needs at least 2 identities, each with
/// at least 1 face. Identities with k faces get min(k, max_visits) visits. `strangers` are
/// enrolled in the gallery before each sequence (known people who never visit): a track
/// given one of them is a failure.
std::vector<ReidScore> RunReidSequences(const std::vector<std::vector<reid::FaceEmbedding>>& people,
                                        const std::vector<reid::FaceIdentifierConfig>& methods,
                                        const ReidSequenceConfig& config = {},
                                        const std::vector<std::vector<reid::FaceEmbedding>>& strangers = {});

/// The three methods of Table 5.2 with one likelihood (the baselines' distance threshold is its
/// Boundary()).
std::vector<reid::FaceIdentifierConfig> TableMethods(const reid::FaceLikelihood& likelihood);

/// The protocol of `config` in words, for reports.
std::string ReidProtocolText(const ReidSequenceConfig& config);

/// A Markdown table of scores.
std::string ReidTable(const std::vector<ReidScore>& scores);

/// A named set of people for cross-validation.
struct NamedPeople {
    std::string name;
    std::vector<std::vector<reid::FaceEmbedding>> people;
};
/// The likelihood fitted on one set, the sequences scored on another (never the same).
struct ReidFold {
    std::string fit_on, scored_on;
    reid::FaceLikelihoodFit fit;
    /// The Bayesian's per-face evidence cap, chosen on sequences of the fitting set among
    /// kEvidenceCaps: the most right decisions, each wrong one costing ten.
    double max_log_ratio = 0;
    std::vector<ReidScore> tuning;  ///< the Bayesian per cap on the fitting set
    std::vector<ReidScore> scores;  ///< TableMethods order
};
inline constexpr double kEvidenceCaps[] = {2, 3, 4, 6, 8, 12};
/// Every ordered pair of distinct sets: fit the likelihood and choose the evidence cap on the
/// first, score the second (with `strangers` in the gallery, see RunReidSequences).
std::vector<ReidFold> CrossValidateReid(const std::vector<NamedPeople>& sets, const ReidSequenceConfig& config = {},
                                        const std::vector<std::vector<reid::FaceEmbedding>>& strangers = {});
/// The folds as Markdown: the fitted distributions, then a table per fold and the sum.
std::string ReidFoldsMarkdown(const std::vector<ReidFold>& folds);

/// People from descriptors and their cluster labels (e.g. eval::ClusterFaces), one per label.
std::vector<std::vector<reid::FaceEmbedding>> GroupByLabel(const std::vector<reid::FaceEmbedding>& faces,
                                                           const std::vector<unsigned long>& labels);

}  // namespace percept::eval
