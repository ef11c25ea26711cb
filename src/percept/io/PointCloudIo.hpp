#pragma once
/// Point cloud files: PCD (v0.7; ascii, binary and binary_compressed on reading; ascii and binary
/// on writing) and PLY (ascii, binary little and big endian on reading; ascii and binary little
/// endian on writing).
///
/// Fields read: x y z, and intensity or rgb/rgba (PCD: packed as PCL does; PLY: red green blue
/// uchar). Other fields are skipped. PCD keeps the cloud's organization and its NaN points; PLY
/// stores valid points only. Readers check the header against the file size before allocating,
/// and every error names the file and what was wrong.

#include "percept/core/PointCloud.hpp"

#include <filesystem>

namespace percept::io {

enum class CloudEncoding { kBinary, kAscii };

PointCloud ReadPcd(const std::filesystem::path& file);
void WritePcd(const std::filesystem::path& file, const PointCloud& cloud,
              CloudEncoding encoding = CloudEncoding::kBinary);

PointCloud ReadPly(const std::filesystem::path& file);
void WritePly(const std::filesystem::path& file, const PointCloud& cloud,
              CloudEncoding encoding = CloudEncoding::kBinary);

/// By extension: .pcd or .ply (throws for anything else).
PointCloud ReadCloud(const std::filesystem::path& file);
void WriteCloud(const std::filesystem::path& file, const PointCloud& cloud,
                CloudEncoding encoding = CloudEncoding::kBinary);

}  // namespace percept::io
