#include "percept/calib/internal/Aruco.hpp"

#include "percept/core/Error.hpp"

#include <fmt/format.h>

#include <array>
#include <utility>

namespace percept::calib::internal {
namespace {

struct Known {
    const char* name;
    cv::aruco::PREDEFINED_DICTIONARY_NAME id;
    int size;
};

constexpr std::array<Known, 16> kDictionaries{{
    {"DICT_4X4_50", cv::aruco::DICT_4X4_50, 50},       {"DICT_4X4_100", cv::aruco::DICT_4X4_100, 100},
    {"DICT_4X4_250", cv::aruco::DICT_4X4_250, 250},    {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000, 1000},
    {"DICT_5X5_50", cv::aruco::DICT_5X5_50, 50},       {"DICT_5X5_100", cv::aruco::DICT_5X5_100, 100},
    {"DICT_5X5_250", cv::aruco::DICT_5X5_250, 250},    {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000, 1000},
    {"DICT_6X6_50", cv::aruco::DICT_6X6_50, 50},       {"DICT_6X6_100", cv::aruco::DICT_6X6_100, 100},
    {"DICT_6X6_250", cv::aruco::DICT_6X6_250, 250},    {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000, 1000},
    {"DICT_7X7_50", cv::aruco::DICT_7X7_50, 50},       {"DICT_7X7_100", cv::aruco::DICT_7X7_100, 100},
    {"DICT_7X7_250", cv::aruco::DICT_7X7_250, 250},    {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000, 1000},
}};

const Known& Find(const std::string& name) {
    for (const auto& known : kDictionaries) {
        if (name == known.name) return known;
    }
    std::string names;
    for (const auto& known : kDictionaries) names += fmt::format("{}{}", names.empty() ? "" : ", ", known.name);
    PERCEPT_THROW("unknown ArUco dictionary '{}'; known: {}", name, names);
}

}  // namespace

int DictionarySize(const std::string& name) { return Find(name).size; }

cv::Ptr<cv::aruco::Dictionary> MakeDictionary(const std::string& name) {
    return cv::aruco::getPredefinedDictionary(Find(name).id);
}

cv::Ptr<cv::aruco::CharucoBoard> MakeCharuco(const BoardSpec& board) {
    return cv::aruco::CharucoBoard::create(board.squares_x, board.squares_y,
                                           static_cast<float>(board.square_m),
                                           static_cast<float>(board.marker_m),
                                           MakeDictionary(board.dictionary));
}

}  // namespace percept::calib::internal
