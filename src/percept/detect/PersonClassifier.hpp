#pragma once
/// The person classifier of the people detector: a HOG descriptor of the image window around a
/// candidate cluster and a linear SVM (Dalal & Triggs 2005; the window geometry of PCL's
/// `pcl::people::PersonClassifier`: the person's projected height fills 75 % of a 64x128
/// window centred on the projected centroid; borders are black).
///
/// percept's own classifiers use OpenCV's HOG (8x8 cells, 16x16 blocks, stride 8, 9 bins:
/// 3780 values) and are trained by `percept train person-classifier`. PCL's
/// `trainedLinearSVMForPeopleDetectionWithHOG.yaml` uses PCL's own HOG; it is loaded by
/// percept_detect_pcl (PclPeople.hpp) for comparison.
#include "percept/core/Image.hpp"
#include "percept/core/Skeleton.hpp"
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace percept::detect {

/// Where a candidate person appears in the image (pixels).
struct PersonWindow {
    Eigen::Vector2d top = Eigen::Vector2d::Zero();     ///< the head top
    Eigen::Vector2d bottom = Eigen::Vector2d::Zero();  ///< the point on the floor below it
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< the cluster centroid
};

/// An 8-bit gray or RGB image view (RGB is converted to gray).
using ByteImage = ImageView<const std::uint8_t>;

class PersonClassifier {
public:
    virtual ~PersonClassifier() = default;
    /// The SVM score of the window (higher: more like a person); NaN when the window has no
    /// height in the image. Never throws on image contents.
    virtual float Evaluate(const ByteImage& image, const PersonWindow& window) const = 0;
    /// What the classifier was trained on ("color", "ir" or "any") and where it came from.
    virtual std::string Describe() const = 0;
};

/// percept's classifier: OpenCV HOG + linear SVM weights.
class HogSvmClassifier final : public PersonClassifier {
public:
    /// Precondition: weights.size() == HogSize().
    HogSvmClassifier(std::vector<float> weights, float bias, std::string image_kind, std::string provenance);
    /// Reads a file written by Save(). Throws percept::Error for a missing, malformed or
    /// truncated file, a PCL classifier (it names PclPeople.hpp), or a wrong weight count.
    static std::shared_ptr<HogSvmClassifier> Load(const std::filesystem::path& file);
    void Save(const std::filesystem::path& file) const;

    float Evaluate(const ByteImage& image, const PersonWindow& window) const override;
    std::string Describe() const override;

    /// The HOG descriptor of a window (3780 values); false when it has no height.
    static bool Features(const ByteImage& image, const PersonWindow& window, std::vector<float>& out);
    static constexpr int kWindowWidth = 64, kWindowHeight = 128;
    static std::size_t HogSize();

    const std::vector<float>& weights() const { return weights_; }
    float bias() const { return bias_; }
    const std::string& image_kind() const { return image_kind_; }

private:
    std::vector<float> weights_;
    float bias_;
    std::string image_kind_, provenance_;
};

/// Person-shaped boxes (x, y, width, height; width = aspect x height) sliding over a width x
/// height image: for each height (a fraction of the image height, boxes under min_height_px
/// left out) a grid of half a box width and a quarter of its height. Negatives for training
/// and evaluation on images known to hold nobody.
std::vector<Eigen::Vector4d> SlidingPersonBoxes(int width, int height, const std::vector<double>& height_fractions,
                                                double aspect = 0.4, double min_height_px = 64);
/// Intersection over union of two boxes (x, y, width, height); 0 when they do not overlap.
double BoxIou(const Eigen::Vector4d& a, const Eigen::Vector4d& b);

/// The classifier window of a person's box: head top at the top edge's middle, feet at the
/// bottom edge's, centroid at the box centre.
PersonWindow WindowOfBox(const Eigen::Vector4d& box);

/// The whole-body box (x, y, width, height) of a standing person from their 2D pose: the head
/// top lies 0.54 eye-to-shoulder distances above the eyes and the soles 0.043 eye-to-ankle
/// distances below the ankles (body proportions: eyes at 0.936, shoulders at 0.818, ankles at
/// 0.039 of the stature; Drillis & Contini); width 0.4 x height around the torso. Needs an eye
/// (or the nose), a shoulder and an ankle; nullopt otherwise or when the ankles are not below
/// the eyes.
std::optional<Eigen::Vector4d> StandingBoxFromPose(const Skeleton2D& pose);

/// The window's pixels, 64x128 gray (row-major), with PCL's geometry: false when the window has
/// no height. Exposed for PCL's HOG and for pictures.
bool ExtractWindow(const ByteImage& image, const PersonWindow& window, std::vector<std::uint8_t>& out);

/// Trains a linear SVM (dlib's dual coordinate descent C-SVM) on HOG vectors; the score is
/// positive for people. Throws percept::Error when a class is empty or vectors differ in size.
struct LinearSvm {
    std::vector<float> weights;
    float bias = 0;
};
LinearSvm TrainLinearSvm(const std::vector<std::vector<float>>& positives,
                         const std::vector<std::vector<float>>& negatives, double c);

}  // namespace percept::detect
