#pragma once
/// The master's track stream, `tracks.jsonl` (docs/pipeline.md): one JSON object per line,
/// written after a node output has gone through the trackers.
///
///   {"stamp_ns": int, "camera": str,
///    "tracks": [{"id", "confidence", "position": [x, y, z], "velocity": [x, y, z],
///                "joints": {"nose": [x, y, z], ...}, "stable_id"?, "name"?, "fallen"?: true}],
///    "people": [{"id", "x", "y", "height", "velocity": [vx, vy], "age_s", "confidence"}]}
///
/// World frame, metres; `tracks` are the skeleton tracker's (only reported joints), `people`
/// the people tracker's stream with OpenPTrack's fields (its ids are its own).

#include "percept/core/Time.hpp"
#include "percept/core/Track.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace percept::io {

/// One line of the stream (without the newline).
std::string TrackStreamLine(Stamp stamp_ns, const std::string& camera_id, const std::vector<Track>& tracks,
                            const std::vector<Track>& people);

/// A line read back. `people` tracks have position (x, y, 0), velocity (vx, vy, 0), height_m,
/// confidence and first_seen_ns = stamp_ns - age_s; skeleton tracks have id, confidence,
/// position, velocity and the joints listed (valid), the others invalid.
struct TrackStreamRecord {
    Stamp stamp_ns = 0;
    std::string camera_id;
    std::vector<Track> tracks, people;
};
/// Throws percept::Error for a line that is not such an object (malformed JSON, a missing or
/// mistyped field, an unknown joint name, a non-finite number), naming the problem.
TrackStreamRecord ParseTrackStreamLine(const std::string& line);

/// Writes the stream to a file, one line per Write. Throws percept::Error when the file cannot
/// be opened or a write fails.
class TrackStreamWriter {
public:
    explicit TrackStreamWriter(const std::filesystem::path& file);
    void Write(Stamp stamp_ns, const std::string& camera_id, const std::vector<Track>& tracks,
               const std::vector<Track>& people);
    /// Flushes; throws when anything written failed.
    void Close();
    std::size_t lines() const { return lines_; }

private:
    std::filesystem::path path_;
    std::ofstream out_;
    std::size_t lines_ = 0;
};

}  // namespace percept::io
