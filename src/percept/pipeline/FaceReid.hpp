#pragma once
/// Re-identification in the master: the faces the nodes saw are put on the skeleton tracks
/// whose heads they are at, and the Bayesian face identifier (reid::FaceIdentifier) gives each
/// track a stable identity that survives the track: when a person is lost and a new track
/// starts, it takes the old identity (and the gallery name) back (seed chapter 5).

#include "percept/core/Track.hpp"
#include "percept/reid/FaceFinder.hpp"
#include "percept/reid/FaceIdentifier.hpp"
#include "percept/reid/SimulatedFaces.hpp"

#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace percept::pipeline {

struct FaceReidConfig {
    bool enabled = true;
    /// A face goes to the track whose head (nose, else the mean of eyes and ears) is nearest,
    /// when within this distance (m) and no other track's head is; else it is dropped. A face
    /// seen by a camera without depth is a ray: the distance is the head's from the ray (two
    /// people on one line of sight make it ambiguous, and it is dropped).
    double head_gate_m = 0.3;
    /// A gallery (reid::Gallery) whose people are candidates from the start, with their names;
    /// empty: the master learns people online only.
    std::string gallery;
    /// At the end of a run, write every identity (the gallery's and those learnt online, each
    /// with the faces the identifier keeps) back to `gallery`, created when missing: the next
    /// run knows the people this one met. Off by default: it stores biometric data.
    bool save_gallery = false;
    reid::FaceIdentifierConfig identifier;
    /// The file `identifier.likelihood` was read from (`faces.likelihood`); empty: the shipped fit.
    std::string likelihood_file;
    /// With the oracle estimator (simulations, ground truth), nodes send simulated faces of the
    /// people they see frontally (reid::SimulatedFaces): the simulator's bodies have no faces.
    bool simulate = true;
    reid::SimulatedFacesConfig simulated;
    /// With MoveNet or PoseNet on color images, nodes look for real faces in the
    /// people's head regions (the detector below, dlib's landmarks, the 128-D descriptor) at
    /// most this often per camera (Hz; ~30 ms a face on one core with SSD, docs/reid.md); 0: never.
    double detect_rate_hz = 5.0;
    /// The face detector of the head regions: SSD (face-api's SSD MobileNet v1, the default) or
    /// HOG (dlib's); docs/results-faces.md compares them.
    reid::FaceDetectorKind detector = reid::FaceDetectorKind::kSsd;
};

struct FaceReidStats {
    std::size_t faces = 0;          ///< faces received
    std::size_t assigned = 0;       ///< put on a track
    std::size_t unassigned = 0;     ///< no track's head within the gate: dropped
    std::size_t ambiguous = 0;      ///< two tracks' heads within the gate: dropped
    std::size_t tracks_ended = 0;   ///< tracks that disappeared, their identities returned
    std::size_t saved = 0;          ///< identities written to the gallery at the end (save_gallery)
    std::string save_error;         ///< why saving failed (logged; the run's outputs are kept)
};

class FaceReid {
public:
    /// Loads the gallery when one is configured (throws percept::Error naming a bad file).
    explicit FaceReid(const FaceReidConfig& config);

    /// After the tracker took `out`: ends the identities of tracks no longer in `tracks`, then
    /// gives each of `out`'s faces to the track at its head.
    void Update(const NodeOutput& out, const std::vector<Track>& tracks);
    /// With save_gallery: writes every identity, with the faces its live track has seen so far,
    /// to the gallery (reid::Gallery::Save, one transaction each). A gallery that cannot be
    /// written is logged and recorded in stats().save_error, not thrown: the run's outputs stand.
    void SaveGallery();
    /// Sets stable_id and name of each track that has an identity.
    void Label(std::vector<Track>& tracks) const;

    const reid::FaceIdentifier& identifier() const { return identifier_; }
    /// True while some live track has given a face (its end must be noticed).
    bool active() const { return !seen_.empty(); }
    const FaceReidStats& stats() const { return stats_; }

private:
    FaceReidConfig config_;
    reid::FaceIdentifier identifier_;
    std::set<std::int64_t> seen_;  // tracks that have given the identifier a face, still live
    FaceReidStats stats_;
};

/// A track's head in the world frame: the nose, else the mean of its valid eyes and ears;
/// nullopt without a skeleton or head joints.
std::optional<Eigen::Vector3d> TrackHead(const Track& track);

}  // namespace percept::pipeline
