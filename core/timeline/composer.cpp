#include "core/timeline/composer.h"
#include "core/timeline/compose_profile.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <chrono>
#include <ctime>
#include <mutex>

#include "core/compose/finish.h"
#include "core/compose/plan_motion.h"
#include "core/compose/sinc.h"
#include "core/compose/workers.h"
#include "core/models/builtin.h"
#include "core/motion/kinematics.h"
#include "core/util/hash.h"
#include "core/edit/operators.h"
#include "core/text/edit_parser.h"
#include "core/rig/blend.h"
#include "core/rig/foot_contact.h"
#include "core/rig/ground_frame.h"
#include "core/rig/rig.h"
#include "core/text/prompt_parser.h"
#include "core/timeline/validate.h"

namespace mar::timeline {
namespace {

constexpr double kFps = 30.0;
constexpr int kMinFadeHalf = 3;  // frames each side of a cross-lane handover (0.2 s in all)
// The most a cross-lane fade may add to a joint's speed at its fastest: a short fade between two
// far-apart poses (a golf finish handing the arms back to a run) is widened to stay under it.
constexpr float kMaxFadeSpeed = 2.5f;  // m/s

struct Placed {
    const Clip* clip;
    const void* entry;      // Composer::Entry*
    const Motion* motion;   // canonical
    PartSet parts;
    int f0, f1;             // frames [f0, f1)
    bool followsLanePrev;   // starts where its lane predecessor ends
    std::vector<std::pair<int, rig::GroundFrame>> anchors;  // (frame, placement) in frame order
    int holdEnd = 0;        // HoldLast: its parts keep its last pose over [f1, holdEnd) where nothing else plays them
    int holdStart = 0;      // HoldFirst: its parts keep its first pose over [holdStart, f0) where nothing plays or holds them
    // The clip's pose at frame f, placed by the anchor in effect at frame `placedAt` (default f).
    // A crossfade evaluates a clip outside its own ownership span: it must keep the placement
    // the clip has on its side of the boundary, or the fade runs towards where the clip was
    // anchored earlier (metres away after a walk) and the body jumps at the boundary.
    Pose at(int f, std::optional<int> placedAt = std::nullopt) const {
        int k = std::clamp(f - f0, 0, motion->numFrames() - 1);
        int g = placedAt.value_or(f);
        const rig::GroundFrame* pl = &anchors.front().second;
        for (const auto& a : anchors)
            if (a.first <= g) pl = &a.second;
        return pl->toWorld(motion->frames[k]);
    }
};

// Part `part` of dst becomes the blend of a and b at weight w (0 = a, 1 = b).
// (The same as copying the part of blendPoses(a, b, w) into dst, without the two whole-pose copies.)
void blendPart(Pose& dst, const Pose& a, const Pose& b, int part, float w) {
    PartSet bit = partBit(static_cast<Part>(part));
    if (&dst != &a) rig::copyParts(dst, a, bit);
    rig::blendInto(dst, b, rig::JointWeights::of(bit, w));
}

// Half-width (frames) a cross-lane fade of `part` needs so that going from pose `a` to pose `b`
// on the body `around` moves no joint of the part faster than kMaxFadeSpeed. The fade's weight
// is a smoothstep over 2*half frames, whose steepest slope is 1.5 times its mean.
int fadeHalfForGap(const Skeleton& skel, const Pose& around, const Pose& a, const Pose& b, int part) {
    PartSet bit = partBit(static_cast<Part>(part));
    Pose pa = around, pb = around;
    rig::copyParts(pa, a, bit);
    rig::copyParts(pb, b, bit);
    JointPositions ja = jointPositions(skel, pa), jb = jointPositions(skel, pb);
    float gap = 0.0f;
    for (int j : partJoints(static_cast<Part>(part))) gap = std::max(gap, glm::length(ja[j] - jb[j]));
    return static_cast<int>(std::ceil(1.5f * gap * kFps / (2.0f * kMaxFadeSpeed)));
}

}  // namespace

Composer::Composer() : models_(models::defaultModels()) {}
Composer::Composer(model::ModelSet models) : models_(std::move(models)) {}

uint64_t Composer::clipKey(const Clip& c, const model::MotionModel* m, int frames, double speed, int repeat, uint64_t startKey) {
    Fnv1a h;
    h.str(c.prompt);
    h.str(m ? m->cacheKey() : "unknown:" + c.model);
    h.pod(c.seed);
    h.pod(frames);
    h.pod(speed);
    h.pod(repeat);
    h.pod(c.partsOverride.value_or(0xFFFFFFFFu));
    for (VersionId v = c.currentVersion; v != kNoId;) {  // the edit chain to the root
        const Version* ver = c.version(v);
        if (!ver) break;
        h.str(ver->editText);
        h.pod(ver->editStrength);
        h.pod(ver->source.hash());
        if (ver->parent != kNoId && (!ver->prompt.empty() || ver->source)) break;  // a re-prompt or a bake starts the chain
        v = ver->parent;
    }
    h.pod(startKey);
    return h.h;
}

namespace {

// The parts a clip drives after its edits: an edit that swaps sides or moves other parts than the
// prompt named changes which parts the clip owns ("with the left hand" on a right-hand wave: the
// left arm, no longer the right). Sides swap when an edit in the chain mirrors or swaps sides;
// any part the edits changed by more than 5 degrees joins, unless it now only holds still after
// a side swap (the arm that stopped waving).
PartSet editedParts(PartSet parts, const Motion& before, const Motion& after, const std::vector<const Version*>& chain) {
    const int n = std::min(before.numFrames(), after.numFrames());
    auto changed = [&](Part p) {
        for (int f = 0; f < n; ++f)
            for (int j : partJoints(p))
                if (rad2deg(2.0f * std::acos(std::min(1.0f, std::fabs(glm::dot(before.frames[f].rot[j], after.frames[f].rot[j]))))) > 5.0f)
                    return true;
        return false;
    };
    PartSet out = parts;
    for (const Version* v : chain)
        for (const auto& op : parseEdit(v->editText).ops) {
            if (op.op == EditOp::Mirror || op.op == EditOp::SideSwap) {
                PartSet m = 0;
                for (int pi = 0; pi < kNumParts; ++pi)
                    if (out & partBit(static_cast<Part>(pi))) m |= partBit(mirrorPart(static_cast<Part>(pi)));
                out = m;
                continue;
            }
            // Parts an edit names (or the action it adds) join the clip where it changed them;
            // timing edits move everything and name nothing new.
            if (op.op == EditOp::Speed || op.op == EditOp::Timing || op.op == EditOp::Repetitions) continue;
            PartSet named = op.parts | (op.action ? op.action->parts : 0u);
            for (int pi = 0; pi < kNumParts; ++pi)
                if ((named & partBit(static_cast<Part>(pi))) && changed(static_cast<Part>(pi))) out |= partBit(static_cast<Part>(pi));
        }
    return out ? out : parts;
}

}  // namespace

Composer::Entry Composer::generateEntry(const Clip& c, const model::MotionModel* model, int frames, double speed, int repeat,
                                        const std::optional<Pose>& prevEnd) const {
    const Skeleton& skel = defaultSkeleton();
    Entry e;
    if (!model) {
        e.error = "unknown motion model '" + c.model + "' (known: " + models_.namesText() + ")";
        e.motion.frames.assign(static_cast<size_t>(std::max(frames, 1)), prevEnd.value_or(rig::neutralStance(skel)));
        return e;
    }
    // The version generation starts from: the root, or the nearest re-prompt (Version::prompt).
    const Version* root = c.versions.empty() ? nullptr : &c.versions.front();
    // Fits a generated or imported motion to the clip's frames (time-warped by the speed) and
    // puts its first frame at the origin facing +Z.
    auto fit = [&](const Motion& src) {
        Motion m;
        m.fps = static_cast<float>(kFps);
        m.skeleton = src.skeleton;
        for (int f = 0; f < frames; ++f) m.frames.push_back(src.sample(static_cast<float>(f / kFps * speed)));
        rig::GroundFrame pl = rig::GroundFrame::aligning(m.frames.front(), rig::canonicalPose(m.frames.front()));
        for (Pose& p : m.frames) p = pl.toWorld(p);
        return m;
    };
    // The edit chain from the root to the current version, applied in order after generation.
    std::vector<const Version*> chain;
    for (VersionId v = c.currentVersion; v != kNoId;) {
        const Version* ver = c.version(v);
        if (!ver || chain.size() > 10000) break;
        if (ver->parent != kNoId && (!ver->prompt.empty() || ver->source)) {  // a re-prompt or a bake: its ancestors' edits do not apply
            root = ver;
            // Its own edit does (a child of a deleted re-prompt takes over its prompt, DeleteVersion).
            if (!ver->editText.empty()) chain.push_back(ver);
            break;
        }
        if (ver->parent != kNoId && !ver->editText.empty()) chain.push_back(ver);
        v = ver->parent;
    }
    std::reverse(chain.begin(), chain.end());
    edit::EditContext ctx;
    ctx.seed = c.seed;
    ctx.model = model;
    auto applyEdits = [&](Motion m) {
        for (const Version* ver : chain) {
            auto r = edit::applyEdit(m, parseEdit(ver->editText), static_cast<float>(ver->editStrength), ctx);
            if (!r) {
                e.notes.push_back("edit \"" + ver->editText + "\" failed: " + r.message());
                continue;
            }
            for (const auto& sk : r->skipped) e.notes.push_back("edit \"" + ver->editText + "\": " + sk);
            m = std::move(r->motion);
        }
        // Edits may change the length (faster, one more time): the clip keeps its frames,
        // holding the last pose or ending early.
        Motion out = m;
        out.frames.resize(static_cast<size_t>(std::max(frames, 1)), m.frames.empty() ? Pose::rest() : m.frames.back());
        if (!out.contacts.empty()) out.contacts.resize(out.frames.size(), out.contacts.back());
        return out;
    };
    if (root && root->source) {
        e.parts = c.partsOverride.value_or(kAllParts);
        ctx.sourceParts = e.parts;
        e.motion = applyEdits(fit(*root->source));
    } else {
        ActionPlan plan = parsePrompt(c.prompt);
        e.fallback = !plan.understood || plan.fallback;
        e.unused = plan.unused;
        e.notes = plan.notes;
        if (repeat > 1) {
            auto steps = plan.steps;
            for (int r = 1; r < repeat; ++r) plan.steps.insert(plan.steps.end(), steps.begin(), steps.end());
        }
        compose::PlanOptions po;
        po.seed = c.seed;
        po.totalDuration = static_cast<float>(std::clamp(frames / kFps * speed, 0.2, 600.0));
        po.start = prevEnd;
        po.model = model;
        auto pm = compose::motionFromPlan(plan, po);
        if (!pm) {
            e.error = pm.message();
            e.motion.frames.assign(frames, prevEnd.value_or(rig::neutralStance(skel)));
            e.parts = 0;
        } else {
            PartSet parts = 0;
            for (const auto& st : pm->steps) parts |= st.parts;
            e.parts = c.partsOverride ? (*c.partsOverride & kAllParts) : (parts ? parts : kAllParts);
            for (const auto& n : pm->notes) e.notes.push_back(n);
            for (const auto& st : pm->steps)
                for (const auto& id : st.models)
                    if (("+" + e.model + "+").find("+" + id + "+") == std::string::npos) e.model += (e.model.empty() ? "" : "+") + id;
            edit::EditContext known = edit::contextFromPlan(plan, e.parts);
            ctx.sourceAction = known.sourceAction;
            ctx.sourceParts = known.sourceParts;
            Motion generated = fit(pm->motion);
            e.motion = applyEdits(generated);
            if (!c.partsOverride && !chain.empty()) e.parts = editedParts(e.parts, generated, e.motion, chain);
        }
    }
    sanitize(e.motion);
    e.floor = rig::ownGround(e.motion);
    return e;
}

const ClipResult* Composition::result(ClipId id) const {
    for (const auto& r : clips)
        if (r.clip == id) return &r;
    return nullptr;
}

PartSet clipParts(const Clip& c) {
    if (c.partsOverride) return *c.partsOverride & kAllParts;
    ActionPlan plan = parsePrompt(c.prompt);
    PartSet p = 0;
    for (const auto& step : plan.steps)
        for (const auto& a : step) p |= a.parts;
    return p ? p : kAllParts;
}

Result<BakedClip> bakeClip(const Document& doc, ClipId id, Composer& composer) {
    const Clip* c = doc.clip(id);
    if (!c) return Result<BakedClip>::error(Code::NotFound, "no clip " + std::to_string(id));
    Document alone = doc;
    alone.clips.clear();
    alone.clips.push_back(*c);
    alone.clips.back().mute = false;
    for (Lane& l : alone.lanes) l.mute = l.solo = false;
    Composition comp = composer.compose(alone);
    const ClipResult* r = comp.result(id);
    if (!r || !r->ok || !r->error.empty())
        return Result<BakedClip>::error("cannot bake " + describeClip(*c) + ": " + (r && !r->error.empty() ? r->error : std::string("it did not compose")));
    const int n = comp.motion.numFrames();
    const int a = std::clamp(r->firstFrame, 0, std::max(0, n - 1)), b = std::clamp(r->endFrame, a + 1, n);
    BakedClip out;
    out.parts = r->parts ? r->parts : kAllParts;
    out.motion.fps = comp.motion.fps;
    out.motion.skeleton = comp.motion.skeleton;
    out.motion.frames.assign(comp.motion.frames.begin() + a, comp.motion.frames.begin() + b);
    if (comp.motion.contacts.size() == comp.motion.frames.size())
        out.motion.contacts.assign(comp.motion.contacts.begin() + a, comp.motion.contacts.begin() + b);
    return out;
}

double naturalDuration(const std::string& prompt, const std::string& modelName) {
    if (prompt.find_first_not_of(" \t\r\n") == std::string::npos) return 0.0;
    const model::ModelSet& models = models::defaultModels();
    const model::MotionModel* m = models.find(modelName);
    if (!m) m = models.defaultModel();
    if (!m) return 0.0;
    ActionPlan plan = parsePrompt(prompt);
    double total = 0;
    for (const auto& step : plan.steps) {
        float d = 0;
        for (const auto& a : step) d = std::max(d, m->naturalDuration(a));
        total += d;
    }
    return total;
}

void Composer::trimCache() {
    for (auto it = cache_.begin(); it != cache_.end();)
        it = it->second.lastUse + 2 < tick_ ? cache_.erase(it) : std::next(it);
}

namespace {
std::mutex gProfileMutex;
ComposeProfile gProfile;

double threadCpuMs() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}
double wallMs() {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ComposeProfile lastComposeProfile() {
    std::lock_guard<std::mutex> lock(gProfileMutex);
    return gProfile;
}

Composition Composer::compose(const Document& doc, const ComposeOptions& opt) {
    if (last_ && last_->opt == opt && last_->doc == doc) {
        Composition out = last_->result;
        out.motion = finish_.output();
        out.motion.skeleton = defaultSkeleton();
        out.reused = static_cast<int>(out.clips.size());
        out.generated = 0;
        for (ClipResult& r : out.clips) r.cached = true;
        return out;
    }
    Composition out = composeFresh(doc, opt);
    // The motion stays with the finishing stage (its output is out.motion's frames): the copy kept
    // here leaves it out.
    Motion motion = std::move(out.motion);
    last_.emplace(Last{doc, opt, out});
    out.motion = std::move(motion);
    return out;
}

Composition Composer::composeFresh(const Document& doc, const ComposeOptions& opt) {
    ++tick_;
    Composition out;
    const Skeleton& skel = defaultSkeleton();
    double total = std::isfinite(doc.duration()) ? std::clamp(doc.duration(), 0.0, 3600.0) : 0.0;
    const int N = std::max(1, static_cast<int>(std::lround(total * kFps)));
    bool anySolo = std::any_of(doc.lanes.begin(), doc.lanes.end(), [](const Lane& l) { return l.solo; });
    std::vector<const Lane*> lanes;
    for (const auto& l : doc.lanes)
        if (!l.mute && (!anySolo || l.solo)) lanes.push_back(&l);
    std::stable_sort(lanes.begin(), lanes.end(), [](const Lane* a, const Lane* b) { return a->order < b->order; });

    // 1) Generate (or fetch) every clip in its lane's order, conditioned on its predecessor.
    //    Lanes are independent, so they are generated in parallel: each task only reads the
    //    cache and keeps what it generates; the entries are merged afterwards.
    struct LaneItem {
        const Clip* clip;
        uint64_t key;
        int f0, f1;
        bool hit;
        bool follows;
    };
    struct LaneWork {
        std::vector<LaneItem> items;
        std::vector<std::pair<uint64_t, Entry>> fresh;
    };
    // Returns false, leaving `work` empty, when a clip is not cached and !mayGenerate.
    auto runLane = [&](const Lane* lane, LaneWork& work, bool mayGenerate) {
        uint64_t startKey = 0;  // the conditioning pose's bytes, hashed (0: none)
        std::optional<Pose> prevEnd;
        int prevEndFrame = -1000;
        for (const Clip* c : doc.clipsOnLane(lane->id)) {
            if (c->mute || !(c->duration > 0) || !std::isfinite(c->start) || !std::isfinite(c->duration) || c->start < 0) continue;
            int f0 = static_cast<int>(std::lround(c->start * kFps));
            int f1 = std::max(f0 + 1, static_cast<int>(std::lround(c->end() * kFps)));
            f1 = std::min(f1, N + 1);
            if (f0 >= N) continue;
            int frames = f1 - f0;
            double speed = std::isfinite(c->speed) ? std::clamp(c->speed, 0.1, 10.0) : 1.0;
            int repeat = std::clamp(c->repeat, 1, 100);
            const model::MotionModel* model = models_.find(c->model);
            uint64_t key = clipKey(*c, model, frames, speed, repeat, startKey);
            const Entry* e = nullptr;
            auto it = cache_.find(key);
            bool hit = it != cache_.end();
            if (hit) {
                e = &it->second;
            } else if (!mayGenerate) {
                work = {};
                return false;
            } else {
                work.fresh.emplace_back(key, generateEntry(*c, model, frames, speed, repeat, prevEnd));
                e = &work.fresh.back().second;
            }
            work.items.push_back({c, key, f0, f1, hit, f0 <= prevEndFrame + 1});
            prevEnd = rig::canonicalPose(e->motion.frames.back());
            // Successors are keyed by the pose they start from, not by their predecessor: an
            // edit that leaves the end pose as it was regenerates nothing after it.
            Fnv1a ph;
            ph.pod(*prevEnd);
            startKey = ph.h | 1u;
            prevEndFrame = f1;
        }
        return true;
    };
    std::vector<LaneWork> work(lanes.size());
    ComposeProfile profile;
    const double wall0 = wallMs();
    {
        // Lanes served from the cache are done here; only lanes with a clip to generate get a
        // thread (starting one costs more than a whole cached lane).
        std::vector<size_t> toGenerate;
        for (size_t i = 0; i < lanes.size(); ++i)
            if (!runLane(lanes[i], work[i], false)) toGenerate.push_back(i);
        std::vector<double> laneCpu(toGenerate.size(), 0.0);
        auto generateLane = [&](size_t k) {
            double c0 = threadCpuMs();
            runLane(lanes[toGenerate[k]], work[toGenerate[k]], true);
            laneCpu[k] = threadCpuMs() - c0;
        };
        compose::runParallel(static_cast<int>(toGenerate.size()), [&](int k) { generateLane(static_cast<size_t>(k)); });
        profile.generateWallMs = wallMs() - wall0;
        for (double c : laneCpu) profile.generateCpuMs += c;
        profile.lanesGenerated = static_cast<int>(toGenerate.size());
    }
    const double wall1 = wallMs(), cpu1 = threadCpuMs();
    std::vector<Placed> placed;
    std::vector<uint64_t> keyOf, placedIds;  // per placed clip: its cache key, its identity (step 3)
    for (auto& w : work) {
        for (auto& [key, entry] : w.fresh) {
            cache_.insert_or_assign(key, std::move(entry));
            ++out.generated;
        }
        for (const LaneItem& li : w.items) {
            Entry& e = cache_.at(li.key);
            e.lastUse = tick_;
            if (li.hit) ++out.reused;
            placed.push_back(Placed{li.clip, &e, &e.motion, e.parts, li.f0, li.f1, li.follows, {}});
            keyOf.push_back(li.key);
            ClipResult r;
            r.clip = li.clip->id;
            r.ok = e.error.empty();
            r.fallback = e.fallback;
            r.error = e.error;
            r.unused = e.unused;
            r.notes = e.notes;
            r.parts = e.parts;
            r.model = e.model;
            r.firstFrame = li.f0;
            r.endFrame = li.f1;
            r.cached = li.hit;
            out.clips.push_back(r);
            out.boundaries.push_back(li.f0);
        }
    }
    if (cache_.size() > 4 * placed.size() + 64) trimCache();
    std::sort(out.boundaries.begin(), out.boundaries.end());
    out.boundaries.erase(std::unique(out.boundaries.begin(), out.boundaries.end()), out.boundaries.end());

    // Hold after the end (Clip::extend): until the next clip on the same lane starts, or the
    // timeline ends. Auto holds on the first (base) lane only.
    const LaneId baseLane = doc.lanes.empty() ? kNoId : doc.lanes.front().id;
    for (auto& p : placed) {
        const Extend e = p.clip->extend == Extend::Auto ? (p.clip->lane == baseLane ? Extend::HoldLast : Extend::None) : p.clip->extend;
        p.holdEnd = p.f1;
        if (e != Extend::HoldLast) continue;
        p.holdEnd = N;
        for (const auto& q : placed)
            if (&q != &p && q.clip->lane == p.clip->lane && q.f0 >= p.f1) p.holdEnd = std::min(p.holdEnd, q.f0);
    }
    // Hold before the start (Clip::extendBefore): from where its lane falls quiet (the previous
    // clip's end or hold, or the timeline start). Auto holds a lane's first clip when another
    // lane starts earlier, so its parts do not pop in from the rest pose.
    for (auto& p : placed) {
        p.holdStart = p.f0;
        if (p.f0 <= 0) continue;
        int laneQuiet = 0;
        bool first = true, otherEarlier = false;
        for (const auto& q : placed) {
            if (&q == &p) continue;
            if (q.clip->lane == p.clip->lane && q.f0 < p.f0) {
                first = false;
                laneQuiet = std::max(laneQuiet, std::max(q.f1, q.holdEnd));
            }
            if (q.clip->lane != p.clip->lane && q.f0 < p.f0) otherEarlier = true;
        }
        const ExtendBefore e = p.clip->extendBefore == ExtendBefore::Auto ? (first && otherEarlier ? ExtendBefore::HoldFirst : ExtendBefore::None)
                                                                           : p.clip->extendBefore;
        if (e == ExtendBefore::HoldFirst) p.holdStart = std::min(p.f0, laneQuiet);
    }

    // 2) Ownership per piece between consecutive clip boundaries (SINC/STMC rules); parts no
    //    playing clip owns go to the most recently ended clip holding its last pose.
    std::vector<int> cuts{0, N};
    for (const auto& p : placed) {
        cuts.push_back(p.f0);
        cuts.push_back(std::min(p.f1, N));
        cuts.push_back(std::min(p.holdEnd, N));
        cuts.push_back(p.holdStart);
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    std::vector<std::array<int, kNumParts>> ownerIdx(N);  // index into placed, -1 = hold
    for (size_t k = 0; k + 1 < cuts.size(); ++k) {
        int a = cuts[k], b = cuts[k + 1];
        if (a >= N) break;
        std::vector<int> active;
        for (size_t i = 0; i < placed.size(); ++i)
            if (placed[i].f0 <= a && placed[i].f1 >= b && placed[i].parts) active.push_back(static_cast<int>(i));
        std::array<int, kNumParts> own;
        own.fill(-1);
        if (!active.empty()) {
            std::vector<PartSet> parts;
            std::vector<std::string> labels;
            for (int i : active) {
                parts.push_back(placed[i].parts);
                labels.push_back(std::to_string(i));
            }
            std::vector<compose::Conflict> cf;
            auto o = compose::assignParts(parts, &cf, &labels);
            for (int p = 0; p < kNumParts; ++p) own[p] = o[p] >= 0 ? active[o[p]] : -1;
            for (const auto& c : cf) {
                ClipId w = placed[std::stoi(c.winner)].clip->id, l = placed[std::stoi(c.loser)].clip->id;
                double t0 = a / kFps, t1 = b / kFps;
                auto& list = out.conflicts;
                if (!list.empty() && list.back().winner == w && list.back().loser == l && list.back().parts == c.parts &&
                    std::fabs(list.back().end - t0) < 1e-9)
                    list.back().end = t1;
                else
                    list.push_back({w, l, c.parts, t0, t1});
            }
        }
        // A held clip keeps the parts it owned at its end against clips that already played
        // then (they had lost those parts to it); a clip starting after its end takes them.
        for (int part = 0; part < kNumParts; ++part) {
            int best = -1;
            for (size_t i = 0; i < placed.size(); ++i) {
                const Placed& p = placed[i];
                if (p.f1 > a || p.holdEnd < b || p.f1 < 1 || !(p.parts & partBit(static_cast<Part>(part)))) continue;
                if (ownerIdx[std::min(p.f1, N) - 1][part] != static_cast<int>(i)) continue;
                if (best < 0 || p.f1 > placed[best].f1) best = static_cast<int>(i);
            }
            if (best >= 0 && (own[part] < 0 || placed[own[part]].f0 < placed[best].f1)) own[part] = best;
            // Parts still unplayed go to the clip that starts soonest and holds its first pose.
            if (own[part] >= 0) continue;
            for (size_t i = 0; i < placed.size(); ++i) {
                const Placed& p = placed[i];
                if (p.holdStart > a || p.f0 < b || !(p.parts & partBit(static_cast<Part>(part)))) continue;
                if (own[part] < 0 || p.f0 < placed[own[part]].f0) own[part] = static_cast<int>(i);
            }
        }
        for (int f = a; f < std::min(b, N); ++f) ownerIdx[f] = own;
    }
    // 3) Raw composition frame by frame; clips are anchored where the body is when they start
    //    and again whenever they take over the root.
    //    Kept between calls: raw frames before the first frame whose owners differ from the
    //    last call's (or where a clip that was not there before starts) are the same as then,
    //    and so are the anchors clips took before it; the loop resumes there.
    std::vector<std::array<uint64_t, kNumParts>> ownerIds(N);
    {
        std::vector<uint64_t> ident(placed.size());
        for (size_t i = 0; i < placed.size(); ++i) {
            const Placed& p = placed[i];
            Fnv1a h;
            h.pod(keyOf[i]);
            h.pod(p.clip->id);
            h.pod(p.clip->lane);
            h.pod(p.f0);
            h.pod(p.f1);
            h.pod(p.holdEnd);
            if (p.holdStart != p.f0) h.pod(p.holdStart);
            ident[i] = h.h | 1u;  // never 0 (= held)
        }
        for (int f = 0; f < N; ++f)
            for (int part = 0; part < kNumParts; ++part) ownerIds[f][part] = ownerIdx[f][part] >= 0 ? ident[ownerIdx[f][part]] : 0;
        placedIds.swap(ident);
    }
    int resume = 0;
    if (raw_.valid) {
        resume = std::min<int>(N, static_cast<int>(raw_.owners.size()));
        for (int f = 0; f < resume; ++f)
            if (ownerIds[f] != raw_.owners[f]) {
                resume = f;
                break;
            }
        for (size_t i = 0; i < placed.size(); ++i)
            if (!raw_.anchors.count(placedIds[i])) resume = std::min(resume, placed[i].holdStart);
        for (size_t i = 0; i < placed.size(); ++i) {
            auto it = raw_.anchors.find(placedIds[i]);
            if (it == raw_.anchors.end()) continue;
            for (const auto& a : it->second)
                if (a.first < resume) placed[i].anchors.push_back(a);
        }
    }
    std::vector<Pose> raw = raw_.valid ? std::move(raw_.raw) : std::vector<Pose>();
    raw.resize(N);
    raw_.valid = false;
    // Built in place: raw[f] starts as raw[f - 1] (parts nobody owns keep it) and takes each
    // owner's parts from its placed pose, computed once per frame (parts usually share one or two owners).
    const Pose start = resume > 0 ? Pose() : rig::neutralStance(skel);
    std::array<int, kNumParts> srcOf;
    std::array<Pose, kNumParts> src;
    for (int f = resume; f < N; ++f) {
        const Pose& prev = f > 0 ? raw[f - 1] : start;
        for (auto& p : placed) {
            // Anchored where its hold before the start begins, again at its start unless it
            // held the root up to there (it goes on from the held pose), and whenever it
            // takes over the root.
            const int me = static_cast<int>(&p - &placed[0]);
            const bool heldRoot = p.holdStart < p.f0 && f > 0 && ownerIdx[f - 1][0] == me;
            if (f == p.holdStart || (f == p.f0 && !heldRoot) ||
                (f > p.holdStart && f < std::max(p.f1, p.holdEnd) && ownerIdx[f][0] == me && ownerIdx[f - 1][0] != me)) {
                int k = std::clamp(f - p.f0, 0, p.motion->numFrames() - 1);
                p.anchors.push_back({f, rig::GroundFrame::aligning(p.motion->frames[k], prev)});
            }
        }
        Pose& cur = raw[f];
        cur = prev;
        int nSrc = 0;
        for (int part = 0; part < kNumParts; ++part) {
            int o = ownerIdx[f][part];
            if (o < 0) continue;
            int k = 0;
            while (k < nSrc && srcOf[k] != o) ++k;
            if (k == nSrc) {
                srcOf[nSrc] = o;
                src[nSrc++] = placed[o].at(f);
            }
            rig::copyParts(cur, src[k], partBit(static_cast<Part>(part)));
        }
    }
    // 4) Handovers: TEACH Slerp after a lane predecessor, else a crossfade around the boundary.
    //    Each handover reads and writes only its window [lo, hi) of one part. Kept between
    //    calls: below a frame C that no window crosses, where the raw pass kept its frames and
    //    the handovers are the last call's, the frames are the last call's output; only the
    //    handovers at or after C run again.
    auto srcPose = [&](int idx, int f, std::optional<int> placedAt = std::nullopt) {
        // No owner: the part holds its last pose, which is raw at the placing frame (raw
        // at f would be the other side's owner, and that half of the fade would do nothing).
        return idx >= 0 ? placed[idx].at(f, placedAt) : raw[std::clamp(placedAt.value_or(f), 0, N - 1)];
    };
    std::vector<Handover> handovers;
    std::unordered_map<uint64_t, int> gapHalf;  // fadeHalfForGap per handover key, for the next call
    for (int part = 0; part < kNumParts; ++part) {
        for (int b = 1; b < N; ++b) {
            int from = ownerIdx[b - 1][part], to = ownerIdx[b][part];
            if (from == to) continue;
            const Placed* tp = to >= 0 ? &placed[to] : nullptr;
            const Placed* fp = from >= 0 ? &placed[from] : nullptr;
            Handover h;
            h.part = part;
            h.b = b;
            h.from = from;
            h.to = to;
            h.teach = tp && fp && tp->clip->lane == fp->clip->lane && tp->f0 == b;
            Fnv1a key;  // what the handover depends on besides raw frames and placements before C
            key.pod(part);
            key.pod(b);
            key.pod(from >= 0 ? placedIds[from] : 0);
            key.pod(to >= 0 ? placedIds[to] : 0);
            if (h.teach) {
                // The transition ends while "to" still owns the part (another clip may take it
                // over sooner than the clip ends), so its last frame meets the owner's pose.
                int owned = 0;
                while (b + owned < N && ownerIdx[b + owned][part] == to) ++owned;
                h.len = std::clamp(static_cast<int>(std::lround(tp->clip->transitionIn * kFps)), 0, std::max(0, owned - 1));
                if (h.len <= 0) continue;
                h.lo = b - 1;
                h.hi = b + h.len + 1;
            } else {
                // The clip whose edge makes the handover sets the crossfade: the one starting
                // here (its blend in), else the one ending here (its blend out, the editor's
                // out-handle), else whichever is there.
                const bool fromEnds = fp && (fp->f1 == b || fp->holdEnd == b);
                double ov = tp && tp->f0 == b ? tp->clip->blendOverlap
                            : fromEnds        ? fp->clip->blendOverlap
                            : tp              ? tp->clip->blendOverlap
                                              : (fp ? fp->clip->blendOverlap : 0.5);
                // Across lanes the two poses are unrelated: a cut would pop every joint of the
                // part in one frame, so even a zero blend fades over kMinFadeHalf frames a side.
                int half = std::clamp(static_cast<int>(std::lround(std::clamp(ov, 0.0, 5.0) * kFps * 0.5)), kMinFadeHalf, 90);
                key.pod(half);
                // The gap's width needs raw[b] and both sides placed at b: the last call's below resume.
                auto it = b < resume ? raw_.gapHalf.find(key.h) : raw_.gapHalf.end();
                int gap = it != raw_.gapHalf.end() ? it->second
                                                   : fadeHalfForGap(skel, raw[b], srcPose(from, b - 1), srcPose(to, b, b), part);
                gapHalf[key.h] = gap;
                h.len = std::clamp(gap, half, 90);
                h.lo = std::max(0, b - h.len);
                h.hi = std::min(N, b + h.len);
            }
            key.pod(h.teach);
            key.pod(h.len);
            key.pod(h.lo);
            key.pod(h.hi);
            h.key = key.h;
            handovers.push_back(h);
        }
    }
    const std::vector<Pose>* before = finish_.lastInput();
    int keep = std::min(resume, before ? static_cast<int>(before->size()) : 0);
    for (bool moved = true; moved && keep > 0;) {
        moved = false;
        auto cross = [&](const std::vector<Handover>& list) {
            for (const Handover& h : list)
                if (h.lo < keep && h.hi > keep) {
                    keep = h.lo;
                    moved = true;
                }
        };
        cross(handovers);
        cross(raw_.handovers);
        // The handovers wholly below keep must be the last call's.
        auto below = [&](const std::vector<Handover>& list) {
            std::vector<std::array<uint64_t, 3>> v;
            for (const Handover& h : list)
                if (h.hi <= keep) v.push_back({static_cast<uint64_t>(h.lo), static_cast<uint64_t>(h.hi), h.key});
            std::sort(v.begin(), v.end());
            return v;
        };
        auto now = below(handovers), then = below(raw_.handovers);
        if (now != then) {
            std::vector<std::array<uint64_t, 3>> diff;
            std::set_symmetric_difference(now.begin(), now.end(), then.begin(), then.end(), std::back_inserter(diff));
            keep = static_cast<int>(diff.front()[0]);
            moved = true;
        }
    }
    std::vector<Pose> frames(N);
    if (keep > 0) std::copy(before->begin(), before->begin() + keep, frames.begin());
    std::copy(raw.begin() + keep, raw.end(), frames.begin() + keep);
    for (const Handover& h : handovers) {
        if (h.hi <= keep) continue;
        const int part = h.part, b = h.b, from = h.from, to = h.to;
        if (h.teach) {
            const int n = h.len;
            Pose last = frames[b - 1];  // raw, or an earlier fade ending here
            Pose target = srcPose(to, b + n);
            for (int i = 0; i < n && b + i < N; ++i) {
                float w = static_cast<float>(i + 1) / static_cast<float>(n + 1);
                blendPart(frames[b + i], last, target, part, w);
            }
        } else {
            const int half = h.len;
            for (int f = h.lo; f < h.hi; ++f) {
                float w = rig::smooth(static_cast<float>(f - (b - half) + 0.5f) / (2.0f * half));
                // Before the boundary "to" may not have started and after it "from" may have
                // ended: sources clamp to their ends, so the fade stays continuous.
                // Before the boundary the fade starts from what is there (the owner, or an
                // earlier fade still running) towards "to" placed as it will be when it takes
                // over; after it, from "from" placed as it was when it let go towards what is
                // there. So each fade is continuous at both of its ends and at the boundary,
                // also when fades overlap.
                if (f < b) blendPart(frames[f], frames[f], srcPose(to, f, b), part, w);
                else blendPart(frames[f], srcPose(from, f, b - 1), Pose(frames[f]), part, w);
            }
        }
    }
    out.handoverFrom = keep;
    // 5) Finish (sign continuity, foot locking around handovers, ground, contacts): kept
    //    between calls, so only the frames a change reaches are recomputed.
    // Clips arrive with planted feet; sliding can only appear where the legs or the root
    // change hands or a clip is re-anchored, so the lock works around those frames.
    std::vector<uint8_t> near(N, 0);
    auto mark = [&](int b) {
        for (int f = std::max(0, b - 24); f < std::min(N, b + 24); ++f) near[f] = 1;
    };
    for (int f = 1; f < N; ++f)
        for (Part p : {Part::Root, Part::LeftLeg, Part::RightLeg})
            if (ownerIdx[f][static_cast<int>(p)] != ownerIdx[f - 1][static_cast<int>(p)]) mark(f);
    for (const auto& p : placed)
        for (const auto& a : p.anchors) mark(a.first);
    // The ground clamp keeps the floor of whoever owns the legs: a clip standing on its own
    // ground (down the stairs) is not lifted back to y = 0.
    std::vector<float> floor(N, 0.0f);
    for (int f = 0; f < N; ++f) {
        int o = ownerIdx[f][static_cast<int>(Part::LeftLeg)];
        if (o < 0) continue;
        const auto& fl = static_cast<const Entry*>(placed[o].entry)->floor;
        if (!fl.empty()) floor[f] = fl[std::clamp(f - placed[o].f0, 0, static_cast<int>(fl.size()) - 1)];
    }
    out.motion = finish_.run(std::move(frames), near, compose::FinishOptions{opt.footLock, opt.groundClamp}, &floor);
    out.rawFrom = resume;
    out.relocked = finish_.lastRecomputed();
    raw_.raw = std::move(raw);
    raw_.owners = std::move(ownerIds);
    raw_.anchors.clear();
    for (size_t i = 0; i < placed.size(); ++i) raw_.anchors[placedIds[i]] = placed[i].anchors;
    raw_.handovers = std::move(handovers);
    raw_.gapHalf = std::move(gapHalf);
    raw_.valid = true;
    out.motion.skeleton = skel;
    out.owner.resize(N);
    for (int f = 0; f < N; ++f)
        for (int p = 0; p < kNumParts; ++p) out.owner[f][p] = ownerIdx[f][p] >= 0 ? placed[ownerIdx[f][p]].clip->id : kNoId;
    profile.composeWallMs = wallMs() - wall1;
    profile.composeCpuMs = threadCpuMs() - cpu1;
    {
        std::lock_guard<std::mutex> lock(gProfileMutex);
        gProfile = profile;
    }
    return out;
}

}  // namespace mar::timeline
