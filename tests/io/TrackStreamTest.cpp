// The track stream (tracks.jsonl): written lines read back, and malformed lines refused.
#include "percept/io/TrackStream.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace percept::test {
namespace {

TEST(TrackStream, LinesReadBackAsWritten) {
    Track skeleton;
    skeleton.id = 7;
    skeleton.confidence = 0.5f;
    skeleton.position = {1, 2, 0};
    skeleton.velocity = {0.5, -0.25, 0};
    Skeleton3D s;
    s[Joint::kNose].position = {1, 2, 1.7};
    s[Joint::kNose].valid = true;
    s[Joint::kLeftAnkle].position = {1.1, 2, 0.1};
    s[Joint::kLeftAnkle].valid = true;
    s[Joint::kRightAnkle].position = {9, 9, 9};  // not reported
    skeleton.skeleton = s;
    Track person;
    person.id = 3;
    person.position = {4, 5, 0};
    person.velocity = {0.1, 0.2, 0};
    person.height_m = 1.75;
    person.confidence = 0.9f;
    person.first_seen_ns = 1'000'000'000;
    const Stamp t = 3'500'000'000;
    const std::string line = io::TrackStreamLine(t, "cam2", {skeleton}, {person});
    EXPECT_EQ(line.find('\n'), std::string::npos);
    const io::TrackStreamRecord r = io::ParseTrackStreamLine(line);
    EXPECT_EQ(r.stamp_ns, t);
    EXPECT_EQ(r.camera_id, "cam2");
    ASSERT_EQ(r.tracks.size(), 1u);
    ASSERT_EQ(r.people.size(), 1u);
    const Track& a = r.tracks[0];
    EXPECT_EQ(a.id, 7);
    EXPECT_FLOAT_EQ(a.confidence, 0.5f);
    EXPECT_EQ(a.position, skeleton.position);
    EXPECT_EQ(a.velocity, skeleton.velocity);
    ASSERT_TRUE(a.skeleton);
    EXPECT_EQ(a.skeleton->CountValid(), 2);
    EXPECT_EQ((*a.skeleton)[Joint::kNose].position, s[Joint::kNose].position);
    EXPECT_FALSE((*a.skeleton)[Joint::kRightAnkle].valid);
    const Track& p = r.people[0];
    EXPECT_EQ(p.id, 3);
    EXPECT_EQ(p.position, person.position);
    EXPECT_EQ(p.velocity, person.velocity);
    EXPECT_DOUBLE_EQ(p.height_m, 1.75);
    EXPECT_EQ(p.first_seen_ns, person.first_seen_ns);  // age_s 2.5
    EXPECT_NE(line.find("\"age_s\":2.5"), std::string::npos) << line;
}

TEST(TrackStream, StableIdsAndNamesAreWrittenOnlyWhenKnown) {
    Track known, unknown;
    known.id = 4, known.stable_id = 12, known.name = "Ada";
    unknown.id = 5;
    const std::string line = io::TrackStreamLine(1, "a", {known, unknown}, {});
    EXPECT_EQ(line.find("\"stable_id\":-1"), std::string::npos) << line;
    const auto r = io::ParseTrackStreamLine(line);
    ASSERT_EQ(r.tracks.size(), 2u);
    EXPECT_EQ(r.tracks[0].stable_id, 12);
    EXPECT_EQ(r.tracks[0].name, "Ada");
    EXPECT_EQ(r.tracks[1].stable_id, -1);
    EXPECT_EQ(r.tracks[1].name, "");
    const std::string head = R"({"stamp_ns": 1, "camera": "a", "people": [], "tracks": [{"id": 1, "confidence": 1, )"
                             R"("position": [0, 0, 0], "velocity": [0, 0, 0], )";
    EXPECT_ERROR_CONTAINS(io::ParseTrackStreamLine(head + R"("stable_id": -3}]})"), "stable_id");
    EXPECT_ERROR_CONTAINS(io::ParseTrackStreamLine(head + R"("name": 5}]})"), "name is not a string");
}

TEST(TrackStream, FallenIsWrittenOnlyWhenTrueAndReadBack) {
    Track down, up;
    down.id = 1, down.fallen = true;
    up.id = 2;
    const std::string line = io::TrackStreamLine(1, "a", {down, up}, {});
    EXPECT_EQ(line.find("\"fallen\":false"), std::string::npos) << line;
    const auto r = io::ParseTrackStreamLine(line);
    ASSERT_EQ(r.tracks.size(), 2u);
    EXPECT_TRUE(r.tracks[0].fallen);
    EXPECT_FALSE(r.tracks[1].fallen);
    const std::string head = R"({"stamp_ns": 1, "camera": "a", "people": [], "tracks": [{"id": 1, "confidence": 1, )"
                             R"("position": [0, 0, 0], "velocity": [0, 0, 0], )";
    EXPECT_ERROR_CONTAINS(io::ParseTrackStreamLine(head + R"("fallen": 1}]})"), "fallen is not true or false");
}

TEST(TrackStream, MalformedLinesAreErrorsNamingTheProblem) {
    EXPECT_ERROR_CONTAINS(io::ParseTrackStreamLine("{\"stamp_ns\": 1"), "not a track stream line");
    EXPECT_ERROR_CONTAINS(io::ParseTrackStreamLine("[1, 2]"), "must be a JSON object");
    EXPECT_ERROR_CONTAINS(io::ParseTrackStreamLine(R"({"camera": "a", "tracks": [], "people": []})"), "stamp_ns");
    EXPECT_ERROR_CONTAINS(io::ParseTrackStreamLine(R"({"stamp_ns": 1, "camera": "a", "people": []})"), "'tracks'");
    const std::string bad_joint =
        R"({"stamp_ns": 1, "camera": "a", "people": [], "tracks": [{"id": 1, "confidence": 1, "position": [0, 0, 0],
            "velocity": [0, 0, 0], "joints": {"tail": [0, 0, 0]}}]})";
    EXPECT_ERROR_CONTAINS(io::ParseTrackStreamLine(bad_joint), "unknown joint 'tail'");
    const std::string short_vec =
        R"({"stamp_ns": 1, "camera": "a", "people": [], "tracks": [{"id": 1, "confidence": 1, "position": [0, 0],
            "velocity": [0, 0, 0], "joints": {}}]})";
    EXPECT_ERROR_CONTAINS(io::ParseTrackStreamLine(short_vec), "track position is not an array of 3");
    const std::string no_id = R"({"stamp_ns": 1, "camera": "a", "tracks": [], "people": [{"x": 0}]})";
    EXPECT_ERROR_CONTAINS(io::ParseTrackStreamLine(no_id), "no integer id");
}

TEST(TrackStream, TheWriterWritesOneLinePerCallAndRefusesAFolder) {
    TempDir dir;
    {
        io::TrackStreamWriter w(dir / "t.jsonl");
        w.Write(1, "a", {}, {});
        w.Write(2, "b", {}, {});
        w.Close();
        EXPECT_EQ(w.lines(), 2u);
    }
    std::ifstream in(dir / "t.jsonl");
    std::string line;
    int n = 0;
    while (std::getline(in, line)) EXPECT_EQ(io::ParseTrackStreamLine(line).stamp_ns, ++n);
    EXPECT_EQ(n, 2);
    EXPECT_ERROR_CONTAINS(io::TrackStreamWriter(dir.path()), "cannot write");
}

}  // namespace
}  // namespace percept::test
