// A downstream program using the installed percept package.
#include <percept/core/BuildInfo.hpp>
#include <percept/core/Intrinsics.hpp>
#include <percept/io/Calibration.hpp>

#include <iostream>

int main() {
    const percept::NetworkInfo net = percept::io::ParseNetworkYaml(
        "format: percept-network\nversion: 1\ncameras:\n  - id: c\n    streams: [depth]\n"
        "    depth_intrinsics: {width: 4, height: 3, fx: 2, fy: 2, cx: 1.5, cy: 1}\n"
        "    T_world_cam: {translation: [0, 0, 1], quaternion_xyzw: [0, 0, 0, 1]}\n",
        "inline");
    const Eigen::Vector2d px = net.cameras[0].depth->Project({0.5, 0.0, 1.0});
    if (px.x() != 2.5) return 1;
    std::cout << "consumer ok, percept " << percept::build::kVersion << "\n";
    return 0;
}
