#include "percept/eval/Reid.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Random.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/reid/FaceFinder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <set>

namespace percept::eval {
namespace fs = std::filesystem;
namespace {

using reid::TrackIdentity;

// One event of a sequence: a face seen by a track (face >= 0), a frame without a face
// (face < 0, counts time), or the track's end.
struct Event {
    enum Kind { kFrame, kEnd } kind;
    reid::TrackKey track;
    int person;
    int face;  // index into the person's faces, -1: no face visible
    int step;
};

template <typename T>
void Shuffle(std::vector<T>& v, Rng& rng) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[static_cast<std::size_t>(rng.Next() % i)]);
}

// The sequence: people visit in random order, at most `concurrent` at once, each visit
// showing its own share of the person's photos.
std::vector<Event> MakeSequence(const std::vector<std::vector<reid::FaceEmbedding>>& people,
                                const ReidSequenceConfig& c, Rng& rng) {
    struct Visit {
        std::vector<int> frames;  // face index or -1 per frame
    };
    std::vector<std::vector<Visit>> visits(people.size());
    for (std::size_t p = 0; p < people.size(); ++p) {
        std::vector<int> crops(people[p].size());
        for (std::size_t k = 0; k < crops.size(); ++k) crops[k] = static_cast<int>(k);
        Shuffle(crops, rng);
        const std::size_t nv = std::min<std::size_t>(crops.size(), static_cast<std::size_t>(c.max_visits));
        std::vector<std::vector<int>> share(nv);
        for (std::size_t k = 0; k < crops.size(); ++k) share[k % nv].push_back(crops[k]);
        for (auto& s : share) {
            Visit v;
            const int n = c.min_frames + static_cast<int>(rng.Next() % static_cast<std::uint64_t>(c.max_frames - c.min_frames + 1));
            for (int f = 0; f < n; ++f)
                v.frames.push_back(rng.Chance(c.face_visible) ? s[rng.Next() % s.size()] : -1);
            visits[p].push_back(std::move(v));
        }
    }
    struct Live {
        reid::TrackKey track;
        int person;
        std::size_t next = 0;
        const Visit* visit;
    };
    std::vector<Event> events;
    std::vector<std::size_t> visited(people.size(), 0);
    std::vector<Live> live;
    reid::TrackKey next_track = 1;
    for (int step = 0;; ++step) {
        std::set<int> in_room;
        for (const auto& l : live) in_room.insert(l.person);
        std::vector<int> free;
        for (std::size_t p = 0; p < people.size(); ++p)
            if (visited[p] < visits[p].size() && !in_room.count(static_cast<int>(p))) free.push_back(static_cast<int>(p));
        Shuffle(free, rng);
        for (const int p : free) {
            if (static_cast<int>(live.size()) >= c.concurrent) break;
            live.push_back({next_track++, p, 0, &visits[static_cast<std::size_t>(p)][visited[static_cast<std::size_t>(p)]++]});
        }
        if (live.empty()) break;
        for (auto& l : live) events.push_back({Event::kFrame, l.track, l.person, l.visit->frames[l.next++], step});
        for (auto it = live.begin(); it != live.end();) {
            if (it->next == it->visit->frames.size()) {
                events.push_back({Event::kEnd, it->track, it->person, -1, step});
                it = live.erase(it);
            } else {
                ++it;
            }
        }
    }
    return events;
}

}  // namespace

std::size_t FaceIdentitySet::crops() const {
    std::size_t n = 0;
    for (const auto& f : faces) n += f.size();
    return n;
}

FaceIdentitySet EmbedIdentityFolders(const fs::path& dir, reid::FaceEmbedder& embedder, const reid::FaceFinder* finder) {
    if (!fs::is_directory(dir)) PERCEPT_THROW("{} is not a folder of identity subfolders", dir.string());
    std::vector<fs::path> people;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_directory()) people.push_back(e.path());
    std::sort(people.begin(), people.end());
    FaceIdentitySet set;
    for (const auto& person : people) {
        std::vector<fs::path> crops;
        for (const auto& e : fs::directory_iterator(person))
            if (e.is_regular_file() && e.path().filename().string().front() != '.') crops.push_back(e.path());
        std::sort(crops.begin(), crops.end());
        if (crops.empty()) continue;
        set.names.push_back(person.filename().string());
        set.faces.emplace_back();
        for (const auto& c : crops) {
            const ColorImage im = io::ReadColor(c);
            const auto t0 = std::chrono::steady_clock::now();
            std::vector<reid::FoundFace> found;
            if (finder) found = finder->Find(im);
            if (!found.empty()) ++set.aligned;
            set.faces.back().push_back(embedder.Embed(found.empty() ? im : found.front().chip));
            set.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
    }
    return set;
}

std::vector<reid::FaceIdentifierConfig> TableMethods(const reid::FaceLikelihood& likelihood) {
    std::vector<reid::FaceIdentifierConfig> m(3);
    m[0].method = reid::IdentifyMethod::kBayesian;
    m[1].method = reid::IdentifyMethod::kMajorityVote;
    m[2].method = reid::IdentifyMethod::kNearestNeighbour;
    for (auto& c : m) c.likelihood = likelihood;
    return m;
}

std::vector<ReidScore> RunReidSequences(const std::vector<std::vector<reid::FaceEmbedding>>& people,
                                        const std::vector<reid::FaceIdentifierConfig>& methods,
                                        const ReidSequenceConfig& config,
                                        const std::vector<std::vector<reid::FaceEmbedding>>& strangers) {
    std::size_t with_faces = 0;
    for (const auto& p : people) with_faces += !p.empty();
    if (with_faces < 2 || with_faces != people.size())
        PERCEPT_THROW("re-id sequences need at least 2 people, each with a face ({} of {} have faces)", with_faces,
                      people.size());
    PERCEPT_ENSURE(config.min_frames >= 1 && config.max_frames >= config.min_frames, "bad frame range {}..{}",
                   config.min_frames, config.max_frames);
    PERCEPT_ENSURE(config.max_visits >= 1 && config.concurrent >= 1, "max_visits and concurrent must be >= 1");
    std::vector<ReidScore> scores(methods.size());
    for (std::size_t m = 0; m < methods.size(); ++m) scores[m].method = reid::MethodName(methods[m].method);
    for (int s = 0; s < config.sequences; ++s) {
        Rng rng(SubSeed(config.seed, static_cast<std::uint64_t>(s)));
        const auto events = MakeSequence(people, config, rng);
        for (std::size_t m = 0; m < methods.size(); ++m) {
            ReidScore& score = scores[m];
            reid::FaceIdentifier identifier(methods[m]);
            std::map<reid::IdentityId, int> owner;  // identity -> the person whose track created it
            for (std::size_t k = 0; k < strangers.size(); ++k) {
                const auto id = static_cast<reid::IdentityId>(k + 1);
                identifier.AddKnown({id, "", strangers[k]});
                owner[id] = -1;
            }
            struct TrackInfo {
                int person, start;
                bool is_return;
                int decided_step = -1;
            };
            std::map<reid::TrackKey, TrackInfo> live;
            auto owns = [&](int person) {
                return std::any_of(owner.begin(), owner.end(), [&](const auto& o) { return o.second == person; });
            };
            for (const Event& e : events) {
                if (!live.count(e.track)) live[e.track] = {e.person, e.step, owns(e.person)};
                if (e.kind == Event::kFrame) {
                    if (e.face >= 0)
                        identifier.Observe(e.track, people[static_cast<std::size_t>(e.person)][static_cast<std::size_t>(e.face)]);
                    // A decision can come on any live track (Sinkhorn couples them).
                    for (auto& [key, info] : live) {
                        const auto id = identifier.Identity(key);
                        if (info.decided_step >= 0 || !id || id->state == TrackIdentity::State::kUndecided) continue;
                        info.decided_step = e.step;
                        if (id->state == TrackIdentity::State::kNew) owner[id->identity] = info.person;
                    }
                    continue;
                }
                const TrackInfo info = live.at(e.track);
                const auto id = identifier.Identity(e.track);
                ++score.tracks;
                score.returns += info.is_return;
                if (!id || id->state == TrackIdentity::State::kUndecided) {
                    ++score.undecided;
                } else if (id->state == TrackIdentity::State::kNew) {
                    ++(info.is_return ? score.duplicate : score.first_right);
                } else if (owner.at(id->identity) == info.person) {
                    ++score.success;
                    score.reid_faces.Add(double(id->faces_at_decision));
                    score.reid_frames.Add(double(info.decided_step - info.start + 1));
                } else {
                    ++score.failure;
                }
                identifier.EndTrack(e.track);
                live.erase(e.track);
            }
        }
    }
    return scores;
}

std::string ReidProtocolText(const ReidSequenceConfig& c) {
    return fmt::format(
        "{} sequences per fold (seed {}): the people of one set visit in random order, {} at a time, up to {} visits "
        "each, {}-{} frames per visit, a face in {:.0f} % of frames; each visit shows photos no earlier visit showed. "
        "The gallery starts empty and learns online (Algorithm 4). Success: a return given its own identity; failure: "
        "any track given another person's identity; duplicate: a return declared a new person; re-id time: faces (and "
        "frames) until a successful decision; recover rate: successes / returns (the seed's Table 5.2).",
        c.sequences, c.seed, c.concurrent, c.max_visits, c.min_frames, c.max_frames, 100 * c.face_visible);
}

std::string ReidTable(const std::vector<ReidScore>& scores) {
    std::string md =
        "| method | tracks | returns | success | failure (another's identity) | duplicate (known person as new) | "
        "undecided | first visits new | re-id time [faces] | re-id time [frames] | recover rate |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& s : scores)
        md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {:.2f} | {:.2f} | {:.3f} |\n", s.method, s.tracks,
                          s.returns, s.success, s.failure, s.duplicate, s.undecided, s.first_right, s.reid_faces.mean,
                          s.reid_frames.mean, s.recover_rate());
    return md;
}

std::vector<ReidFold> CrossValidateReid(const std::vector<NamedPeople>& sets, const ReidSequenceConfig& config,
                                        const std::vector<std::vector<reid::FaceEmbedding>>& strangers) {
    std::vector<ReidFold> folds;
    for (std::size_t a = 0; a < sets.size(); ++a)
        for (std::size_t b = 0; b < sets.size(); ++b) {
            if (a == b) continue;
            ReidFold f;
            f.fit_on = sets[a].name;
            f.scored_on = sets[b].name;
            f.fit = reid::FitFaceLikelihood(sets[a].people);
            auto methods = TableMethods(f.fit.likelihood);
            std::vector<reid::FaceIdentifierConfig> caps;
            for (const double cap : kEvidenceCaps) {
                caps.push_back(methods[0]);
                caps.back().max_log_ratio = cap;
            }
            ReidSequenceConfig tune = config;
            tune.seed = Mix(config.seed);  // other sequences than the scored ones
            f.tuning = RunReidSequences(sets[a].people, caps, tune, strangers);
            const auto& t = f.tuning;
            std::size_t best = 0;
            // Most right decisions, a wrong one (another's identity, or a second identity for a
            // known person) costing ten: a wrong name is worse than a late one.
            auto value = [&](std::size_t k) {
                return double(t[k].success + t[k].first_right) - 10.0 * double(t[k].failure + t[k].duplicate);
            };
            for (std::size_t k = 1; k < t.size(); ++k)
                if (value(k) > value(best)) best = k;
            f.max_log_ratio = kEvidenceCaps[best];
            methods[0].max_log_ratio = f.max_log_ratio;
            f.scores = RunReidSequences(sets[b].people, methods, config, strangers);
            folds.push_back(std::move(f));
        }
    return folds;
}

std::string ReidFoldsMarkdown(const std::vector<ReidFold>& folds) {
    std::string md;
    std::vector<ReidScore> total;
    for (const auto& f : folds) {
        const auto& l = f.fit.likelihood;
        md += fmt::format(
            "\n### Fitted on {}, scored on {}\n\nN_p (same person, {} pairs): location {:.3f}, scale {:.3f}, shape {:.2f} "
            "(mean {:.3f}, sd {:.3f}); N_n (different people, {} pairs): location {:.3f}, scale {:.3f}, shape {:.2f} "
            "(mean {:.3f}, sd {:.3f}); the densities cross at {:.3f} (the baselines' threshold); evidence cap chosen on "
            "the fitting set: {} per face.\n\n",
            f.fit_on, f.scored_on, f.fit.same.size(), l.same.location, l.same.scale, l.same.shape, l.same.Mean(),
            l.same.StdDev(), f.fit.different.size(), l.different.location, l.different.scale, l.different.shape,
            l.different.Mean(), l.different.StdDev(), l.Boundary(), f.max_log_ratio);
        md += ReidTable(f.scores);
        md += "\nChoosing the cap on the fitting set's own sequences (Bayesian; other seeds):\n\n";
        auto tuning = f.tuning;
        for (std::size_t k = 0; k < tuning.size(); ++k) tuning[k].method = fmt::format("cap {}", kEvidenceCaps[k]);
        md += ReidTable(tuning);
        if (total.empty()) total = f.scores;
        else
            for (std::size_t m = 0; m < total.size(); ++m) {
                auto& t = total[m];
                const auto& s = f.scores[m];
                t.tracks += s.tracks, t.returns += s.returns, t.success += s.success, t.failure += s.failure;
                t.duplicate += s.duplicate, t.undecided += s.undecided, t.first_right += s.first_right;
                t.reid_faces.Merge(s.reid_faces);
                t.reid_frames.Merge(s.reid_frames);
            }
    }
    if (folds.size() > 1) md += "\n### All folds\n\n" + ReidTable(total);
    return md;
}

std::vector<std::vector<reid::FaceEmbedding>> GroupByLabel(const std::vector<reid::FaceEmbedding>& faces,
                                                           const std::vector<unsigned long>& labels) {
    PERCEPT_ENSURE(faces.size() == labels.size(), "{} faces but {} labels", faces.size(), labels.size());
    std::map<unsigned long, std::vector<reid::FaceEmbedding>> groups;
    for (std::size_t i = 0; i < faces.size(); ++i) groups[labels[i]].push_back(faces[i]);
    std::vector<std::vector<reid::FaceEmbedding>> out;
    for (auto& [label, g] : groups) out.push_back(std::move(g));
    return out;
}

}  // namespace percept::eval
