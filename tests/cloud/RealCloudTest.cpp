// The real 640x480 desk frame (Kinect v1 class sensor, fx = fy = 525) becomes a cloud whose
// dominant plane (the carpet) fits within the sensor's noise.
#include "percept/cloud/CloudGenerator.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/ImageIo.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

namespace percept::cloud {
namespace {

TEST(RealCloud, TheDeskFrameLiesOnItsPlanesWithinSensorNoise) {
    PERCEPT_REQUIRE_DATA(dir, "pcl_people/grabber_sequences");
    const std::string stem = (dir / "frame_20121214T142255.814212").string();
    const DepthImage depth = io::ReadImage16(stem + "_depth.tiff");
    const Intrinsics K = io::ReadIntrinsics(stem + ".xml", {depth.width(), depth.height()});
    CloudGenerator gen(K);
    PointCloud cloud;
    gen.Process(depth, nullptr, nullptr, cloud);
    ASSERT_GT(cloud.CountValid(), 200000u);

    pcl::PointCloud<pcl::PointXYZ>::Ptr pc(new pcl::PointCloud<pcl::PointXYZ>);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.IsValid(i)) pc->push_back({cloud.x()[i], cloud.y()[i], cloud.z()[i]});
    }
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(0.015);
    seg.setMaxIterations(500);
    seg.setInputCloud(pc);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients plane;
    seg.segment(inliers, plane);
    ASSERT_EQ(plane.values.size(), 4u);
    const Eigen::Vector3d n(plane.values[0], plane.values[1], plane.values[2]);
    const double nn = n.norm();
    double sum2 = 0, zsum = 0;
    for (int i : inliers.indices) {
        const auto& p = (*pc)[i];
        const double r = (n.dot(Eigen::Vector3d(p.x, p.y, p.z)) + plane.values[3]) / nn;
        sum2 += r * r;
        zsum += p.z;
    }
    const double rms = std::sqrt(sum2 / inliers.indices.size());
    const double z = zsum / inliers.indices.size();
    // Kinect v1 depth error at range z: random 1.43e-3 z^2, quantization steps of 2.87e-3 z^2.
    const double sensor_sigma = z * z * std::sqrt(std::pow(1.43e-3, 2) + std::pow(2.87e-3, 2) / 12);
    std::cout << "dominant plane: " << inliers.indices.size() << " of " << pc->size()
              << " points, mean range " << z << " m, residual RMS " << rms * 1000 << " mm, sensor sigma "
              << sensor_sigma * 1000 << " mm\n";
    EXPECT_GT(inliers.indices.size(), 0.35 * pc->size());
    EXPECT_LT(rms, 2.5 * sensor_sigma);
}

}  // namespace
}  // namespace percept::cloud
