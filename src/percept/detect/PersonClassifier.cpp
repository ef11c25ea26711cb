#include "percept/detect/PersonClassifier.hpp"

#include "percept/core/Error.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <fstream>
#include <numeric>

namespace percept::detect {
namespace {

constexpr const char* kDescriptor = "opencv-hog-64x128";

const cv::HOGDescriptor& Hog() {
    static const cv::HOGDescriptor hog(cv::Size(64, 128), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
    return hog;
}

}  // namespace

bool ExtractWindow(const ByteImage& image, const PersonWindow& w, std::vector<std::uint8_t>& out) {
    const double person_px = w.bottom.y() - w.top.y();
    if (!std::isfinite(person_px) || !w.centre.allFinite() || person_px < 4 || image.empty()) return false;
    const int kw = HogSvmClassifier::kWindowWidth, kh = HogSvmClassifier::kWindowHeight;
    // PCL's PersonClassifier::evaluate: the person spans 75 % of the window's height.
    const int height = static_cast<int>(std::floor(person_px / 0.75 + 0.5));
    const int width = static_cast<int>(std::floor(person_px * kw / (0.75 * kh) + 0.5));
    if (height > 4 * image.height() || width < 2) return false;
    const int xmin = static_cast<int>(std::floor(w.centre.x() - width / 2 + 0.5));
    const int ymin = static_cast<int>(std::floor(w.centre.y() - height / 2 + 0.5));
    const cv::Rect box(xmin, ymin, width, height);
    const cv::Rect inside = box & cv::Rect(0, 0, image.width(), image.height());
    cv::Mat patch(height, width, CV_8UC1, cv::Scalar(0));
    if (inside.area() > 0) {
        const int type = image.channels() == 3 ? CV_8UC3 : CV_8UC1;
        const cv::Mat src(image.height(), image.width(), type, const_cast<std::uint8_t*>(image.data()),
                          static_cast<std::size_t>(image.stride()));
        cv::Mat dst = patch(cv::Rect(inside.x - xmin, inside.y - ymin, inside.width, inside.height));
        if (image.channels() == 3)
            cv::cvtColor(src(inside), dst, cv::COLOR_RGB2GRAY);
        else if (image.channels() == 1)
            src(inside).copyTo(dst);
        else
            return false;
    }
    out.resize(static_cast<std::size_t>(kw * kh));
    cv::Mat resized(kh, kw, CV_8UC1, out.data());
    cv::resize(patch, resized, resized.size(), 0, 0, cv::INTER_LINEAR);
    return true;
}

HogSvmClassifier::HogSvmClassifier(std::vector<float> weights, float bias, std::string image_kind,
                                   std::string provenance)
    : weights_(std::move(weights)), bias_(bias), image_kind_(std::move(image_kind)), provenance_(std::move(provenance)) {
    PERCEPT_ENSURE(weights_.size() == HogSize(), "a HOG SVM needs {} weights, not {}", HogSize(), weights_.size());
}

std::size_t HogSvmClassifier::HogSize() { return Hog().getDescriptorSize(); }

bool HogSvmClassifier::Features(const ByteImage& image, const PersonWindow& window, std::vector<float>& out) {
    thread_local std::vector<std::uint8_t> pixels;
    if (!ExtractWindow(image, window, pixels)) return false;
    const cv::Mat win(kWindowHeight, kWindowWidth, CV_8UC1, pixels.data());
    Hog().compute(win, out);
    return true;
}

float HogSvmClassifier::Evaluate(const ByteImage& image, const PersonWindow& window) const {
    thread_local std::vector<float> f;
    if (!Features(image, window, f) || f.size() != weights_.size()) return std::numeric_limits<float>::quiet_NaN();
    return std::inner_product(f.begin(), f.end(), weights_.begin(), 0.0f) - bias_;
}

std::string HogSvmClassifier::Describe() const {
    return "HOG + linear SVM (" + image_kind_ + " images" + (provenance_.empty() ? "" : "; " + provenance_) + ")";
}

std::shared_ptr<HogSvmClassifier> HogSvmClassifier::Load(const std::filesystem::path& file) {
    if (!std::filesystem::is_regular_file(file))
        PERCEPT_THROW("person classifier '{}' not found (percept ships models/person_hog_svm_*.yaml)", file.string());
    YAML::Node root;
    try {
        root = YAML::LoadFile(file.string());
    } catch (const YAML::Exception& e) {
        PERCEPT_THROW("person classifier '{}' is not valid YAML: {}", file.string(), e.what());
    }
    if (!root.IsMap()) PERCEPT_THROW("person classifier '{}' is not a YAML map", file.string());
    if (!root["descriptor"]) {
        if (root["weights"] && root["b"])
            PERCEPT_THROW("'{}' is a PCL HOG classifier (PCL's own HOG features): load it with "
                          "percept::detect::LoadPclPersonClassifier (PclPeople.hpp), e.g. `percept detect "
                          "--pcl-classifier`",
                          file.string());
        PERCEPT_THROW("'{}' is not a percept person classifier (no 'descriptor' key)", file.string());
    }
    try {
        const auto descriptor = root["descriptor"].as<std::string>();
        if (descriptor != kDescriptor)
            PERCEPT_THROW("person classifier '{}': descriptor '{}' is not supported (only {})", file.string(),
                          descriptor, kDescriptor);
        if (root["window_width"].as<int>() != kWindowWidth || root["window_height"].as<int>() != kWindowHeight)
            PERCEPT_THROW("person classifier '{}': the window must be {}x{}", file.string(), kWindowWidth,
                          kWindowHeight);
        auto weights = root["weights"].as<std::vector<float>>();
        if (weights.size() != HogSize())
            PERCEPT_THROW("person classifier '{}' has {} weights, a {} needs {} (truncated file?)", file.string(),
                          weights.size(), kDescriptor, HogSize());
        for (float v : weights)
            if (!std::isfinite(v)) PERCEPT_THROW("person classifier '{}' has non-finite weights", file.string());
        const auto b = root["b"].as<float>();
        return std::make_shared<HogSvmClassifier>(std::move(weights), b, root["image"].as<std::string>("any"),
                                                  root["provenance"].as<std::string>(""));
    } catch (const YAML::Exception& e) {
        PERCEPT_THROW("person classifier '{}' is malformed: {}", file.string(), e.what());
    }
}

void HogSvmClassifier::Save(const std::filesystem::path& file) const {
    std::ofstream out(file);
    if (!out) PERCEPT_THROW("cannot write person classifier '{}'", file.string());
    out << "# percept person classifier: OpenCV HOG (64x128 window, 16x16 blocks, stride 8, 8x8 cells, 9 bins)\n"
        << "# and a linear SVM; score = weights . hog - b (higher: more like a person).\n";
    out << "descriptor: " << kDescriptor << "\nimage: " << image_kind_ << "\n";
    YAML::Emitter e;
    e << provenance_;
    out << "provenance: " << e.c_str() << "\n";
    out << "window_height: " << kWindowHeight << "\nwindow_width: " << kWindowWidth << "\n";
    out.precision(9);
    out << "b: " << bias_ << "\nweights: [";
    for (std::size_t i = 0; i < weights_.size(); ++i) out << (i ? ", " : "") << weights_[i];
    out << "]\n";
    if (!out) PERCEPT_THROW("writing person classifier '{}' failed", file.string());
}

std::vector<Eigen::Vector4d> SlidingPersonBoxes(int width, int height, const std::vector<double>& height_fractions,
                                                double aspect, double min_height_px) {
    std::vector<Eigen::Vector4d> out;
    for (double frac : height_fractions) {
        const double h = frac * height, w = aspect * h;
        if (!(h >= min_height_px) || !(w > 0) || w > width || h > height) continue;
        for (double y = 0; y + h <= height; y += h / 4)
            for (double x = 0; x + w <= width; x += w / 2) out.emplace_back(x, y, w, h);
    }
    return out;
}

double BoxIou(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
    const double w = std::min(a[0] + a[2], b[0] + b[2]) - std::max(a[0], b[0]);
    const double h = std::min(a[1] + a[3], b[1] + b[3]) - std::max(a[1], b[1]);
    if (w <= 0 || h <= 0) return 0.0;
    const double inter = w * h;
    return inter / (a[2] * a[3] + b[2] * b[3] - inter);
}

PersonWindow WindowOfBox(const Eigen::Vector4d& box) {
    PersonWindow w;
    const double cx = box[0] + box[2] / 2;
    w.top = {cx, box[1]};
    w.bottom = {cx, box[1] + box[3]};
    w.centre = {cx, box[1] + box[3] / 2};
    return w;
}

std::optional<Eigen::Vector4d> StandingBoxFromPose(const Skeleton2D& pose) {
    auto mean = [&](std::initializer_list<Joint> joints, int axis, bool take_max = false) -> std::optional<double> {
        double sum = 0, best = -std::numeric_limits<double>::infinity();
        int n = 0;
        for (Joint j : joints)
            if (pose[j].valid && pose[j].pixel.allFinite()) {
                sum += pose[j].pixel[axis];
                best = std::max(best, pose[j].pixel[axis]);
                ++n;
            }
        if (n == 0) return std::nullopt;
        return take_max ? best : sum / n;
    };
    std::optional<double> eye = mean({Joint::kLeftEye, Joint::kRightEye}, 1);
    if (!eye) eye = mean({Joint::kNose}, 1);
    const auto shoulder = mean({Joint::kLeftShoulder, Joint::kRightShoulder}, 1);
    const auto ankle = mean({Joint::kLeftAnkle, Joint::kRightAnkle}, 1, true);
    const auto cx = mean({Joint::kLeftShoulder, Joint::kRightShoulder, Joint::kLeftHip, Joint::kRightHip}, 0);
    if (!eye || !shoulder || !ankle || !cx || !(*ankle > *shoulder && *shoulder > *eye)) return std::nullopt;
    const double top = *eye - 0.54 * (*shoulder - *eye);
    const double bottom = *ankle + 0.043 * (*ankle - *eye);
    const double h = bottom - top, w = 0.4 * h;
    return Eigen::Vector4d(*cx - w / 2, top, w, h);
}

}  // namespace percept::detect
