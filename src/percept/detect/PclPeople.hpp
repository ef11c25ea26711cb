#pragma once
/// PCL's people detector as a reference (percept_detect_pcl): PCL's HOG + SVM classifier file
/// (`trainedLinearSVMForPeopleDetectionWithHOG.yaml`) behind percept's PersonClassifier
/// interface, and `pcl::people::GroundBasedPeopleDetectionApp` run on a percept cloud, for the
/// comparison tests and benchmarks. PCL's headers stay in PclPeople.cpp.
#include "percept/core/Intrinsics.hpp"
#include "percept/core/PointCloud.hpp"
#include "percept/detect/PeopleDetector.hpp"
#include <filesystem>
#include <memory>
#include <vector>

namespace percept::detect {

/// PCL's classifier (PCL's HOG on the window, its SVM). Throws percept::Error for a missing or
/// malformed file, or one that is not PCL's format.
std::shared_ptr<PersonClassifier> LoadPclPersonClassifier(const std::filesystem::path& file);

struct PclDetectorConfig {
    double voxel_size_m = 0.06;
    double min_height_m = 1.3, max_height_m = 2.3, min_width_m = 0.1, max_width_m = 8.0;  // PCL defaults
    double heads_min_distance_m = 0.3;
    double min_confidence = -1.5;  ///< OpenPTrack's threshold for PCL's classifier
};

/// GroundBasedPeopleDetectionApp<PointXYZRGBA> with PCL's classifier, on clouds converted from
/// percept's. Not thread-safe.
class PclPeopleDetector {
public:
    PclPeopleDetector(const Intrinsics& intrinsics, const std::filesystem::path& pcl_classifier,
                      PclDetectorConfig config = {});
    ~PclPeopleDetector();
    /// Converts a percept cloud (camera frame, organized) and its registered image (gray or RGB,
    /// same size as the cloud) into PCL's cloud type; kept for Detect().
    void SetInput(const PointCloud& cloud, const ByteImage& image);
    /// Runs PCL's detector on the input set last; every sub-cluster as a Candidate (accepted:
    /// confidence >= min_confidence and PCL's size limits). False when PCL refuses the input.
    bool Detect(const Plane& ground, std::vector<Candidate>& out);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace percept::detect
