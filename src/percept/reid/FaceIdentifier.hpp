#pragma once
/// Who is this track? Long-term re-identification from faces (seed Sec. 5.2.4-5.2.5).
///
/// The master keeps the known identities (the gallery: named people enrolled offline and
/// people learnt online) and, for each live track that has no identity yet, the probability
/// that it is each known identity or a new person. Every face a track sees updates the table
/// by Bayes' rule (Eq. 5.3) with the distance to each identity's closest face (Eq. 5.4) as the
/// observation, then Sinkhorn iteration makes every track's row and every identity's column
/// sum to 1 (Eq. 5.1-5.2), with the "new person" column and the "not tracked" row free. A
/// track takes the identity whose probability exceeds `accept_probability` (0.95).
///
/// Algorithm 4's bookkeeping: an identity taken by a live track leaves the candidates (no other
/// track can take it), and returns, with the track's new faces, when the track ends; a track
/// decided as a new person creates an identity the same way.
///
/// Eq. 5.5 as applied here: the observation is the vector of distances d_ij to every
/// candidate j. Under "track i is j", d_ij follows N_p and the others N_n; under "new
/// person", all follow N_n. Dividing every hypothesis by the common product of N_n leaves the
/// factor N_p(d_ij) / N_n(d_ij) for candidate j and c for the new-person column: the seed's
/// three cases, written so that the number of candidates does not bias the row.
///
/// The two baselines of the seed's Table 5.2 run through the same bookkeeping:
/// - kMajorityVote ("thresholding"): each face votes for its nearest candidate closer than the
///   distance threshold, or for "new"; after `vote_faces` faces the majority decides;
/// - kNearestNeighbour: the first face decides, nearest candidate under the threshold or new.

#include "percept/reid/FaceEmbedder.hpp"
#include "percept/reid/SkewNormal.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace percept::reid {

using IdentityId = std::int64_t;  ///< > 0; 0 stands for "a new person" in posteriors
using TrackKey = std::uint64_t;   ///< the tracker's track id

/// N_p and N_n of Eq. 5.5: the same-person and different-person distance distributions. The
/// defaults are the shipped fit: `percept faces fit-likelihood ../shared/data/faces_bbt_dev/images
/// --cluster ../shared/data/faces_dlib/bald_guys.jpg` (8 people, 44 real faces: 100 same-person
/// pairs, mean 0.423, sd 0.071; 846 different-person pairs, mean 0.825, sd 0.077).
struct FaceLikelihood {
    SkewNormal same{0.3644, 0.0916, 1.312};
    SkewNormal different{0.8966, 0.1046, -1.647};
    /// log N_p(d) - log N_n(d), clamped to +-max (one face never settles an identity alone).
    double LogRatio(double distance, double max_abs = 12.0) const;
    /// The distance between the two means where the densities cross: the equal-prior decision
    /// threshold, used by the baselines.
    double Boundary() const;
};

/// The shipped likelihood (FaceLikelihood's defaults; docs/reid.md).
FaceLikelihood DefaultFaceLikelihood();

struct FaceLikelihoodFit {
    FaceLikelihood likelihood;
    std::vector<double> same, different;  ///< the pair distances it was fitted to
};
/// Fits N_p to every same-identity pair of descriptors and N_n to every different-identity
/// pair (maximum likelihood). Throws percept::Error with fewer than 2 identities or 3 pairs of
/// either kind.
FaceLikelihoodFit FitFaceLikelihood(const std::vector<std::vector<FaceEmbedding>>& identities);

/// The likelihood file `percept faces fit-likelihood` writes (JSON: format, version, descriptor,
/// same and different as {location, scale, shape}, pair counts). Throws percept::Error naming
/// the file when it is unreadable, of another format or descriptor, or its distributions are
/// not finite, have a scale <= 0, or do not put same-person pairs closer than different ones.
FaceLikelihood ReadFaceLikelihood(const std::filesystem::path& file);
void WriteFaceLikelihood(const std::filesystem::path& file, const FaceLikelihoodFit& fit, const std::string& fitted_on);
/// The descriptor every likelihood and gallery of this version belongs to.
inline constexpr const char* kFaceDescriptorName = "dlib_face_recognition_resnet_model_v1 (face-api 1.7.15 weights)";

enum class IdentifyMethod { kBayesian, kMajorityVote, kNearestNeighbour };
const char* MethodName(IdentifyMethod m);

struct FaceIdentifierConfig {
    IdentifyMethod method = IdentifyMethod::kBayesian;
    FaceLikelihood likelihood = DefaultFaceLikelihood();
    double new_person_weight = 1.0;   ///< c of Eq. 5.5 (the seed: 1)
    double accept_probability = 0.95; ///< Sec. 5.2.5
    /// Per face, see FaceLikelihood::LogRatio; chosen on the fitting sets' own sequences in
    /// both folds of `percept eval faces` (docs/results-faces.md).
    double max_log_ratio = 12.0;
    int sinkhorn_iterations = 200;
    double sinkhorn_tolerance = 1e-6;  ///< largest row or column sum error
    /// Baselines: a face matches a candidate closer than this (0: the likelihood's Boundary()).
    double distance_threshold = 0.0;
    int vote_faces = 5;  ///< kMajorityVote: faces per decision
    /// Faces kept per identity (the most recent); the distance is to the closest of them.
    std::size_t max_faces_per_identity = 32;
};

struct TrackIdentity {
    enum class State { kUndecided, kKnown, kNew };
    State state = State::kUndecided;
    IdentityId identity = 0;           ///< when decided
    double probability = 0;            ///< of the decision (Bayesian: posterior; votes: share)
    std::size_t faces = 0;             ///< faces the track has seen
    std::size_t faces_at_decision = 0;
};

struct KnownIdentity {
    IdentityId id = 0;
    std::string name;                  ///< may be empty (learnt online)
    std::vector<FaceEmbedding> faces;
};

class FaceIdentifier {
public:
    explicit FaceIdentifier(FaceIdentifierConfig config = {});
    FaceIdentifier(FaceIdentifier&&) noexcept;
    FaceIdentifier& operator=(FaceIdentifier&&) noexcept;
    ~FaceIdentifier();

    /// Adds a known identity (from the gallery) or replaces an available one's faces and name.
    /// Throws percept::Error for an id <= 0, no faces, or an identity a live track holds.
    void AddKnown(KnownIdentity identity);
    /// Forgets an identity that no live track holds (false when unknown or held).
    bool Forget(IdentityId id);

    /// A face seen by `track` (a new track starts here). Returns the track's identity after
    /// the update. Non-finite descriptors are ignored (counted in rejected_faces()).
    TrackIdentity Observe(TrackKey track, const FaceEmbedding& face);
    /// The track ended (Algorithm 4, lines 15-17): its identity, with the faces it saw, is a
    /// candidate again; an undecided track's faces are dropped. Unknown tracks are ignored.
    void EndTrack(TrackKey track);

    std::optional<TrackIdentity> Identity(TrackKey track) const;
    /// An undecided track's posterior row: (identity, probability), 0 for "new person";
    /// empty for an unknown or decided track.
    std::vector<std::pair<IdentityId, double>> Posterior(TrackKey track) const;

    /// Every known identity (held ones included), by id.
    const std::map<IdentityId, KnownIdentity>& known() const;
    /// Every known identity with the faces it would have if every live track ended now (those
    /// of the track holding it added, as EndTrack does), without ending any: what a gallery
    /// saved now should hold.
    std::vector<KnownIdentity> Snapshot() const;
    std::size_t live_tracks() const;
    std::size_t rejected_faces() const;
    const FaceIdentifierConfig& config() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace percept::reid
