#pragma once
/// Calibration files: the network description (network.yaml) and single-camera intrinsics.
/// The formats are documented in docs/recording.md.

#include "percept/core/Camera.hpp"
#include "percept/io/ImageIo.hpp"

#include <filesystem>
#include <string>

namespace percept::io {

/// Reads a network description. Throws percept::Error naming the file, line and field for a
/// malformed file, an unknown key, a missing field or an invalid value.
NetworkInfo ReadNetworkYaml(const std::filesystem::path& file);
/// Parses network YAML text; `source` names it in errors.
NetworkInfo ParseNetworkYaml(const std::string& text, const std::string& source);
/// Writes a network description (validated first). Throws on failure.
void WriteNetworkYaml(const std::filesystem::path& file, const NetworkInfo& network);
std::string NetworkToYaml(const NetworkInfo& network);

/// Reads one camera's intrinsics from:
///  - percept YAML: {width, height, fx, fy, cx, cy, distortion: [k1, k2, p1, p2, k3, ...]};
///  - a ROS camera_info YAML (width, height, K, D, distortion_model);
///  - a PCL grabber XML (<depth> or <rgb> section with focal_length_x/y, principal_point_x/y);
///    it has no image size, so `size` must give it.
/// `section` picks "depth" or "rgb" in the PCL XML and is ignored otherwise.
Intrinsics ReadIntrinsics(const std::filesystem::path& file, ExpectedSize size = {},
                          const std::string& section = "depth");
/// Writes intrinsics in percept's YAML form.
void WriteIntrinsics(const std::filesystem::path& file, const Intrinsics& intrinsics);

}  // namespace percept::io
