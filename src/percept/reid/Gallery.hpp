#pragma once
/// The gallery of known people: names and face descriptors (never images) in one SQLite file,
/// kept on the master. Write-ahead logging (a reader never blocks the writer, a kill -9 loses
/// at most the transaction in flight), foreign keys, and secure_delete so that `Forget` wipes a
/// person's descriptors from the file and its log for good, not just unlinks them.
///
/// Schema (version 1): meta(key, value) with the schema version and the descriptor name;
/// people(id, name UNIQUE NOCASE, created_ns, updated_ns); faces(id, person_id -> people
/// ON DELETE CASCADE, descriptor BLOB of 128 little-endian floats, source, added_ns).

#include "percept/reid/FaceIdentifier.hpp"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace percept::reid {

struct GalleryPerson {
    IdentityId id = 0;
    std::string name;  ///< empty for a person learnt online and not named yet
    std::size_t faces = 0;
    std::int64_t created_ns = 0, updated_ns = 0;  ///< Unix time
};

class Gallery {
public:
    enum class Mode { kReadOnly, kReadWrite };
    /// Opens (kReadWrite: creates when missing) a gallery. Throws percept::Error naming the file
    /// when it is not a SQLite database, not a percept gallery, of another schema version, or
    /// made with another face descriptor (its descriptors cannot be compared with this one's).
    explicit Gallery(const std::filesystem::path& file, Mode mode = Mode::kReadWrite);
    Gallery(Gallery&&) noexcept;
    Gallery& operator=(Gallery&&) noexcept;
    ~Gallery();

    /// Adds faces to the person called `name` (case-insensitive), created when new; returns
    /// the person's id. All or nothing: one transaction. Throws on an empty or over-long name,
    /// no faces or a non-finite descriptor.
    IdentityId Enroll(const std::string& name, const std::vector<FaceEmbedding>& faces, const std::string& source = "");
    /// Stores an identity learnt online (FaceIdentifier's), replacing its faces; keeps its name.
    void Save(const KnownIdentity& identity);
    /// Renames a person; throws when the name is taken by another person or the id is unknown.
    void Name(IdentityId id, const std::string& name);

    std::vector<GalleryPerson> List() const;
    std::optional<GalleryPerson> Find(const std::string& name_or_id) const;
    /// Every person with their faces, for FaceIdentifier::AddKnown.
    std::vector<KnownIdentity> Load() const;

    /// Deletes a person (by name or id) and every descriptor of them, for good (secure_delete,
    /// then a WAL checkpoint that truncates the log). False when there is no such person.
    bool Forget(const std::string& name_or_id);

    const std::filesystem::path& file() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace percept::reid
