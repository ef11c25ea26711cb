#include "percept/calib/Board.hpp"

#include "percept/calib/internal/Aruco.hpp"
#include "percept/core/Error.hpp"
#include "percept/io/ImageIo.hpp"

#include <fmt/format.h>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/core.hpp>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace percept::calib {
namespace {

constexpr const char* kForms =
    "expected chessboard:COLSxROWS:SQUARE_M (inner corners, e.g. chessboard:9x6:0.025) or "
    "charuco:COLSxROWS:SQUARE_M:MARKER_M[:DICT] (squares, e.g. charuco:5x7:0.04:0.03:DICT_5X5_100)";

std::vector<std::string> Split(const std::string& text, char sep) {
    std::vector<std::string> parts;
    std::string part;
    std::istringstream in(text);
    while (std::getline(in, part, sep)) parts.push_back(part);
    if (!text.empty() && text.back() == sep) parts.emplace_back();
    return parts;
}

double ParseLength(const std::string& text, const std::string& whole) {
    std::size_t used = 0;
    double value = 0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || text.empty() || !std::isfinite(value)) {
        PERCEPT_THROW("board '{}': '{}' is not a length in metres; {}", whole, text, kForms);
    }
    return value;
}

void ParseSize(const std::string& text, const std::string& whole, int& x, int& y) {
    const auto at = text.find('x');
    auto parse = [&](const std::string& part) {
        std::size_t used = 0;
        int value = 0;
        try {
            value = std::stoi(part, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != part.size() || part.empty()) {
            PERCEPT_THROW("board '{}': '{}' is not COLSxROWS; {}", whole, text, kForms);
        }
        return value;
    };
    if (at == std::string::npos) PERCEPT_THROW("board '{}': '{}' is not COLSxROWS; {}", whole, text, kForms);
    x = parse(text.substr(0, at));
    y = parse(text.substr(at + 1));
}

// The PDF page: one image XObject (8-bit grey, deflated) drawn at the page's size.
void WritePdf(const std::filesystem::path& file, const Image<std::uint8_t>& image, double width_m,
              double height_m) {
    uLongf packed_size = compressBound(static_cast<uLong>(image.size()));
    std::vector<unsigned char> packed(packed_size);
    if (compress2(packed.data(), &packed_size, image.data(), static_cast<uLong>(image.size()), 9) != Z_OK) {
        PERCEPT_THROW("{}: cannot compress the board image", file.string());
    }
    packed.resize(packed_size);
    const double points_per_m = 72.0 / 0.0254;
    const double w = width_m * points_per_m, h = height_m * points_per_m;
    const std::string content = fmt::format("q {:.4f} 0 0 {:.4f} 0 0 cm /Board Do Q\n", w, h);

    std::string pdf = "%PDF-1.4\n%\xE2\xE3\xCF\xD3\n";
    std::vector<std::size_t> offsets;
    auto object = [&](const std::string& body) {
        offsets.push_back(pdf.size());
        pdf += fmt::format("{} 0 obj\n{}\nendobj\n", offsets.size(), body);
    };
    object("<< /Type /Catalog /Pages 2 0 R >>");
    object("<< /Type /Pages /Kids [3 0 R] /Count 1 >>");
    object(fmt::format("<< /Type /Page /Parent 2 0 R /MediaBox [0 0 {:.4f} {:.4f}] "
                       "/Resources << /XObject << /Board 5 0 R >> >> /Contents 4 0 R >>",
                       w, h));
    object(fmt::format("<< /Length {} >>\nstream\n{}endstream", content.size(), content));
    offsets.push_back(pdf.size());
    pdf += fmt::format(
        "5 0 obj\n<< /Type /XObject /Subtype /Image /Width {} /Height {} /ColorSpace /DeviceGray "
        "/BitsPerComponent 8 /Interpolate false /Filter /FlateDecode /Length {} >>\nstream\n",
        image.width(), image.height(), packed.size());
    pdf.append(reinterpret_cast<const char*>(packed.data()), packed.size());
    pdf += "\nendstream\nendobj\n";
    const std::size_t xref = pdf.size();
    pdf += fmt::format("xref\n0 {}\n0000000000 65535 f \n", offsets.size() + 1);
    for (std::size_t offset : offsets) pdf += fmt::format("{:010d} 00000 n \n", offset);
    pdf += fmt::format("trailer\n<< /Size {} /Root 1 0 R >>\nstartxref\n{}\n%%EOF\n",
                       offsets.size() + 1, xref);

    std::ofstream out(file, std::ios::binary);
    out.write(pdf.data(), static_cast<std::streamsize>(pdf.size()));
    out.close();
    if (!out) PERCEPT_THROW("{}: cannot write the board", file.string());
}

}  // namespace

Eigen::Vector3d BoardSpec::Corner(int id) const {
    const int c = id % InnerCornersX(), r = id / InnerCornersX();
    return {(c + 1) * square_m, (r + 1) * square_m, 0.0};
}

bool BoardSpec::OrientationUnique() const {
    return type == BoardType::kCharuco || (squares_x + squares_y) % 2 == 1;
}

void BoardSpec::Validate() const {
    const std::string name = ToString();
    PERCEPT_ENSURE(squares_x >= 3 && squares_y >= 3 && squares_x <= 64 && squares_y <= 64,
                   "board {}: {}x{} squares; a board has 3..64 squares per side", name,
                   squares_x, squares_y);
    PERCEPT_ENSURE(std::isfinite(square_m) && square_m >= 1e-3 && square_m <= 2.0,
                   "board {}: a square of {} m; expected 0.001..2 m", name, square_m);
    if (type == BoardType::kCharuco) {
        PERCEPT_ENSURE(std::isfinite(marker_m) && marker_m > 0.2 * square_m && marker_m < square_m,
                       "board {}: a marker of {} m in a square of {} m; a marker is 0.2..1 times "
                       "its square",
                       name, marker_m, square_m);
        const int markers = (squares_x * squares_y) / 2;
        const int available = internal::DictionarySize(dictionary);  // throws when unknown
        PERCEPT_ENSURE(available >= markers, "board {}: needs {} markers, {} has {}", name,
                       markers, dictionary, available);
    }
}

std::string BoardSpec::ToString() const {
    if (type == BoardType::kChessboard) {
        return fmt::format("chessboard:{}x{}:{}", InnerCornersX(), InnerCornersY(), square_m);
    }
    return fmt::format("charuco:{}x{}:{}:{}:{}", squares_x, squares_y, square_m, marker_m,
                       dictionary);
}

BoardSpec ParseBoardSpec(const std::string& text) {
    const auto parts = Split(text, ':');
    BoardSpec board;
    if (parts.size() == 3 && parts[0] == "chessboard") {
        board.type = BoardType::kChessboard;
        int cx = 0, cy = 0;
        ParseSize(parts[1], text, cx, cy);
        board.squares_x = cx + 1;
        board.squares_y = cy + 1;
        board.square_m = ParseLength(parts[2], text);
    } else if ((parts.size() == 4 || parts.size() == 5) && parts[0] == "charuco") {
        board.type = BoardType::kCharuco;
        ParseSize(parts[1], text, board.squares_x, board.squares_y);
        board.square_m = ParseLength(parts[2], text);
        board.marker_m = ParseLength(parts[3], text);
        if (parts.size() == 5) board.dictionary = parts[4];
    } else {
        PERCEPT_THROW("board '{}': {}", text, kForms);
    }
    board.Validate();
    return board;
}

Image<std::uint8_t> DrawBoard(const BoardSpec& board, int px_per_square) {
    board.Validate();
    PERCEPT_ENSURE(px_per_square >= 4 && px_per_square <= 2000, "{} pixels per square: expected 4..2000",
                   px_per_square);
    const int w = (board.squares_x + 2) * px_per_square, h = (board.squares_y + 2) * px_per_square;
    Image<std::uint8_t> out(w, h, 1, 255);
    if (board.type == BoardType::kChessboard) {
        // Square (0, 0) is black, as OpenCV draws its pattern.
        for (int y = px_per_square; y < h - px_per_square; ++y) {
            for (int x = px_per_square; x < w - px_per_square; ++x) {
                const int sx = (x - px_per_square) / px_per_square, sy = (y - px_per_square) / px_per_square;
                if ((sx + sy) % 2 == 0) out(x, y) = 0;
            }
        }
        return out;
    }
    const auto charuco = internal::MakeCharuco(board);
    cv::Mat drawn;
    charuco->draw(cv::Size(board.squares_x * px_per_square, board.squares_y * px_per_square), drawn, 0, 1);
    for (int y = 0; y < drawn.rows; ++y) {
        for (int x = 0; x < drawn.cols; ++x) out(x + px_per_square, y + px_per_square) = drawn.at<std::uint8_t>(y, x);
    }
    return out;
}

void WriteBoard(const std::filesystem::path& file, const BoardSpec& board) {
    board.Validate();
    const auto ext = file.extension().string();
    if (ext == ".png") {
        // 300 dpi: pixels per square from the square's size.
        const int px = std::max(4, static_cast<int>(std::lround(board.square_m / 0.0254 * 300)));
        io::WriteImage8(file, DrawBoard(board, px));
    } else if (ext == ".pdf") {
        // Up to 20 pixels per millimetre (sharp at any printer resolution), at most 16 Mpixel.
        const double squares = (board.squares_x + 2.0) * (board.squares_y + 2.0);
        const int px = std::clamp(
            static_cast<int>(std::min(board.square_m * 20000, std::sqrt(16e6 / squares))), 8, 2000);
        WritePdf(file, DrawBoard(board, px), (board.squares_x + 2) * board.square_m,
                 (board.squares_y + 2) * board.square_m);
    } else {
        PERCEPT_THROW("{}: a board is written as .pdf or .png, not '{}'", file.string(), ext);
    }
}

}  // namespace percept::calib
