#include "percept/pose/Draw.hpp"

#include "percept/core/Error.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace percept::pose {

std::array<std::uint8_t, 3> PersonColor(std::size_t key) {
    static constexpr std::array<std::array<std::uint8_t, 3>, 8> kColors{{{230, 25, 75}, {60, 180, 75}, {255, 225, 25},
                                                                         {0, 130, 200}, {245, 130, 48}, {145, 30, 180},
                                                                         {70, 240, 240}, {240, 50, 230}}};
    return kColors[key % kColors.size()];
}

void DrawSkeletons(ColorImage& rgb, const std::vector<Skeleton2D>& skeletons) {
    PERCEPT_ENSURE(rgb.channels() == 3, "drawing needs an RGB image");
    cv::Mat img(rgb.height(), rgb.width(), CV_8UC3, rgb.data());
    const int thick = std::max(2, static_cast<int>(std::lround(std::max(rgb.width(), rgb.height()) / 400.0)));
    auto pt = [](const Joint2D& j) { return cv::Point(static_cast<int>(std::lround(j.pixel.x())),
                                                      static_cast<int>(std::lround(j.pixel.y()))); };
    for (std::size_t i = 0; i < skeletons.size(); ++i) {
        const auto& s = skeletons[i];
        const std::size_t key = s.id >= 0 ? static_cast<std::size_t>(s.id) : i;  // a track keeps its color
        const auto rgb8 = PersonColor(key);
        const cv::Scalar color(rgb8[0], rgb8[1], rgb8[2]);
        for (const auto& [a, b] : Bones()) {
            if (s[a].valid && s[b].valid) cv::line(img, pt(s[a]), pt(s[b]), color, thick, cv::LINE_AA);
        }
        for (const auto& j : s.joints)
            if (j.valid) cv::circle(img, pt(j), thick + 2, color, cv::FILLED, cv::LINE_AA);
        for (Joint head : {Joint::kNose, Joint::kChest, Joint::kLeftEye, Joint::kRightEye})
            if (s[head].valid) {
                const std::string label = s.id >= 0 ? cv::format("#%lld %.2f", static_cast<long long>(s.id), s.score)
                                                    : cv::format("%zu: %.2f", i, s.score);
                cv::putText(img, label, pt(s[head]) + cv::Point(thick * 4, -thick * 4),
                            cv::FONT_HERSHEY_SIMPLEX, thick * 0.4, color, std::max(1, thick / 2), cv::LINE_AA);
                break;
            }
    }
}

}  // namespace percept::pose
