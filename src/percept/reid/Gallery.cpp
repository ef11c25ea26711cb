#include "percept/reid/Gallery.hpp"

#include "percept/core/Error.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

namespace percept::reid {
namespace {

constexpr int kSchemaVersion = 1;
constexpr std::size_t kMaxNameLength = 200;

std::int64_t NowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string Blob(const FaceEmbedding& f) {
    std::string b(kEmbeddingSize * 4, '\0');
    for (int i = 0; i < kEmbeddingSize; ++i) {
        std::uint32_t u;
        std::memcpy(&u, &f[static_cast<std::size_t>(i)], 4);
        for (int k = 0; k < 4; ++k) b[static_cast<std::size_t>(4 * i + k)] = static_cast<char>((u >> (8 * k)) & 0xff);
    }
    return b;
}

bool FromBlob(const void* data, int bytes, FaceEmbedding& f) {
    if (bytes != kEmbeddingSize * 4) return false;
    const auto* p = static_cast<const unsigned char*>(data);
    for (int i = 0; i < kEmbeddingSize; ++i) {
        std::uint32_t u = 0;
        for (int k = 0; k < 4; ++k) u |= std::uint32_t(p[4 * i + k]) << (8 * k);
        std::memcpy(&f[static_cast<std::size_t>(i)], &u, 4);
        if (!std::isfinite(f[static_cast<std::size_t>(i)])) return false;
    }
    return true;
}

}  // namespace

struct Gallery::Impl {
    std::filesystem::path file;
    sqlite3* db = nullptr;

    ~Impl() {
        if (db) sqlite3_close_v2(db);
    }
    // Every SQLite error goes through here: a file that is not a database is named as such.
    [[noreturn]] void Fail(const std::string& what) const {
        if (db && sqlite3_errcode(db) == SQLITE_NOTADB)
            PERCEPT_THROW("{} is not a percept gallery (not a SQLite database: {})", file.string(), sqlite3_errmsg(db));
        PERCEPT_THROW("gallery {}: {}: {}", file.string(), what, db ? sqlite3_errmsg(db) : "cannot open");
    }
    void Exec(const char* sql) const {
        if (sqlite3_exec(db, sql, nullptr, nullptr, nullptr) != SQLITE_OK) Fail(sql);
    }

    // A prepared statement, finalized on scope exit.
    struct Stmt {
        const Impl& g;
        sqlite3_stmt* s = nullptr;
        Stmt(const Impl& gallery, const char* sql) : g(gallery) {
            if (sqlite3_prepare_v2(g.db, sql, -1, &s, nullptr) != SQLITE_OK) g.Fail("preparing a query");
        }
        ~Stmt() { sqlite3_finalize(s); }
        Stmt& Bind(int i, std::int64_t v) { return Check(sqlite3_bind_int64(s, i, v)); }
        Stmt& Bind(int i, const std::string& v) { return Check(sqlite3_bind_text(s, i, v.data(), int(v.size()), SQLITE_TRANSIENT)); }
        Stmt& BindBlob(int i, const std::string& v) { return Check(sqlite3_bind_blob(s, i, v.data(), int(v.size()), SQLITE_TRANSIENT)); }
        Stmt& BindNullable(int i, const std::string& v) { return v.empty() ? Check(sqlite3_bind_null(s, i)) : Bind(i, v); }
        Stmt& Check(int rc) {
            if (rc != SQLITE_OK) g.Fail("binding a value");
            return *this;
        }
        bool Step() {
            const int rc = sqlite3_step(s);
            if (rc == SQLITE_ROW) return true;
            if (rc != SQLITE_DONE) g.Fail("query");
            return false;
        }
        std::int64_t Int(int c) const { return sqlite3_column_int64(s, c); }
        std::string Text(int c) const {
            const auto* t = sqlite3_column_text(s, c);
            return t ? reinterpret_cast<const char*>(t) : "";
        }
    };

    // One transaction, rolled back unless committed.
    struct Transaction {
        const Impl& g;
        bool done = false;
        explicit Transaction(const Impl& gallery) : g(gallery) { g.Exec("BEGIN IMMEDIATE"); }
        void Commit() {
            g.Exec("COMMIT");
            done = true;
        }
        ~Transaction() {
            if (!done) sqlite3_exec(g.db, "ROLLBACK", nullptr, nullptr, nullptr);
        }
    };

    // People with their face counts; `where` binds ?1.
    static constexpr const char* kPeople =
        "SELECT p.id, p.name, p.created_ns, p.updated_ns, (SELECT COUNT(*) FROM faces f WHERE f.person_id = p.id) "
        "FROM people p ";
    static GalleryPerson Row(const Stmt& q) {
        return {q.Int(0), q.Text(1), static_cast<std::size_t>(q.Int(4)), q.Int(2), q.Int(3)};
    }
    std::optional<GalleryPerson> ByName(const std::string& name) const {
        Stmt q(*this, (std::string(kPeople) + "WHERE p.name = ?1").c_str());
        q.Bind(1, name);
        return q.Step() ? std::optional(Row(q)) : std::nullopt;
    }
    // By name (case-insensitive), else by id when the text is a number.
    std::optional<GalleryPerson> Person(const std::string& name_or_id) const {
        if (auto p = ByName(name_or_id)) return p;
        if (name_or_id.empty() || name_or_id.size() > 18 || name_or_id.find_first_not_of("0123456789") != std::string::npos)
            return std::nullopt;
        Stmt q(*this, (std::string(kPeople) + "WHERE p.id = ?1").c_str());
        q.Bind(1, std::int64_t(std::stoll(name_or_id)));
        return q.Step() ? std::optional(Row(q)) : std::nullopt;
    }

    void InsertFaces(IdentityId id, const std::vector<FaceEmbedding>& faces, const std::string& source, std::int64_t now) const {
        Stmt ins(*this, "INSERT INTO faces(person_id, descriptor, source, added_ns) VALUES (?1, ?2, ?3, ?4)");
        for (const auto& f : faces) {
            ins.Bind(1, id).BindBlob(2, Blob(f)).Bind(3, source).Bind(4, now);
            ins.Step();
            sqlite3_reset(ins.s);
        }
    }
};

Gallery::Gallery(const std::filesystem::path& file, Mode mode) : impl_(std::make_unique<Impl>()) {
    impl_->file = file;
    if (mode == Mode::kReadOnly && !std::filesystem::exists(file)) PERCEPT_THROW("gallery {} does not exist", file.string());
    const int flags = mode == Mode::kReadOnly ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    if (sqlite3_open_v2(file.c_str(), &impl_->db, flags | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK)
        impl_->Fail("cannot open");
    sqlite3_busy_timeout(impl_->db, 5000);
    auto& g = *impl_;
    bool empty = false;
    {
        Impl::Stmt tables(g, "SELECT COUNT(*) FROM sqlite_master WHERE type = 'table'");
        tables.Step();
        empty = tables.Int(0) == 0;
    }
    if (empty && mode == Mode::kReadOnly) PERCEPT_THROW("gallery {} is empty: not a percept gallery", file.string());
    if (mode == Mode::kReadWrite) {
        g.Exec("PRAGMA journal_mode = WAL");
        g.Exec("PRAGMA synchronous = NORMAL");
    }
    g.Exec("PRAGMA foreign_keys = ON");
    g.Exec("PRAGMA secure_delete = ON");
    if (empty) {
        Impl::Transaction t(g);
        g.Exec("CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
               "CREATE TABLE people(id INTEGER PRIMARY KEY, name TEXT UNIQUE COLLATE NOCASE, created_ns INTEGER NOT "
               "NULL, updated_ns INTEGER NOT NULL);"
               "CREATE TABLE faces(id INTEGER PRIMARY KEY, person_id INTEGER NOT NULL REFERENCES people(id) ON DELETE "
               "CASCADE, descriptor BLOB NOT NULL, source TEXT NOT NULL, added_ns INTEGER NOT NULL);"
               "CREATE INDEX faces_person ON faces(person_id);");
        Impl::Stmt m(g, "INSERT INTO meta(key, value) VALUES ('format', 'percept-gallery'), ('schema_version', ?1), "
                        "('descriptor', ?2)");
        m.Bind(1, std::to_string(kSchemaVersion)).Bind(2, std::string(kFaceDescriptorName));
        m.Step();
        t.Commit();
    }
    Impl::Stmt has_meta(g, "SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'");
    has_meta.Step();
    if (has_meta.Int(0) == 0) PERCEPT_THROW("{} is a SQLite database but not a percept gallery", file.string());
    std::string format, version, descriptor;
    Impl::Stmt meta(g, "SELECT key, value FROM meta");
    while (meta.Step()) {
        const std::string k = meta.Text(0);
        if (k == "format") format = meta.Text(1);
        else if (k == "schema_version") version = meta.Text(1);
        else if (k == "descriptor") descriptor = meta.Text(1);
    }
    if (format != "percept-gallery") PERCEPT_THROW("{} is a SQLite database but not a percept gallery", file.string());
    if (version != std::to_string(kSchemaVersion))
        PERCEPT_THROW("gallery {} has schema version {}, this percept reads version {}", file.string(), version,
                      kSchemaVersion);
    if (descriptor != kFaceDescriptorName)
        PERCEPT_THROW("gallery {} holds descriptors of '{}', this percept computes '{}': they cannot be compared; "
                      "enroll the people again in a new gallery", file.string(), descriptor, kFaceDescriptorName);
}
Gallery::Gallery(Gallery&&) noexcept = default;
Gallery& Gallery::operator=(Gallery&&) noexcept = default;
Gallery::~Gallery() = default;

IdentityId Gallery::Enroll(const std::string& name, const std::vector<FaceEmbedding>& faces, const std::string& source) {
    if (name.empty() || name.size() > kMaxNameLength) PERCEPT_THROW("a name must have 1 to {} characters", kMaxNameLength);
    if (faces.empty()) PERCEPT_THROW("enrolling {} needs at least one face", name);
    for (const auto& f : faces)
        if (!std::all_of(f.begin(), f.end(), [](float v) { return std::isfinite(v); }))
            PERCEPT_THROW("enrolling {}: a face descriptor is not finite", name);
    auto& g = *impl_;
    const std::int64_t now = NowNs();
    Impl::Transaction t(g);
    IdentityId id;
    if (const auto p = g.ByName(name)) {
        id = p->id;
        Impl::Stmt u(g, "UPDATE people SET updated_ns = ?1 WHERE id = ?2");
        u.Bind(1, now).Bind(2, id);
        u.Step();
    } else {
        Impl::Stmt ins(g, "INSERT INTO people(name, created_ns, updated_ns) VALUES (?1, ?2, ?2)");
        ins.Bind(1, name).Bind(2, now);
        ins.Step();
        id = sqlite3_last_insert_rowid(g.db);
    }
    g.InsertFaces(id, faces, source, now);
    t.Commit();
    return id;
}

void Gallery::Save(const KnownIdentity& identity) {
    if (identity.id <= 0) PERCEPT_THROW("saving an identity needs an id > 0, got {}", identity.id);
    auto& g = *impl_;
    const std::int64_t now = NowNs();
    Impl::Transaction t(g);
    Impl::Stmt up(g, "INSERT INTO people(id, name, created_ns, updated_ns) VALUES (?1, ?2, ?3, ?3) ON CONFLICT(id) DO "
                     "UPDATE SET updated_ns = ?3");
    up.Bind(1, identity.id).BindNullable(2, identity.name).Bind(3, now);
    up.Step();
    Impl::Stmt del(g, "DELETE FROM faces WHERE person_id = ?1");
    del.Bind(1, identity.id);
    del.Step();
    g.InsertFaces(identity.id, identity.faces, "online", now);
    t.Commit();
}

void Gallery::Name(IdentityId id, const std::string& name) {
    if (name.empty() || name.size() > kMaxNameLength) PERCEPT_THROW("a name must have 1 to {} characters", kMaxNameLength);
    auto& g = *impl_;
    if (const auto p = g.ByName(name); p && p->id != id)
        PERCEPT_THROW("the name {} is taken by person {}", name, p->id);
    Impl::Stmt u(g, "UPDATE people SET name = ?1, updated_ns = ?2 WHERE id = ?3");
    u.Bind(1, name).Bind(2, NowNs()).Bind(3, id);
    u.Step();
    if (sqlite3_changes(g.db) == 0) PERCEPT_THROW("gallery {} has no person {}", g.file.string(), id);
}

std::vector<GalleryPerson> Gallery::List() const {
    Impl::Stmt q(*impl_, (std::string(Impl::kPeople) + "ORDER BY p.id").c_str());
    std::vector<GalleryPerson> out;
    while (q.Step()) out.push_back(Impl::Row(q));
    return out;
}

std::optional<GalleryPerson> Gallery::Find(const std::string& name_or_id) const { return impl_->Person(name_or_id); }

std::vector<KnownIdentity> Gallery::Load() const {
    std::vector<KnownIdentity> out;
    Impl::Stmt q(*impl_, "SELECT p.id, p.name, f.descriptor FROM people p JOIN faces f ON f.person_id = p.id ORDER BY "
                         "p.id, f.id");
    while (q.Step()) {
        const IdentityId id = q.Int(0);
        if (out.empty() || out.back().id != id) out.push_back({id, q.Text(1), {}});
        FaceEmbedding f;
        if (!FromBlob(sqlite3_column_blob(q.s, 2), sqlite3_column_bytes(q.s, 2), f))
            PERCEPT_THROW("gallery {}: person {} has a corrupt face descriptor", impl_->file.string(), id);
        out.back().faces.push_back(f);
    }
    return out;
}

bool Gallery::Forget(const std::string& name_or_id) {
    auto& g = *impl_;
    const auto p = g.Person(name_or_id);
    if (!p) return false;
    {
        Impl::Transaction t(g);
        Impl::Stmt d(g, "DELETE FROM people WHERE id = ?1");  // faces go by the cascade
        d.Bind(1, p->id);
        d.Step();
        t.Commit();
    }
    // secure_delete zeroed the pages in the log; the checkpoint copies them into the database
    // and truncates the log, so no copy of the descriptors stays behind.
    if (sqlite3_wal_checkpoint_v2(g.db, nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr) != SQLITE_OK)
        g.Fail("checkpoint after forgetting");
    return true;
}

const std::filesystem::path& Gallery::file() const { return impl_->file; }

}  // namespace percept::reid
