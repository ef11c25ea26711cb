#pragma once
/// The face stages of re-identification on real photos (`percept eval faces`): face detection
/// against hand-labelled boxes, and the descriptor's separation of identities (same against
/// different pairs, ROC AUC, clustering as dlib's example does).

#include "percept/core/Skeleton.hpp"
#include "percept/eval/Metrics.hpp"
#include "percept/reid/FaceEmbedder.hpp"
#include "percept/reid/FaceFinder.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace percept::eval {

/// A folder of identity subfolders, each holding face crops of one person.
struct FaceIdentityScore {
    std::size_t identities = 0, crops = 0;
    std::size_t aligned = 0;  ///< crops in which a face was found and aligned (the rest taken whole)
    RunningStat same, different;  ///< L2 distances of same-person and different-person pairs
    double auc = 0;               ///< ROC AUC of -distance, same against different
    double accuracy_at_threshold = 0;  ///< pairs right at `threshold` (same below, different at or above)
    double threshold = 0.6;
    std::size_t clusters = 0;       ///< chinese-whispers clusters of the crops, edges below `threshold`
    double cluster_purity = 0;      ///< crops whose cluster's majority identity is theirs
    double ms_per_face = 0;         ///< detection + alignment (when asked) + embedding, wall time
};
/// `finder` null: every crop is taken whole as the chip (face-api's computeFaceDescriptor);
/// else the strongest face found in the crop is aligned (dlib's chip), the crop whole when none.
FaceIdentityScore ScoreFaceIdentities(const std::filesystem::path& dir, reid::FaceEmbedder& embedder,
                                      const reid::FaceFinder* finder, double threshold = 0.6);

/// Detection of labelled faces: matched at IoU >= 0.5, one-to-one, strongest detection first.
struct FaceDetectionScore {
    std::size_t images = 0, labelled = 0, matched = 0, detections = 0;
    RunningStat iou;                 ///< of the matches
    RunningStat landmark_error_rel;  ///< mean landmark distance / box size, when the truth has landmarks
    double ms_per_image = 0;
};
struct LabelledFaces {
    std::filesystem::path image;
    std::vector<reid::PixelBox> boxes;
    std::vector<std::vector<Eigen::Vector2f>> landmarks;  ///< per box; empty when not labelled
};
/// dlib's imglab XML (images with boxes and optional 68 parts), paths relative to the file.
/// Throws percept::Error naming the file and line of a malformed entry.
std::vector<LabelledFaces> ReadImglabXml(const std::filesystem::path& xml);
/// With `chips`, the aligned chip of every face found is appended to it (for callers that also
/// describe the faces, without detecting twice).
FaceDetectionScore ScoreFaceDetection(const std::vector<LabelledFaces>& truth, const reid::FaceFinder& finder,
                                      std::vector<ColorImage>* chips = nullptr);

/// Faces found in people's head regions (reid::HeadRegionFromJoints of each skeleton, searched
/// by the finder), per image of `images`; `people[i]` are image i's 2D skeletons (e.g.
/// MoveNet's). Where the image has labelled boxes, a face found matches an unmatched labelled
/// box at IoU >= 0.5 or counts as unmatched.
struct HeadRegionFaceScore {
    std::size_t images = 0, people = 0, regions = 0;
    std::size_t found = 0;               ///< regions with a face
    std::size_t matched = 0, unmatched = 0;  ///< of those, against the labelled boxes
    double ms_per_region = 0;            ///< the finder's wall time (detection, landmarks, chip)
};
HeadRegionFaceScore ScoreHeadRegionFaces(const std::vector<LabelledFaces>& images,
                                         const std::vector<std::vector<Skeleton2D>>& people,
                                         const reid::FaceFinder& finder);

/// The six faces of faces_bbt_dev's group shot (images/bbt4.jpg) as face-api's SSD test expects
/// them (x, y, w, h; the data's SOURCES.md).
const std::vector<reid::PixelBox>& BbtGroupShotBoxes();

/// Clusters of descriptors by chinese whispers on the graph of pairs closer than `threshold`
/// (dlib's dnn_face_recognition_ex): a cluster label per descriptor.
std::vector<unsigned long> ClusterFaces(const std::vector<reid::FaceEmbedding>& faces, double threshold = 0.6);

}  // namespace percept::eval
