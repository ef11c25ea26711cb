#pragma once
// The six sample photos of @vladmandic/face-api (fetched with the models) and the people in
// each, counted by eye; the 2D estimators' tests check their counts and joints on them.
#include "TestSupport.hpp"

#include "percept/io/ImageIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/pose/PoseEstimator2D.hpp"

#include <functional>
#include <iostream>

namespace percept::test {

inline constexpr int kSamplePeople[6] = {3, 3, 3, 4, 5, 4};

inline std::filesystem::path SamplePhoto(int i) {
    return nn::FindModelFile(std::filesystem::path(nn::kSamplePhotosDir) / ("sample" + std::to_string(i) + ".jpg"));
}

/// Runs the estimator on the six photos: the right number of people in each, each with at
/// least `min_valid` joints, every valid joint inside the image; `each` checks more per person.
inline void ExpectSamplePeople(pose::PoseEstimator2D& est, int min_valid,
                               const std::function<void(const Skeleton2D&, int photo)>& each = {}) {
    for (int i = 1; i <= 6; ++i) {
        const ColorImage img = io::ReadColor(SamplePhoto(i));
        const auto people = est.Estimate(img);
        std::cout << "sample" << i << ".jpg " << img.width() << "x" << img.height() << ": " << people.size()
                  << " people (truth " << kSamplePeople[i - 1] << "), scores";
        for (const auto& p : people) std::cout << " " << p.score;
        std::cout << "\n";
        EXPECT_EQ(static_cast<int>(people.size()), kSamplePeople[i - 1]) << "sample" << i;
        for (const auto& p : people) {
            EXPECT_GE(p.CountValid(), min_valid) << "sample" << i;
            for (int j = 0; j < kNumCocoJoints; ++j)
                if (p.joints[j].valid) {
                    EXPECT_GE(p.joints[j].pixel.x(), -0.5);
                    EXPECT_LE(p.joints[j].pixel.x(), img.width() - 0.5);
                    EXPECT_GE(p.joints[j].pixel.y(), -0.5);
                    EXPECT_LE(p.joints[j].pixel.y(), img.height() - 0.5);
                }
            if (each) each(p, i);
        }
    }
}

}  // namespace percept::test
