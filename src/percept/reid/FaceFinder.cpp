#include "percept/reid/FaceFinder.hpp"

#include "percept/core/Error.hpp"
#include "percept/reid/FaceEmbedder.hpp"

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/image_transforms.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <utility>

namespace percept::reid {
namespace fs = std::filesystem;

double BoxIou(const PixelBox& a, const PixelBox& b) {
    const double ix = std::max(0, std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x));
    const double iy = std::max(0, std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y));
    const double inter = ix * iy;
    const double uni = double(a.width) * a.height + double(b.width) * b.height - inter;
    return uni > 0 ? inter / uni : 0.0;
}

namespace {

using DlibImage = dlib::matrix<dlib::rgb_pixel>;

DlibImage ToDlib(const ColorImage& im, int x0, int y0, int w, int h) {
    DlibImage out(h, w);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            out(y, x) = dlib::rgb_pixel(im(x0 + x, y0 + y, 0), im(x0 + x, y0 + y, 1), im(x0 + x, y0 + y, 2));
    return out;
}

ColorImage FromDlib(const DlibImage& m) {
    ColorImage out(static_cast<int>(m.nc()), static_cast<int>(m.nr()), 3);
    for (long y = 0; y < m.nr(); ++y)
        for (long x = 0; x < m.nc(); ++x) {
            const dlib::rgb_pixel& p = m(y, x);
            out(static_cast<int>(x), static_cast<int>(y), 0) = p.red;
            out(static_cast<int>(x), static_cast<int>(y), 1) = p.green;
            out(static_cast<int>(x), static_cast<int>(y), 2) = p.blue;
        }
    return out;
}

dlib::full_object_detection ToShape(const std::array<Eigen::Vector2f, 68>& lm, const dlib::rectangle& rect) {
    std::vector<dlib::point> parts;
    for (const auto& p : lm) parts.emplace_back(std::lround(p.x()), std::lround(p.y()));
    return dlib::full_object_detection(rect, parts);
}

}  // namespace

const char* ToString(FaceDetectorKind kind) { return kind == FaceDetectorKind::kHog ? "hog" : "ssd"; }

FaceDetectorKind ParseFaceDetectorKind(const std::string& name) {
    if (name == "ssd") return FaceDetectorKind::kSsd;
    if (name == "hog") return FaceDetectorKind::kHog;
    PERCEPT_THROW("unknown face detector '{}' (ssd or hog)", name);
}

struct FaceFinder::Impl {
    FaceFinderConfig config;
    // The detectors keep scratch state, hence mutable (one finder per thread).
    mutable dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
    mutable std::optional<SsdFaceDetector> ssd, ssd_region;
    dlib::shape_predictor predictor;

    // The detector's boxes in the window's pixels, with their scores.
    // `face_px` > 0: a region expected to hold a face that wide (image pixels).
    std::vector<std::pair<dlib::rectangle, double>> Hog(const DlibImage& img, double face_px) const {
        std::vector<dlib::rect_detection> dets;
        double shrink = std::pow(0.5, config.upsample);
        if (face_px > 0 && config.hog_region_face_px > 0) {
            const double scale = config.hog_region_face_px / face_px;
            DlibImage resized(std::max(1L, std::lround(img.nr() * scale)), std::max(1L, std::lround(img.nc() * scale)));
            dlib::resize_image(img, resized);
            detector(resized, dets, config.min_score);
            shrink = double(img.nc()) / double(resized.nc());
        } else if (config.upsample == 0) {
            detector(img, dets, config.min_score);
        } else {
            DlibImage up = img;
            for (int i = 0; i < config.upsample; ++i) dlib::pyramid_up(up);
            detector(up, dets, config.min_score);
        }
        std::vector<std::pair<dlib::rectangle, double>> out;
        for (const auto& d : dets)
            out.emplace_back(dlib::rectangle(std::lround(d.rect.left() * shrink), std::lround(d.rect.top() * shrink),
                                             std::lround(d.rect.right() * shrink), std::lround(d.rect.bottom() * shrink)),
                             d.detection_confidence);
        return out;
    }

    // SSD's boxes, turned into the square boxes the landmark predictor expects, in the window's
    // pixels.
    std::vector<std::pair<dlib::rectangle, double>> Ssd(const ColorImage& image, int x0, int y0, int w, int h,
                                                       double face_px) const {
        const bool region = face_px > 0;
        auto& net = region ? ssd_region : ssd;
        if (!net) {
            SsdFaceDetectorConfig c = config.ssd;
            if (region) c.input_size = config.ssd_region_input_size;
            net.emplace(c);
        }
        PixelBox window{x0, y0, w, h};
        if (region) {
            // The square, about the region's centre, in which the expected face is
            // ssd_region_face_px of the network input.
            const double side = face_px * config.ssd_region_input_size / config.ssd_region_face_px;
            const int iside = static_cast<int>(std::lround(side));
            window = {static_cast<int>(std::lround(x0 + 0.5 * (w - side))), static_cast<int>(std::lround(y0 + 0.5 * (h - side))),
                      iside, iside};
        }
        std::vector<std::pair<dlib::rectangle, double>> out;
        for (const auto& f : net->Detect(image, window)) {
            const double fx = f.x + 0.5 * f.width, fy = f.y + 0.5 * f.height;
            if (fx < x0 || fy < y0 || fx >= x0 + w || fy >= y0 + h) continue;  // the face of someone beside
            const double cx = f.x + 0.5 * f.width - x0, cy = f.y + (0.5 + config.ssd_box_shift_down) * f.height - y0;
            const double half = 0.5 * config.ssd_box_side * std::sqrt(f.width * f.height);
            out.emplace_back(dlib::rectangle(std::lround(cx - half), std::lround(cy - half), std::lround(cx + half),
                                             std::lround(cy + half)),
                             f.score);
        }
        return out;
    }
};

FaceFinder::FaceFinder(const FaceFinderConfig& config) : impl_(std::make_unique<Impl>()) {
    impl_->config = config;
    PERCEPT_ENSURE(config.upsample >= 0 && config.upsample <= 3, "face finder: upsample must be 0..3, got {}", config.upsample);
    PERCEPT_ENSURE(std::isfinite(config.min_score), "face finder: min_score must be finite");
    PERCEPT_ENSURE(config.hog_region_face_px == 0 || (config.hog_region_face_px >= 40 && config.hog_region_face_px <= 400),
                   "face finder: hog_region_face_px must be 0 or in [40, 400], got {}", config.hog_region_face_px);
    PERCEPT_ENSURE(config.ssd_region_input_size >= 64 && config.ssd_region_input_size <= 1024 &&
                       config.ssd_region_input_size % 32 == 0,
                   "face finder: ssd_region_input_size must be a multiple of 32 in [64, 1024], got {}",
                   config.ssd_region_input_size);
    PERCEPT_ENSURE(config.ssd_region_face_px >= 16 && config.ssd_region_face_px <= 0.5 * config.ssd_region_input_size,
                   "face finder: ssd_region_face_px must be in [16, half the region input size], got {}",
                   config.ssd_region_face_px);
    PERCEPT_ENSURE(std::isfinite(config.ssd_box_shift_down) && std::abs(config.ssd_box_shift_down) < 1 &&
                       config.ssd_box_side > 0.1 && config.ssd_box_side < 10,
                   "face finder: ssd_box_shift_down must be in (-1, 1) and ssd_box_side in (0.1, 10)");
    const fs::path f = config.landmark_model;
    if (!fs::exists(f))
        PERCEPT_THROW("dlib's landmark model {} does not exist (Debian: apt-get install libdlib-data)", f.string());
    if (!fs::is_regular_file(f)) PERCEPT_THROW("dlib's landmark model {} is not a regular file", f.string());
    try {
        std::ifstream in(f, std::ios::binary);
        dlib::deserialize(impl_->predictor, in);
    } catch (const std::exception& e) {
        PERCEPT_THROW("{} is not a dlib shape predictor (truncated?): {}", f.string(), e.what());
    }
    if (impl_->predictor.num_parts() != 68)
        PERCEPT_THROW("{} predicts {} landmarks; percept needs the 68-point model", f.string(), impl_->predictor.num_parts());
    if (config.detector == FaceDetectorKind::kSsd) impl_->ssd.emplace(config.ssd);  // fails now, not on first use
}

FaceFinder::FaceFinder(FaceFinder&&) noexcept = default;
FaceFinder& FaceFinder::operator=(FaceFinder&&) noexcept = default;
FaceFinder::~FaceFinder() = default;

const FaceFinderConfig& FaceFinder::config() const { return impl_->config; }

std::vector<FoundFace> FaceFinder::Find(const ColorImage& image, const std::optional<PixelBox>& region,
                                        double face_fraction) const {
    PERCEPT_ENSURE(face_fraction > 0.05 && face_fraction <= 1.5, "face finder: face_fraction must be in (0.05, 1.5], got {}",
                   face_fraction);
    // The face the region should hold, in image pixels (0: a whole image, any size).
    const double face_px = region ? face_fraction * std::max(region->width, region->height) : 0.0;
    PERCEPT_ENSURE(image.channels() == 3, "face finder: the image must be RGB, got {} channels", image.channels());
    int x0 = 0, y0 = 0, x1 = image.width(), y1 = image.height();
    if (region) {
        x0 = std::clamp(region->x, 0, image.width());
        y0 = std::clamp(region->y, 0, image.height());
        x1 = std::clamp(region->x + region->width, x0, image.width());
        y1 = std::clamp(region->y + region->height, y0, image.height());
    }
    std::vector<FoundFace> out;
    if (x1 - x0 < 8 || y1 - y0 < 8) return out;
    const DlibImage img = ToDlib(image, x0, y0, x1 - x0, y1 - y0);
    auto dets = impl_->config.detector == FaceDetectorKind::kHog
                    ? impl_->Hog(img, face_px)
                    : impl_->Ssd(image, x0, y0, x1 - x0, y1 - y0, face_px);
    if (dets.empty() && impl_->config.detector == FaceDetectorKind::kSsd && !region && impl_->config.ssd_hog_fallback)
        dets = impl_->Hog(img, 0.0);
    for (const auto& [r, score] : dets) {
        const dlib::full_object_detection shape = impl_->predictor(img, r);
        FoundFace f;
        f.box = {static_cast<int>(r.left()) + x0, static_cast<int>(r.top()) + y0, static_cast<int>(r.width()),
                 static_cast<int>(r.height())};
        f.score = score;
        for (unsigned k = 0; k < 68; ++k)
            f.landmarks[k] = Eigen::Vector2f(float(shape.part(k).x() + x0), float(shape.part(k).y() + y0));
        DlibImage chip;
        dlib::extract_image_chip(img, dlib::get_face_chip_details(shape, kFaceChipSize, 0.25), chip);
        f.chip = FromDlib(chip);
        out.push_back(std::move(f));
    }
    std::stable_sort(out.begin(), out.end(), [](const FoundFace& a, const FoundFace& b) { return a.score > b.score; });
    return out;
}

ColorImage FaceFinder::Chip(const ColorImage& image, const std::array<Eigen::Vector2f, 68>& landmarks) const {
    const DlibImage img = ToDlib(image, 0, 0, image.width(), image.height());
    float minx = 1e30f, miny = 1e30f, maxx = -1e30f, maxy = -1e30f;
    for (const auto& p : landmarks) minx = std::min(minx, p.x()), miny = std::min(miny, p.y()), maxx = std::max(maxx, p.x()), maxy = std::max(maxy, p.y());
    const auto shape = ToShape(landmarks, dlib::rectangle(std::lround(minx), std::lround(miny), std::lround(maxx), std::lround(maxy)));
    DlibImage chip;
    dlib::extract_image_chip(img, dlib::get_face_chip_details(shape, kFaceChipSize, 0.25), chip);
    return FromDlib(chip);
}

}  // namespace percept::reid
