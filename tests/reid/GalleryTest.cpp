// The SQLite gallery: enrolment, reload, forgetting for good, bad files, concurrent readers.
#include "percept/core/Error.hpp"
#include "percept/core/Random.hpp"
#include "percept/reid/Gallery.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

namespace percept::test {
namespace {

namespace fs = std::filesystem;
using reid::FaceEmbedding;
using reid::Gallery;

struct TempDir {
    fs::path path;
    TempDir() {
        path = fs::temp_directory_path() / ("percept-gallery-" + std::to_string(::getpid()) + "-" +
                                            std::to_string(Mix(reinterpret_cast<std::uintptr_t>(this)) % 1000000));
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
};

FaceEmbedding Face(std::uint64_t seed) {
    Rng rng(seed);
    FaceEmbedding f;
    for (auto& v : f) v = static_cast<float>(rng.Gaussian(0, 0.1));
    return f;
}

std::string FileBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

TEST(Gallery, EnrolsListsAndReloadsPeople) {
    TempDir d;
    const auto db = d.path / "g.db";
    {
        Gallery g(db);
        const auto ada = g.Enroll("Ada", {Face(1), Face(2)}, "ada.jpg");
        const auto bob = g.Enroll("Bob", {Face(3)});
        EXPECT_NE(ada, bob);
        EXPECT_EQ(g.Enroll("ada", {Face(4)}), ada);  // names are case-insensitive: same person
    }
    Gallery g(db, Gallery::Mode::kReadOnly);
    const auto people = g.List();
    ASSERT_EQ(people.size(), 2u);
    EXPECT_EQ(people[0].name, "Ada");
    EXPECT_EQ(people[0].faces, 3u);
    EXPECT_EQ(people[1].faces, 1u);
    const auto known = g.Load();
    ASSERT_EQ(known.size(), 2u);
    EXPECT_EQ(known[0].faces[2], Face(4));  // bit-exact round trip
    EXPECT_EQ(g.Find(std::to_string(people[1].id))->name, "Bob");
    EXPECT_FALSE(g.Find("Carol"));
}

TEST(Gallery, SavesIdentitiesLearntOnlineAndNamesThem) {
    TempDir d;
    Gallery g(d.path / "g.db");
    g.Save({7, "", {Face(1), Face(2)}});
    g.Save({7, "", {Face(3)}});  // replaces its faces
    ASSERT_EQ(g.List().size(), 1u);
    EXPECT_EQ(g.List()[0].faces, 1u);
    EXPECT_EQ(g.List()[0].name, "");
    g.Name(7, "Eve");
    EXPECT_EQ(g.Find("eve")->id, 7);
    g.Enroll("Zed", {Face(9)});
    EXPECT_THROW(g.Name(7, "ZED"), Error);  // taken
    EXPECT_THROW(g.Name(99, "Nobody"), Error);
}

TEST(Gallery, ForgetDeletesEveryDescriptorFromTheFiles) {
    TempDir d;
    const auto db = d.path / "g.db";
    const FaceEmbedding secret = Face(42);
    std::string blob(reinterpret_cast<const char*>(secret.data()), sizeof(float) * secret.size());  // little-endian host
    {
        Gallery g(db);
        g.Enroll("Ada", {secret});
        g.Enroll("Bob", {Face(3)});
        ASSERT_TRUE(g.Forget("ada"));
        EXPECT_FALSE(g.Forget("ada"));
        EXPECT_EQ(g.List().size(), 1u);
        // Neither the database nor its write-ahead log holds the descriptor any more.
        EXPECT_EQ(FileBytes(db).find(blob), std::string::npos);
        const fs::path wal = db.string() + "-wal";
        if (fs::exists(wal)) {
            EXPECT_EQ(FileBytes(wal).find(blob), std::string::npos);
        }
    }
    EXPECT_EQ(FileBytes(db).find(blob), std::string::npos);
    EXPECT_EQ(Gallery(db).Load().size(), 1u);
}

TEST(Gallery, RefusesFilesThatAreNotItsOwn) {
    TempDir d;
    const auto junk = d.path / "junk.db";
    std::ofstream(junk) << "this is not a database, just some text that is long enough to matter........";
    EXPECT_THROW(Gallery{junk}, Error);
    EXPECT_THROW(Gallery(d.path / "missing.db", Gallery::Mode::kReadOnly), Error);
    // A SQLite file of another program.
    const auto other = d.path / "other.db";
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(other.c_str(), &db), SQLITE_OK);
    sqlite3_exec(db, "CREATE TABLE t(x)", nullptr, nullptr, nullptr);
    sqlite3_close(db);
    EXPECT_THROW(Gallery{other}, Error);
    // A gallery of another face descriptor.
    const auto foreign = d.path / "foreign.db";
    { Gallery g(foreign); }
    ASSERT_EQ(sqlite3_open(foreign.c_str(), &db), SQLITE_OK);
    sqlite3_exec(db, "UPDATE meta SET value = 'openface nn4.small2' WHERE key = 'descriptor'", nullptr, nullptr, nullptr);
    sqlite3_close(db);
    try {
        Gallery g(foreign);
        FAIL() << "opened a gallery of another descriptor";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("openface"), std::string::npos) << e.what();
    }
    // Bad enrolments change nothing.
    Gallery g(d.path / "g.db");
    EXPECT_THROW(g.Enroll("", {Face(1)}), Error);
    EXPECT_THROW(g.Enroll("Ada", {}), Error);
    FaceEmbedding nan = Face(1);
    nan[0] = std::nanf("");
    EXPECT_THROW(g.Enroll("Ada", {Face(2), nan}), Error);
    EXPECT_TRUE(g.List().empty());
}

TEST(Gallery, SurvivesAKilledWriterAndServesConcurrentReaders) {
    TempDir d;
    const auto db = d.path / "g.db";
    { Gallery(db).Enroll("Ada", {Face(1)}); }
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {  // a writer that keeps enrolling until it is killed
        Gallery g(db);
        for (std::uint64_t i = 0;; ++i) {
            std::string name = "P";
            name += std::to_string(i % 50);
            g.Enroll(name, {Face(100 + i)});
        }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    std::size_t seen = 0;
    for (int k = 0; k < 20; ++k) seen = std::max(seen, Gallery(db, Gallery::Mode::kReadOnly).Load().size());
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    EXPECT_GT(seen, 1u);  // the readers saw the writer's commits while it ran
    Gallery g(db);
    const auto people = g.List();
    EXPECT_GE(people.size(), 2u);
    EXPECT_EQ(g.Load().size(), people.size());  // every committed person whole, none half-written
    Gallery::Mode mode = Gallery::Mode::kReadWrite;
    EXPECT_NO_THROW(Gallery(db, mode).Enroll("Bob", {Face(5)}));
}

}  // namespace
}  // namespace percept::test
