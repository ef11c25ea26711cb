#include "percept/reid/FaceIdentifier.hpp"

#include "percept/core/Error.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <unordered_map>

namespace percept::reid {
namespace {

using Face = Eigen::Map<const Eigen::Matrix<float, kEmbeddingSize, 1>>;

// Eq. 5.4: the distance from a face to an identity's closest face.
double MinDistance(const std::vector<FaceEmbedding>& faces, const FaceEmbedding& f) {
    if (faces.empty()) return std::numeric_limits<double>::infinity();
    const Face x(f.data());
    float best = std::numeric_limits<float>::infinity();
    for (const auto& g : faces) best = std::min(best, (Face(g.data()) - x).squaredNorm());  // no temporaries
    return std::sqrt(double(best));
}

bool Finite(const FaceEmbedding& f) {
    return std::all_of(f.begin(), f.end(), [](float v) { return std::isfinite(v); });
}

// Keeps the `cap` most recent faces.
void KeepRecent(std::vector<FaceEmbedding>& faces, std::size_t cap) {
    if (faces.size() > cap) faces.erase(faces.begin(), faces.end() - static_cast<std::ptrdiff_t>(cap));
}

// An identity's faces with a track's appended, the `cap` most recent kept (Algorithm 4's return
// of a track's faces to its identity).
void AddRecent(std::vector<FaceEmbedding>& faces, const std::vector<FaceEmbedding>& more, std::size_t cap) {
    faces.insert(faces.end(), more.begin(), more.end());
    KeepRecent(faces, cap);
}

struct Track {
    std::vector<FaceEmbedding> faces;
    TrackIdentity identity;
    // Bayesian: log of the unnormalised table entries (prior 1 times the likelihoods) per
    // identity slot; NaN (or past the end): computed from `faces` when next needed. A cache,
    // so filled in const code too.
    mutable std::vector<double> log_evidence;
    double log_new = 0;
    // The track's row of the table over the current columns, exponentiated; valid while the
    // columns (Impl::columns_version) and the track's face count are those it was made with.
    mutable Eigen::RowVectorXd row;
    mutable std::uint64_t row_version = ~std::uint64_t(0);
    mutable std::size_t row_faces = 0;
    // Majority vote: a vote per face (0: new person).
    std::vector<IdentityId> votes;
};

}  // namespace

const char* MethodName(IdentifyMethod m) {
    switch (m) {
        case IdentifyMethod::kBayesian: return "bayesian";
        case IdentifyMethod::kMajorityVote: return "majority-vote";
        case IdentifyMethod::kNearestNeighbour: return "nearest-neighbour";
    }
    return "?";
}

double FaceLikelihood::LogRatio(double distance, double max_abs) const {
    const double r = same.LogPdf(distance) - different.LogPdf(distance);
    if (std::isnan(r)) return 0.0;
    return std::clamp(r, -max_abs, max_abs);
}

double FaceLikelihood::Boundary() const {
    double lo = std::min(same.Mean(), different.Mean()), hi = std::max(same.Mean(), different.Mean());
    // The log ratio falls from positive (same-like) to negative between the means: bisect.
    auto f = [&](double d) { return same.LogPdf(d) - different.LogPdf(d); };
    if (!(f(lo) > 0 && f(hi) < 0)) return 0.5 * (lo + hi);
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (f(mid) > 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

FaceLikelihood DefaultFaceLikelihood() { return {}; }

FaceLikelihoodFit FitFaceLikelihood(const std::vector<std::vector<FaceEmbedding>>& identities) {
    std::size_t nonempty = 0;
    for (const auto& id : identities) nonempty += !id.empty();
    if (nonempty < 2) PERCEPT_THROW("fitting the face likelihood needs at least 2 identities with faces, got {}", nonempty);
    FaceLikelihoodFit fit;
    for (std::size_t a = 0; a < identities.size(); ++a)
        for (std::size_t i = 0; i < identities[a].size(); ++i) {
            for (std::size_t j = i + 1; j < identities[a].size(); ++j)
                fit.same.push_back(EmbeddingDistance(identities[a][i], identities[a][j]));
            for (std::size_t b = a + 1; b < identities.size(); ++b)
                for (const auto& g : identities[b]) fit.different.push_back(EmbeddingDistance(identities[a][i], g));
        }
    if (fit.same.size() < 3)
        PERCEPT_THROW("fitting the face likelihood needs at least 3 same-person pairs, got {} (more faces per identity)",
                      fit.same.size());
    fit.likelihood.same = FitSkewNormal(fit.same);
    fit.likelihood.different = FitSkewNormal(fit.different);
    return fit;
}

namespace {
nlohmann::json ToJson(const SkewNormal& d) { return {{"location", d.location}, {"scale", d.scale}, {"shape", d.shape}}; }
SkewNormal FromJson(const nlohmann::json& j, const std::string& where) {
    SkewNormal d{j.at("location").get<double>(), j.at("scale").get<double>(), j.at("shape").get<double>()};
    if (!std::isfinite(d.location) || !std::isfinite(d.scale) || !std::isfinite(d.shape) || d.scale <= 0)
        PERCEPT_THROW("{}: not a valid skew-normal (location, scale > 0, shape; all finite)", where);
    return d;
}
}  // namespace

FaceLikelihood ReadFaceLikelihood(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) PERCEPT_THROW("cannot read the face likelihood {}", file.string());
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(in);
        if (j.value("format", "") != "percept-face-likelihood")
            PERCEPT_THROW("{} is not a face likelihood (no \"format\": \"percept-face-likelihood\")", file.string());
        if (j.value("descriptor", "") != kFaceDescriptorName)
            PERCEPT_THROW("{} was fitted for descriptor '{}', this percept uses '{}': refit it with percept faces "
                          "fit-likelihood", file.string(), j.value("descriptor", ""), kFaceDescriptorName);
        FaceLikelihood l;
        l.same = FromJson(j.at("same"), file.string() + ": same");
        l.different = FromJson(j.at("different"), file.string() + ": different");
        if (!(l.same.Mean() < l.different.Mean()))
            PERCEPT_THROW("{}: the same-person distances are not below the different-person ones", file.string());
        return l;
    } catch (const nlohmann::json::exception& e) {
        PERCEPT_THROW("{}: malformed face likelihood: {}", file.string(), e.what());
    }
}

void WriteFaceLikelihood(const std::filesystem::path& file, const FaceLikelihoodFit& fit, const std::string& fitted_on) {
    const nlohmann::json j = {{"format", "percept-face-likelihood"}, {"version", 1}, {"descriptor", kFaceDescriptorName},
                              {"fitted_on", fitted_on}, {"same", ToJson(fit.likelihood.same)},
                              {"different", ToJson(fit.likelihood.different)}, {"same_pairs", fit.same.size()},
                              {"different_pairs", fit.different.size()}};
    std::ofstream out(file);
    out << j.dump(2) << "\n";
    if (!out) PERCEPT_THROW("cannot write {}", file.string());
}

struct FaceIdentifier::Impl {
    FaceIdentifierConfig cfg;
    std::map<IdentityId, KnownIdentity> known;
    std::set<IdentityId> held;  // identities taken by live tracks
    std::map<TrackKey, Track> tracks;
    IdentityId next_id = 1;
    std::size_t rejected = 0;
    double threshold = 0;  // the baselines' distance threshold
    // Changes whenever the candidate columns or an identity's faces change.
    std::uint64_t columns_version = 0;

    bool Available(IdentityId id) const { return held.find(id) == held.end(); }

    // The nearest available candidate of a face, or 0 when none is closer than the threshold.
    IdentityId NearestUnderThreshold(const FaceEmbedding& f) const {
        IdentityId best = 0;
        double best_d = threshold;
        for (const auto& [id, k] : known)
            if (Available(id))
                if (const double d = MinDistance(k.faces, f); d < best_d) best_d = d, best = id;
        return best;
    }

    void Decide(Track& t, IdentityId id, double p) {
        t.identity.faces_at_decision = t.faces.size();
        t.identity.probability = p;
        if (id == 0) {
            id = next_id++;
            known[id] = KnownIdentity{id, "", {}};
            AddSlot(id);
            t.identity.state = TrackIdentity::State::kNew;
        } else {
            t.identity.state = TrackIdentity::State::kKnown;
        }
        t.identity.identity = id;
        held.insert(id);
        ++columns_version;
        t.log_evidence.clear();
        t.votes.clear();
    }

    // Dense per-identity slots for the tracks' evidence, given when an identity is first
    // known (never reused).
    std::unordered_map<IdentityId, std::size_t> slots;
    void AddSlot(IdentityId id) { slots.emplace(id, slots.size()); }
    std::size_t Slot(IdentityId id) const { return slots.at(id); }
    void Invalidate(IdentityId id) {
        ++columns_version;
        const auto it = slots.find(id);
        if (it == slots.end()) return;
        for (auto& [key, t] : tracks)
            if (it->second < t.log_evidence.size()) t.log_evidence[it->second] = kUnknown;
    }
    static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

    double& EvidenceAt(const Track& t, std::size_t slot) const {
        if (t.log_evidence.size() <= slot) t.log_evidence.resize(slots.size(), kUnknown);
        return t.log_evidence[slot];
    }
    double Evidence(const Track& t, IdentityId id, std::size_t slot) const {
        double& e = EvidenceAt(t, slot);
        if (!std::isnan(e)) return e;
        e = 0;
        for (const auto& f : t.faces)
            e += cfg.likelihood.LogRatio(MinDistance(known.at(id).faces, f), cfg.max_log_ratio);
        return e;
    }

    // The posterior table of every undecided track over the available identities and the
    // new-person column (column 0), balanced by Sinkhorn iteration (Eq. 5.1-5.2).
    struct Table {
        std::vector<IdentityId> cols;
        std::vector<std::pair<TrackKey, const Track*>> rows;
        Eigen::MatrixXd p;
    };
    Table Solve() const {
        Table tb;
        for (const auto& [id, k] : known)
            if (Available(id)) tb.cols.push_back(id);
        for (const auto& [key, t] : tracks)
            if (t.identity.state == TrackIdentity::State::kUndecided && !t.faces.empty()) tb.rows.emplace_back(key, &t);
        const auto nr = static_cast<Eigen::Index>(tb.rows.size()), nc = static_cast<Eigen::Index>(tb.cols.size());
        // K(i, 0) is the new-person column, K(i, 1 + j) candidate j. Each row is shifted by its
        // largest log entry (row scaling is free in Sinkhorn); the "not tracked" row is 1.
        std::vector<std::size_t> col_slots;
        for (const IdentityId id : tb.cols) col_slots.push_back(Slot(id));
        Eigen::MatrixXd k(nr, nc + 1);
        for (Eigen::Index i = 0; i < nr; ++i) {
            const Track& t = *tb.rows[static_cast<std::size_t>(i)].second;
            if (t.row_version != columns_version || t.row_faces != t.faces.size()) {  // only changed rows
                t.row.resize(nc + 1);
                t.row(0) = t.log_new;
                for (Eigen::Index j = 0; j < nc; ++j) {
                    const auto c = static_cast<std::size_t>(j);
                    t.row(j + 1) = Evidence(t, tb.cols[c], col_slots[c]);
                }
                t.row = (t.row.array() - t.row.maxCoeff()).exp();
                t.row_version = columns_version;
                t.row_faces = t.faces.size();
            }
            k.row(i) = t.row;
        }
        Eigen::VectorXd r(nr), c = Eigen::VectorXd::Ones(nc + 1), kc = k * c;
        for (int it = 0; it < cfg.sinkhorn_iterations && nr > 0; ++it) {
            r = kc.cwiseInverse();  // rows (tracks) sum to 1, then columns (identities, with
            const Eigen::VectorXd col = k.transpose() * r;  // their "not tracked" entry 1)
            for (Eigen::Index j = 1; j <= nc; ++j) c(j) = 1.0 / (1.0 + col(j));  // new stays free
            kc.noalias() = k * c;
            if ((kc.cwiseProduct(r).array() - 1.0).abs().maxCoeff() < cfg.sinkhorn_tolerance) break;
        }
        r = kc.cwiseInverse();  // end on exact rows: the decision reads a row
        tb.p = r.asDiagonal() * k * c.asDiagonal();
        return tb;
    }

    // Bayesian update of track `obs` with face `f` (Eq. 5.3-5.5), then the decisions of every
    // undecided track (the coupling through Sinkhorn can settle another track too).
    void UpdateBayesian(Track& obs, const FaceEmbedding& f) {
        for (const auto& [id, k] : known) {
            if (!Available(id)) continue;
            const std::size_t slot = Slot(id);
            if (double& e = EvidenceAt(obs, slot); std::isnan(e))
                Evidence(obs, id, slot);  // from every face, this one included
            else
                e += cfg.likelihood.LogRatio(MinDistance(k.faces, f), cfg.max_log_ratio);
        }
        obs.log_new += std::log(cfg.new_person_weight);
        const Table tb = Solve();
        for (Eigen::Index i = 0; i < tb.p.rows(); ++i) {
            Eigen::Index best = 0;
            const double p = tb.p.row(i).maxCoeff(&best);
            if (p > cfg.accept_probability)
                Decide(tracks.at(tb.rows[static_cast<std::size_t>(i)].first),
                       best == 0 ? 0 : tb.cols[static_cast<std::size_t>(best - 1)], p);
        }
    }

    void UpdateVote(Track& t, const FaceEmbedding& f) {
        t.votes.push_back(NearestUnderThreshold(f));
        if (static_cast<int>(t.votes.size()) < cfg.vote_faces) return;
        std::map<IdentityId, int> count;
        for (const IdentityId v : t.votes)
            if (v == 0 || Available(v)) ++count[v];
        IdentityId best = 0;
        int best_n = count.count(0) ? count[0] : 0;
        for (const auto& [id, n] : count)
            if (id != 0 && n > best_n) best = id, best_n = n;  // ties go to "new person"
        Decide(t, best, double(best_n) / double(t.votes.size()));
    }
};

FaceIdentifier::FaceIdentifier(FaceIdentifierConfig config) : impl_(std::make_unique<Impl>()) {
    PERCEPT_ENSURE(config.accept_probability > 0.5 && config.accept_probability < 1.0,
                   "accept_probability must be in (0.5, 1), got {}", config.accept_probability);
    PERCEPT_ENSURE(config.new_person_weight > 0, "new_person_weight must be > 0, got {}", config.new_person_weight);
    PERCEPT_ENSURE(config.vote_faces >= 1, "vote_faces must be >= 1, got {}", config.vote_faces);
    PERCEPT_ENSURE(config.max_faces_per_identity >= 1, "max_faces_per_identity must be >= 1");
    PERCEPT_ENSURE(config.likelihood.same.scale > 0 && config.likelihood.different.scale > 0,
                   "the likelihood's scales must be > 0");
    impl_->cfg = std::move(config);
    impl_->threshold = impl_->cfg.distance_threshold > 0 ? impl_->cfg.distance_threshold : impl_->cfg.likelihood.Boundary();
}
FaceIdentifier::FaceIdentifier(FaceIdentifier&&) noexcept = default;
FaceIdentifier& FaceIdentifier::operator=(FaceIdentifier&&) noexcept = default;
FaceIdentifier::~FaceIdentifier() = default;

void FaceIdentifier::AddKnown(KnownIdentity identity) {
    if (identity.id <= 0) PERCEPT_THROW("a known identity needs an id > 0, got {}", identity.id);
    if (identity.faces.empty()) PERCEPT_THROW("known identity {} has no faces", identity.id);
    for (const auto& f : identity.faces)
        if (!Finite(f)) PERCEPT_THROW("known identity {} has a non-finite face descriptor", identity.id);
    if (!impl_->Available(identity.id)) PERCEPT_THROW("identity {} is held by a live track", identity.id);
    KeepRecent(identity.faces, impl_->cfg.max_faces_per_identity);
    impl_->next_id = std::max(impl_->next_id, identity.id + 1);
    impl_->AddSlot(identity.id);
    impl_->Invalidate(identity.id);
    const IdentityId id = identity.id;
    impl_->known[id] = std::move(identity);
}

bool FaceIdentifier::Forget(IdentityId id) {
    if (!impl_->known.count(id) || !impl_->Available(id)) return false;
    impl_->known.erase(id);
    impl_->Invalidate(id);
    return true;
}

TrackIdentity FaceIdentifier::Observe(TrackKey key, const FaceEmbedding& face) {
    Track& t = impl_->tracks[key];
    if (!Finite(face)) {
        ++impl_->rejected;
        return t.identity;
    }
    t.faces.push_back(face);
    t.identity.faces = t.faces.size();
    if (t.identity.state != TrackIdentity::State::kUndecided) return t.identity;
    switch (impl_->cfg.method) {
        case IdentifyMethod::kBayesian: impl_->UpdateBayesian(t, face); break;
        case IdentifyMethod::kMajorityVote: impl_->UpdateVote(t, face); break;
        case IdentifyMethod::kNearestNeighbour: impl_->Decide(t, impl_->NearestUnderThreshold(face), 1.0); break;
    }
    return t.identity;
}

void FaceIdentifier::EndTrack(TrackKey key) {
    auto it = impl_->tracks.find(key);
    if (it == impl_->tracks.end()) return;
    Track& t = it->second;
    if (t.identity.state != TrackIdentity::State::kUndecided) {
        const IdentityId id = t.identity.identity;
        AddRecent(impl_->known.at(id).faces, t.faces, impl_->cfg.max_faces_per_identity);
        impl_->held.erase(id);
        impl_->Invalidate(id);
    }
    impl_->tracks.erase(it);
}

std::vector<KnownIdentity> FaceIdentifier::Snapshot() const {
    std::map<IdentityId, KnownIdentity> all = impl_->known;
    for (const auto& [key, t] : impl_->tracks) {
        if (t.identity.state == TrackIdentity::State::kUndecided) continue;
        AddRecent(all.at(t.identity.identity).faces, t.faces, impl_->cfg.max_faces_per_identity);
    }
    std::vector<KnownIdentity> out;
    for (auto& [id, k] : all) out.push_back(std::move(k));
    return out;
}

std::optional<TrackIdentity> FaceIdentifier::Identity(TrackKey key) const {
    const auto it = impl_->tracks.find(key);
    if (it == impl_->tracks.end()) return std::nullopt;
    return it->second.identity;
}

std::vector<std::pair<IdentityId, double>> FaceIdentifier::Posterior(TrackKey key) const {
    const auto it = impl_->tracks.find(key);
    if (it == impl_->tracks.end() || it->second.identity.state != TrackIdentity::State::kUndecided ||
        it->second.faces.empty() || impl_->cfg.method != IdentifyMethod::kBayesian)
        return {};
    const auto tb = impl_->Solve();
    std::vector<std::pair<IdentityId, double>> out;
    for (std::size_t i = 0; i < tb.rows.size(); ++i) {
        if (tb.rows[i].first != key) continue;
        const auto r = static_cast<Eigen::Index>(i);
        out.emplace_back(0, tb.p(r, 0));
        for (std::size_t j = 0; j < tb.cols.size(); ++j) out.emplace_back(tb.cols[j], tb.p(r, static_cast<Eigen::Index>(j + 1)));
    }
    return out;
}

const std::map<IdentityId, KnownIdentity>& FaceIdentifier::known() const { return impl_->known; }
std::size_t FaceIdentifier::live_tracks() const { return impl_->tracks.size(); }
std::size_t FaceIdentifier::rejected_faces() const { return impl_->rejected; }
const FaceIdentifierConfig& FaceIdentifier::config() const { return impl_->cfg; }

}  // namespace percept::reid
