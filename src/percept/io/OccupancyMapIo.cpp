#include "percept/io/OccupancyMapIo.hpp"

#include "percept/core/Error.hpp"
#include "percept/io/internal/Yaml.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>

namespace percept::io {

namespace fs = std::filesystem;

OccupancyGrid ReadOccupancyMap(const fs::path& yaml_file) {
    const internal::YamlMap m(internal::LoadYamlFile(yaml_file), yaml_file.string(), "");
    m.AllowOnly({"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh",
                 "mode"});
    const fs::path image_name = m.GetString("image");
    const double resolution = m.GetDouble("resolution");
    if (!std::isfinite(resolution) || resolution <= 0) {
        m.Fail("resolution", fmt::format("must be a positive number of metres per cell, got {}",
                                         resolution));
    }
    const std::vector<double> origin = m.GetDoubles("origin", 3);
    for (double v : origin) {
        if (!std::isfinite(v)) m.Fail("origin", "must be finite");
    }
    const bool negate = m.GetInt("negate", 0) != 0;
    const double occ = m.GetDouble("occupied_thresh", 0.65);
    const double free = m.GetDouble("free_thresh", 0.196);
    if (!(free >= 0 && free < occ && occ <= 1)) {
        m.Fail("free_thresh", fmt::format("need 0 <= free_thresh < occupied_thresh <= 1, got {} "
                                          "and {}", free, occ));
    }
    const std::string mode = m.GetString("mode", "trinary");
    if (mode != "trinary" && mode != "scale" && mode != "raw") {
        m.Fail("mode", fmt::format("must be trinary, scale or raw, got '{}'", mode));
    }
    const fs::path image_file =
        image_name.is_absolute() ? image_name : yaml_file.parent_path() / image_name;
    if (!fs::exists(image_file)) m.Fail("image", fmt::format("{}: no such file", image_file.string()));
    const cv::Mat img = cv::imread(image_file.string(), cv::IMREAD_GRAYSCALE);
    if (img.empty()) {
        m.Fail("image", fmt::format("{}: cannot decode the image", image_file.string()));
    }
    OccupancyGrid grid(img.cols, img.rows, resolution,
                       Eigen::Vector3d(origin[0], origin[1], origin[2]));
    for (int row = 0; row < img.rows; ++row) {
        const std::uint8_t* px = img.ptr<std::uint8_t>(row);
        const int cy = img.rows - 1 - row;  // image top row is the grid's last row
        for (int cx = 0; cx < img.cols; ++cx) {
            const int v = px[cx];
            std::int8_t cell;
            if (mode == "raw") {
                cell = v <= 100 ? static_cast<std::int8_t>(v) : OccupancyGrid::kUnknown;
            } else {
                const double p = negate ? v / 255.0 : (255 - v) / 255.0;
                if (p > occ) cell = 100;
                else if (p < free) cell = 0;
                else if (mode == "scale")
                    cell = static_cast<std::int8_t>(std::lround(99.0 * (p - free) / (occ - free)));
                else cell = OccupancyGrid::kUnknown;
            }
            grid.at(cx, cy) = cell;
        }
    }
    return grid;
}

void WriteOccupancyMap(const fs::path& yaml_file, const OccupancyGrid& map) {
    PERCEPT_ENSURE(!map.empty(), "{}: cannot write an empty map", yaml_file.string());
    bool trinary = true;
    for (std::int8_t c : map.cells()) trinary = trinary && (c == -1 || c == 0 || c == 100);
    cv::Mat img(map.height(), map.width(), CV_8UC1);
    for (int cy = 0; cy < map.height(); ++cy) {
        std::uint8_t* px = img.ptr<std::uint8_t>(map.height() - 1 - cy);
        for (int cx = 0; cx < map.width(); ++cx) {
            const std::int8_t c = map.at(cx, cy);
            if (trinary) px[cx] = c == 100 ? 0 : (c == 0 ? 254 : 205);
            else px[cx] = c < 0 ? 255 : static_cast<std::uint8_t>(c);
        }
    }
    fs::path image_file = yaml_file;
    image_file.replace_extension(".pgm");
    if (!cv::imwrite(image_file.string(), img)) {
        PERCEPT_THROW("{}: cannot write the map image", image_file.string());
    }
    std::ofstream out(yaml_file, std::ios::trunc);
    out << "image: " << image_file.filename().string() << "\n"
        << "resolution: " << fmt::format("{}", map.resolution_m()) << "\n"
        << fmt::format("origin: [{}, {}, {}]\n", map.origin().x(), map.origin().y(),
                       map.origin().z())
        << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
        << "mode: " << (trinary ? "trinary" : "raw") << "\n";
    if (!out) PERCEPT_THROW("{}: cannot write the map file", yaml_file.string());
}

}  // namespace percept::io
