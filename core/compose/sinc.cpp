#include "core/compose/sinc.h"

#include <algorithm>

namespace mar::compose {
namespace {

void takeParts(Pose& dst, const Pose& src, PartSet parts) {
    for (int i = 0; i < kNumParts; ++i) {
        if (!(parts & (1u << i))) continue;
        Part part = static_cast<Part>(i);
        for (int j : partJoints(part)) dst.rot[j] = src.rot[j];
        if (part == Part::Root) dst.root = src.root;
    }
}

std::string labelOf(const std::vector<std::string>* labels, size_t i) {
    if (labels && i < labels->size()) return (*labels)[i];
    return "action " + std::to_string(i + 1);
}

}  // namespace

std::array<int, kNumParts> assignParts(const std::vector<PartSet>& parts, std::vector<Conflict>* conflicts,
                                       const std::vector<std::string>* labels) {
    std::array<int, kNumParts> owner;
    owner.fill(-1);
    if (parts.empty()) return owner;
    // Base: the input involving legs or root (the first such with most parts), else the most parts.
    size_t base = 0;
    bool baseHasLegs = false;
    for (size_t i = 0; i < parts.size(); ++i) {
        bool legs = (parts[i] & kLegsAndRoot) != 0;
        if ((legs && !baseHasLegs) || (legs == baseHasLegs && partCount(parts[i]) > partCount(parts[base]))) {
            base = i;
            baseHasLegs = legs;
        }
    }
    owner.fill(static_cast<int>(base));
    // Others in decreasing part count (stable by input order): later (smaller) ones overwrite.
    std::vector<size_t> others;
    for (size_t i = 0; i < parts.size(); ++i)
        if (i != base) others.push_back(i);
    std::stable_sort(others.begin(), others.end(), [&](size_t a, size_t b) { return partCount(parts[a]) > partCount(parts[b]); });
    for (size_t i : others) {
        PartSet want = parts[i];
        // A non-base input that involves the legs/root while the base does too: SINC gives the
        // legs and translation to one motion only; the one with fewer parts wins them whole.
        if (want & kLegsAndRoot) want |= kLegsAndRoot;
        for (int p = 0; p < kNumParts; ++p) {
            if (!(want & (1u << p))) continue;
            owner[p] = static_cast<int>(i);  // later inputs have no more parts: they win
        }
    }
    // Conflicts: any input that asked for a part it does not own.
    if (conflicts) {
        for (size_t i = 0; i < parts.size(); ++i) {
            PartSet lost = 0;
            for (int p = 0; p < kNumParts; ++p)
                if ((parts[i] & (1u << p)) && owner[p] != static_cast<int>(i)) lost |= 1u << p;
            if (!lost) continue;
            // Report against the owner of the first lost part.
            int first = 0;
            while (first < kNumParts && !(lost & (1u << first))) ++first;
            conflicts->push_back({labelOf(labels, owner[first]), labelOf(labels, i), lost});
        }
    }
    return owner;
}

StitchResult stitchAll(const std::vector<PartMotion>& in) {
    StitchResult r;
    if (in.empty()) return r;
    std::vector<PartSet> parts;
    std::vector<std::string> labels;
    int n = INT32_MAX;
    for (const auto& pm : in) {
        parts.push_back(pm.parts);
        labels.push_back(pm.label);
        n = std::min(n, pm.motion ? pm.motion->numFrames() : 0);
    }
    auto owner = assignParts(parts, &r.conflicts, &labels);
    r.owned.assign(in.size(), 0);
    for (int p = 0; p < kNumParts; ++p) r.owned[owner[p]] |= 1u << p;
    const Motion& baseM = *in[owner[static_cast<int>(Part::Root)]].motion;
    r.motion.fps = baseM.fps;
    r.motion.skeleton = baseM.skeleton;
    r.motion.frames.resize(std::max(n, 0));
    for (int f = 0; f < n; ++f) {
        Pose p = baseM.frames[f];
        for (size_t i = 0; i < in.size(); ++i) takeParts(p, in[i].motion->frames[f], r.owned[i]);
        r.motion.frames[f] = p;
    }
    // Contacts follow whoever owns the legs.
    const Motion& legs = *in[owner[static_cast<int>(Part::LeftLeg)]].motion;
    if (legs.hasContacts()) r.motion.contacts.assign(legs.contacts.begin(), legs.contacts.begin() + std::max(n, 0));
    sanitize(r.motion);
    return r;
}

StitchResult stitchPair(const PartMotion& a, const PartMotion& b) {
    // Order so that B has no more parts than A, then apply the pairwise rules.
    const PartMotion& A = partCount(a.parts) >= partCount(b.parts) ? a : b;
    const PartMotion& B = &A == &a ? b : a;
    StitchResult r;
    int n = std::min(A.motion->numFrames(), B.motion->numFrames());
    bool bLegs = (B.parts & kLegsAndRoot) != 0;
    PartSet fromB = B.parts | (bLegs ? kLegsAndRoot : 0);
    PartSet fromA = kAllParts & ~fromB;
    r.motion.fps = A.motion->fps;
    r.motion.skeleton = A.motion->skeleton;
    r.motion.frames.resize(n);
    for (int f = 0; f < n; ++f) {
        Pose p = A.motion->frames[f];
        takeParts(p, B.motion->frames[f], fromB);
        r.motion.frames[f] = p;
    }
    bool aIsFirst = &A == &a;
    r.owned = aIsFirst ? std::vector<PartSet>{fromA, fromB} : std::vector<PartSet>{fromB, fromA};
    PartSet lostA = A.parts & fromB;
    if (lostA) r.conflicts.push_back({B.label, A.label, lostA});
    sanitize(r.motion);
    return r;
}

}  // namespace mar::compose
