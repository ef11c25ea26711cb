// Board specs, corner geometry (against OpenCV's CharucoBoard), printing, and detection of
// rendered boards: ids that mean the same physical corner however the board is turned.
#include "TestSupport.hpp"

#include "percept/calib/Board.hpp"
#include "percept/calib/BoardSimulation.hpp"
#include "percept/calib/Detection.hpp"
#include "percept/calib/internal/Aruco.hpp"

#include <fstream>
#include <iterator>

namespace percept::test {
namespace {

using namespace percept::calib;

Isometry3d Facing(double distance, double tilt_deg, double roll_deg, const BoardSpec& board) {
    // Board centred on the optical axis, `distance` away, tilted about its x axis, rolled.
    Isometry3d T = Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(roll_deg * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(tilt_deg * M_PI / 180, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(0, 0, distance) - T.linear() * Eigen::Vector3d(board.WidthM() / 2, board.HeightM() / 2, 0);
    return T;
}

const Intrinsics kCamera(640, 480, 520, 520, 319.5, 239.5, {0.08, -0.15, 0.001, -0.0005, 0.05, 0, 0, 0});

double MaxCornerError(const BoardSpec& board, const BoardDetection& d, const Isometry3d& T) {
    double worst = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
        worst = std::max(worst, (kCamera.Project(T * board.Corner(d.ids[i])) - d.pixels[i]).norm());
    }
    return worst;
}

TEST(BoardSpec, ParsesBothFormsAndRejectsBadOnes) {
    const BoardSpec chess = ParseBoardSpec("chessboard:9x6:0.025");
    EXPECT_EQ(chess.type, BoardType::kChessboard);
    EXPECT_EQ(chess.squares_x, 10);
    EXPECT_EQ(chess.InnerCornersY(), 6);
    EXPECT_EQ(chess.CornerCount(), 54);
    EXPECT_TRUE(chess.OrientationUnique());
    EXPECT_EQ(ParseBoardSpec(chess.ToString()).ToString(), chess.ToString());
    const BoardSpec charuco = ParseBoardSpec("charuco:5x7:0.04:0.03:DICT_4X4_50");
    EXPECT_EQ(charuco.type, BoardType::kCharuco);
    EXPECT_EQ(charuco.CornerCount(), 24);
    EXPECT_EQ(charuco.dictionary, "DICT_4X4_50");
    EXPECT_FALSE(ParseBoardSpec("chessboard:8x6:0.03").OrientationUnique());  // 9x7 squares

    EXPECT_ERROR_CONTAINS(ParseBoardSpec("chess:9x6:0.025"), "expected chessboard:");
    EXPECT_ERROR_CONTAINS(ParseBoardSpec("chessboard:9by6:0.025"), "COLSxROWS");
    EXPECT_ERROR_CONTAINS(ParseBoardSpec("chessboard:9x6:abc"), "not a length");
    EXPECT_ERROR_CONTAINS(ParseBoardSpec("chessboard:9x6:0"), "a square of 0 m");
    EXPECT_ERROR_CONTAINS(ParseBoardSpec("chessboard:1x6:0.02"), "3..64 squares");
    EXPECT_ERROR_CONTAINS(ParseBoardSpec("charuco:5x7:0.04:0.05"), "0.2..1 times");
    EXPECT_ERROR_CONTAINS(ParseBoardSpec("charuco:5x7:0.04:0.03:DICT_9X9"), "unknown ArUco dictionary");
    EXPECT_ERROR_CONTAINS(ParseBoardSpec("charuco:20x20:0.04:0.03:DICT_4X4_50"), "needs 200 markers");
}

TEST(BoardSpec, CornersAreOpenCvsCharucoCorners) {
    const BoardSpec board = ParseBoardSpec("charuco:6x5:0.05:0.035:DICT_5X5_100");
    const auto cv_board = internal::MakeCharuco(board);
    ASSERT_EQ(static_cast<int>(cv_board->chessboardCorners.size()), board.CornerCount());
    for (int id = 0; id < board.CornerCount(); ++id) {
        const auto& p = cv_board->chessboardCorners[static_cast<std::size_t>(id)];
        EXPECT_NEAR((board.Corner(id) - Eigen::Vector3d(p.x, p.y, p.z)).norm(), 0.0, 1e-6) << "corner " << id;
    }
}

TEST(BoardSpec, DrawnBoardIsFoundAtItsCorners) {
    for (const char* spec : {"chessboard:9x6:0.025", "charuco:5x7:0.04:0.03"}) {
        const BoardSpec board = ParseBoardSpec(spec);
        const int px = 40;
        const auto image = DrawBoard(board, px);
        EXPECT_EQ(image.width(), (board.squares_x + 2) * px);
        const BoardDetection d = BoardDetector(board).Detect(image.View());
        ASSERT_EQ(static_cast<int>(d.size()), board.CornerCount()) << spec << ": " << d.reason;
        for (std::size_t i = 0; i < d.size(); ++i) {
            const Eigen::Vector3d c = board.Corner(d.ids[i]) / board.square_m * px;
            // Corner between pixels px*(k+1)-1 and px*(k+1): at px*(k+1) - 0.5 in OpenCV's convention.
            EXPECT_NEAR(d.pixels[i].x(), c.x() + px - 0.5, 0.3) << spec << " id " << d.ids[i];
            EXPECT_NEAR(d.pixels[i].y(), c.y() + px - 0.5, 0.3) << spec << " id " << d.ids[i];
        }
    }
}

TEST(BoardSpec, WritesAPdfOfTheBoardsSizeAndAPng) {
    TempDir dir;
    const BoardSpec board = ParseBoardSpec("chessboard:9x6:0.03");
    WriteBoard(dir / "board.pdf", board);
    std::ifstream in(dir / "board.pdf", std::ios::binary);
    const std::string pdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(pdf.rfind("%PDF-1.4", 0), 0u);
    // 12 x 9 squares of 3 cm (the board and a one-square margin) in points.
    EXPECT_NE(pdf.find("/MediaBox [0 0 1020.4724 765.3543]"), std::string::npos);
    EXPECT_NE(pdf.find("%%EOF"), std::string::npos);
    WriteBoard(dir / "board.png", board);
    EXPECT_TRUE(std::filesystem::file_size(dir / "board.png") > 1000);
    EXPECT_ERROR_CONTAINS(WriteBoard(dir / "board.svg", board), "as .pdf or .png");
}

TEST(BoardDetector, ChessboardIdsFollowThePhysicalCornersWhenTheBoardTurns) {
    const BoardSpec board = ParseBoardSpec("chessboard:9x6:0.04");
    const BoardDetector detector(board);
    Rng rng(3);
    for (double roll : {0.0, 90.0, 180.0, 270.0, 160.0}) {
        for (double tilt : {0.0, 35.0}) {
            const Isometry3d T = Facing(0.9, tilt, roll, board);
            ASSERT_TRUE(BoardVisible(board, kCamera, T)) << roll << " " << tilt;
            const auto image = RenderBoardView(board, kCamera, T, rng);
            const BoardDetection d = detector.Detect(image.View());
            ASSERT_EQ(static_cast<int>(d.size()), board.CornerCount()) << "roll " << roll << ": " << d.reason;
            EXPECT_LT(MaxCornerError(board, d, T), 0.35) << "roll " << roll << " tilt " << tilt;
        }
    }
}

TEST(BoardDetector, CharucoFindsPartialViewsAndNamesAMirroredBoard) {
    const BoardSpec board = ParseBoardSpec("charuco:7x5:0.05:0.037:DICT_5X5_100");
    const BoardDetector detector(board);
    Rng rng(5);
    Isometry3d T = Facing(0.8, 25, 200, board);
    auto image = RenderBoardView(board, kCamera, T, rng);
    BoardDetection d = detector.Detect(image.View());
    ASSERT_EQ(static_cast<int>(d.size()), board.CornerCount()) << d.reason;
    EXPECT_LT(MaxCornerError(board, d, T), 0.35);

    // Half the board out of the image: the corners that are seen, with their right ids.
    T.translation().x() += 0.42;
    image = RenderBoardView(board, kCamera, T, rng);
    d = detector.Detect(image.View());
    EXPECT_GE(d.size(), 6u) << d.reason;
    EXPECT_LT(static_cast<int>(d.size()), board.CornerCount());
    EXPECT_LT(MaxCornerError(board, d, T), 0.35);

    // The image mirrored: a board printed mirrored looks like this.
    image = RenderBoardView(board, kCamera, Facing(0.8, 10, 0, board), rng);
    Image<std::uint8_t> mirrored(image.width(), image.height(), 1);
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) mirrored(x, y) = image(image.width() - 1 - x, y);
    }
    d = detector.Detect(mirrored.View());
    EXPECT_TRUE(d.empty());
    EXPECT_NE(d.reason.find("mirrored"), std::string::npos) << d.reason;
}

TEST(BoardDetector, SaysWhyNothingWasFound) {
    const Image<std::uint8_t> blank(640, 480, 1, 128);
    EXPECT_NE(BoardDetector(ParseBoardSpec("chessboard:9x6:0.025")).Detect(blank.View()).reason.find("no chessboard"),
              std::string::npos);
    EXPECT_NE(BoardDetector(ParseBoardSpec("charuco:5x7:0.04:0.03")).Detect(blank.View()).reason.find("no ChArUco"),
              std::string::npos);
    const Image<std::uint8_t> rgb(4, 4, 3);
    EXPECT_ERROR_CONTAINS(BoardDetector(ParseBoardSpec("chessboard:9x6:0.025")).Detect(rgb.View()), "grey image");
}

}  // namespace
}  // namespace percept::test
