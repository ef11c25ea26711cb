#include "percept/detect/PclPeople.hpp"

#include "percept/core/Error.hpp"

#include <pcl/people/ground_based_people_detection_app.h>
#include <pcl/people/hog.h>
#include <pcl/point_types.h>

#include <yaml-cpp/yaml.h>

#include <cmath>

namespace percept::detect {
namespace {

class PclClassifier final : public PersonClassifier {
public:
    PclClassifier(std::vector<float> w, float b, std::string file) : w_(std::move(w)), b_(b), file_(std::move(file)) {}
    float Evaluate(const ByteImage& image, const PersonWindow& window) const override {
        thread_local std::vector<std::uint8_t> pixels;
        if (!ExtractWindow(image, window, pixels)) return std::numeric_limits<float>::quiet_NaN();
        const int W = HogSvmClassifier::kWindowWidth, H = HogSvmClassifier::kWindowHeight;
        // PCL's HOG input: column-major planes of R, G, B in [0, 1] (gray in all three).
        thread_local std::vector<float> planes, descriptor;
        planes.resize(std::size_t(W) * H * 3);
        const std::size_t delta = std::size_t(W) * H;
        for (int row = 0; row < H; ++row)
            for (int col = 0; col < W; ++col) {
                const float v = pixels[std::size_t(row) * W + col] / 255.0f;
                const std::size_t k = std::size_t(row) + std::size_t(H) * col;
                planes[k] = planes[k + delta] = planes[k + 2 * delta] = v;
            }
        descriptor.assign(w_.size(), 0.0f);
        pcl::people::HOG hog;
        hog.compute(planes.data(), descriptor.data());
        double s = 0;
        for (std::size_t i = 0; i < w_.size(); ++i) s += double(w_[i]) * descriptor[i];
        return static_cast<float>(s - b_);
    }
    std::string Describe() const override { return "PCL HOG + linear SVM (" + file_ + ")"; }

private:
    std::vector<float> w_;
    float b_;
    std::string file_;
};

}  // namespace

std::shared_ptr<PersonClassifier> LoadPclPersonClassifier(const std::filesystem::path& file) {
    if (!std::filesystem::is_regular_file(file)) PERCEPT_THROW("PCL person classifier '{}' not found", file.string());
    try {
        const YAML::Node root = YAML::LoadFile(file.string());
        if (!root.IsMap() || !root["weights"] || !root["b"] || root["descriptor"])
            PERCEPT_THROW("'{}' is not a PCL HOG classifier (window_height, window_width, b, weights)", file.string());
        if (root["window_height"].as<int>() != 128 || root["window_width"].as<int>() != 64)
            PERCEPT_THROW("PCL person classifier '{}': only the 64x128 window is supported", file.string());
        auto w = root["weights"].as<std::vector<float>>();
        // PCL HOG on a 64x128 window: 8x8 cells, (16 - 2) x (8 - 2) blocks x 4 cells x 9 orientations.
        if (w.size() != 3024)
            PERCEPT_THROW("PCL person classifier '{}' has {} weights, not 3024 (truncated?)", file.string(), w.size());
        return std::make_shared<PclClassifier>(std::move(w), root["b"].as<float>(), file.filename().string());
    } catch (const YAML::Exception& e) {
        PERCEPT_THROW("PCL person classifier '{}' is malformed: {}", file.string(), e.what());
    }
}

struct PclPeopleDetector::Impl {
    using Point = pcl::PointXYZRGBA;
    pcl::people::GroundBasedPeopleDetectionApp<Point> app;
    pcl::PointCloud<Point>::Ptr cloud{new pcl::PointCloud<Point>};
    PclDetectorConfig config;
};

PclPeopleDetector::PclPeopleDetector(const Intrinsics& K, const std::filesystem::path& pcl_classifier,
                                     PclDetectorConfig config)
    : impl_(std::make_unique<Impl>()) {
    if (!std::filesystem::is_regular_file(pcl_classifier))
        PERCEPT_THROW("PCL person classifier '{}' not found", pcl_classifier.string());
    impl_->config = config;
    pcl::people::PersonClassifier<pcl::RGB> classifier;
    if (!classifier.loadSVMFromFile(pcl_classifier.string()))
        PERCEPT_THROW("PCL could not load its person classifier '{}'", pcl_classifier.string());
    auto& app = impl_->app;
    Eigen::Matrix3f k;
    k << float(K.fx()), 0, float(K.cx()), 0, float(K.fy()), float(K.cy()), 0, 0, 1;
    app.setIntrinsics(k);
    app.setClassifier(classifier);
    app.setVoxelSize(static_cast<float>(config.voxel_size_m));
    app.setPersonClusterLimits(float(config.min_height_m), float(config.max_height_m), float(config.min_width_m),
                               float(config.max_width_m));
    app.setMinimumDistanceBetweenHeads(float(config.heads_min_distance_m));
}

PclPeopleDetector::~PclPeopleDetector() = default;

void PclPeopleDetector::SetInput(const PointCloud& cloud, const ByteImage& image) {
    PERCEPT_ENSURE(cloud.organized(), "PCL's people detector needs an organized cloud");
    PERCEPT_ENSURE(image.width() == cloud.width() && image.height() == cloud.height(),
                   "the image ({}x{}) must match the cloud ({}x{})", image.width(), image.height(), cloud.width(),
                   cloud.height());
    auto& pc = *impl_->cloud;
    pc.width = static_cast<std::uint32_t>(cloud.width());
    pc.height = static_cast<std::uint32_t>(cloud.height());
    pc.is_dense = false;
    pc.points.resize(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        auto& p = pc.points[i];
        p.x = cloud.x()[i];
        p.y = cloud.y()[i];
        p.z = cloud.z()[i];
        const int u = static_cast<int>(i % std::size_t(cloud.width())), v = static_cast<int>(i / std::size_t(cloud.width()));
        if (image.channels() == 3) {
            p.r = image(u, v, 0);
            p.g = image(u, v, 1);
            p.b = image(u, v, 2);
        } else {
            p.r = p.g = p.b = image(u, v);
        }
        p.a = 255;
    }
}

bool PclPeopleDetector::Detect(const Plane& ground, std::vector<Candidate>& out) {
    out.clear();
    auto& app = impl_->app;
    Eigen::VectorXf g(4);
    g << float(ground.normal.x()), float(ground.normal.y()), float(ground.normal.z()), float(ground.d);
    app.setGround(g);
    app.setInputCloud(impl_->cloud);
    std::vector<pcl::people::PersonCluster<Impl::Point>> clusters;
    if (!app.compute(clusters)) return false;
    for (auto& cl : clusters) {
        Candidate c;
        c.detection.centroid_cam = cl.getTCenter().cast<double>();
        c.detection.top_cam = cl.getTTop().cast<double>();
        c.detection.height_m = cl.getHeight();
        c.confidence = cl.getPersonConfidence();
        c.detection.confidence = c.confidence;
        c.accepted = std::isfinite(c.confidence) && c.confidence >= impl_->config.min_confidence;
        out.push_back(c);
    }
    return true;
}

}  // namespace percept::detect
