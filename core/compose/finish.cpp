#include "core/compose/finish.h"

#include <algorithm>
#include <cstring>

#include "core/math/rotation.h"
#include "core/rig/foot_contact.h"

namespace mar::compose {
namespace {

constexpr int kLockBlend = 4;    // lockFeet's blend-out frames
constexpr int kContactReach = 3; // a contact flag depends on the frames this far either side
constexpr int kCleanRun = kLockBlend + 1;

bool same(const Pose& a, const Pose& b) { return std::memcmp(&a, &b, sizeof(Pose)) == 0; }

// Motion::sanitize for one frame: normalised, sign-continuous with the (sanitized) previous one.
void sanitizeFrame(Pose& p, const Pose* prev) {
    for (int j = 0; j < kNumJoints; ++j) {
        quat q = normalizeSafe(p.rot[j]);
        if (prev) q = alignSign(q, prev->rot[j]);
        p.rot[j] = q;
    }
}

Motion slice(const std::vector<Pose>& frames, int s, int e) {
    Motion m;
    m.fps = 30.0f;
    m.frames.assign(frames.begin() + s, frames.begin() + e);
    return m;
}

// Recomputes the contact flags of `frames` wherever a changed frame reaches them; marks the
// flags that changed (or lie in the forced tail).
void updateContacts(const std::vector<Pose>& frames, const std::vector<uint8_t>& changed, int forceFrom,
                    std::vector<FootContact>& flags, std::vector<uint8_t>& flagChanged) {
    const int n = static_cast<int>(frames.size());
    flags.resize(n, FootContact{false, false});
    flagChanged.assign(n, 0);
    // reach[f]: a changed frame within kContactReach of f.
    std::vector<uint8_t> reach(n, 0);
    int lastChanged = -1000000;
    for (int f = 0; f < n; ++f) {
        if (changed[f]) lastChanged = f;
        if (f - lastChanged <= kContactReach) reach[f] = 1;
    }
    lastChanged = 1000000000;
    for (int f = n - 1; f >= 0; --f) {
        if (changed[f]) lastChanged = f;
        if (lastChanged - f <= kContactReach) reach[f] = 1;
    }
    for (int a = 0; a < n;) {
        if (!reach[a]) {
            ++a;
            continue;
        }
        int b = a;
        while (b < n && reach[b]) ++b;
        int s = std::max(0, a - kContactReach - 1), e = std::min(n, b + kContactReach + 1);
        auto c = rig::detectContacts(slice(frames, s, e));
        for (int f = a; f < b; ++f) {
            flagChanged[f] = f >= forceFrom || c[f - s] != flags[f];
            flags[f] = c[f - s];
        }
        a = b;
    }
}

float floorAt(const std::vector<float>* floor, int f) {
    return floor && f < static_cast<int>(floor->size()) ? (*floor)[f] : 0.0f;
}

// The ground clamp of frames [s, s + m.numFrames()) of the whole motion.
void clampSlice(Motion& m, const std::vector<float>* floor, int s) {
    if (!floor) {
        rig::clampToGround(m);
        return;
    }
    std::vector<float> part(m.frames.size());
    for (size_t i = 0; i < part.size(); ++i) part[i] = floorAt(floor, s + static_cast<int>(i));
    rig::clampToGround(m, part);
}

}  // namespace

Motion finishMotion(std::vector<Pose> frames, const std::vector<uint8_t>& near, const FinishOptions& opt,
                    const std::vector<float>* floor) {
    Motion m;
    m.fps = 30.0f;
    m.frames = std::move(frames);
    sanitize(m);
    if (opt.footLock) {
        m.contacts = rig::detectContacts(m);
        rig::lockFeet(m, kLockBlend, &near);
    }
    if (opt.groundClamp) clampSlice(m, floor, 0);
    m.contacts = rig::detectContacts(m);
    return m;
}

const Motion& IncrementalFinish::run(std::vector<Pose> frames, const std::vector<uint8_t>& near, const FinishOptions& opt,
                                     const std::vector<float>* floor) {
    const int n = static_cast<int>(frames.size());
    std::vector<float> fl(n);
    for (int f = 0; f < n; ++f) fl[f] = floorAt(floor, f);
    if (!valid_ || !(opt == opt_) || n == 0) {
        // Cold: the whole-motion stages, keeping what each produced.
        Motion m;
        m.fps = 30.0f;
        m.frames = frames;
        sanitize(m);
        sane_ = m.frames;
        if (opt.footLock) {
            m.contacts = rig::detectContacts(m);
            contacts_ = m.contacts;
            rig::lockFeet(m, kLockBlend, &near);
        }
        if (opt.groundClamp) clampSlice(m, &fl, 0);
        m.contacts = rig::detectContacts(m);
        out_ = std::move(m);
        in_ = std::move(frames);
        near_ = near;
        floor_ = fl;
        opt_ = opt;
        valid_ = true;
        recomputed_ = n;
        return out_;
    }
    // Frames past the shorter of the old and new lengths are recomputed by every stage (the
    // contacts there were found with one-sided speeds).
    const int old = static_cast<int>(in_.size());
    const int forceFrom = old == n ? n : std::max(0, std::min(old, n) - 2 * kContactReach - 2);
    in_.resize(n);
    near_.resize(n, 0);
    floor_.resize(n, 0.0f);
    sane_.resize(n);
    out_.frames.resize(n);
    if (opt.footLock) contacts_.resize(n, FootContact{false, false});

    // Sanitize: sequential, so a change runs on until the output meets the previous one.
    std::vector<uint8_t> dS(n, 0);
    for (int f = 0; f < n; ++f) {
        bool inChanged = f >= forceFrom || !same(frames[f], in_[f]);
        if (!inChanged && !(f > 0 && dS[f - 1])) continue;
        Pose p = frames[f];
        sanitizeFrame(p, f > 0 ? &sane_[f - 1] : nullptr);
        if (f >= forceFrom || !same(p, sane_[f])) {
            dS[f] = 1;
            sane_[f] = p;
        }
    }

    std::vector<uint8_t> dL(n, 0);
    recomputed_ = 0;
    if (opt.footLock) {
        std::vector<uint8_t> dC;
        updateContacts(sane_, dS, forceFrom, contacts_, dC);
        // Frames whose lock input changed; clean frames: unchanged, no contact on either foot.
        std::vector<uint8_t> dirty(n, 0), clean(n, 0);
        for (int f = 0; f < n; ++f) {
            dirty[f] = dS[f] || dC[f] || near[f] != near_[f] || fl[f] != floor_[f] || f >= forceFrom;
            clean[f] = !dirty[f] && !contacts_[f][0] && !contacts_[f][1];
        }
        // A slice may start or end at p when the kCleanRun frames before p are clean: no contact
        // interval or blend-out crosses p, so locking the slice alone is exact.
        std::vector<uint8_t> cut(n + 1, 0);
        int run = 0;
        for (int p = 0; p <= n; ++p) {
            cut[p] = p == 0 || p == n || run >= kCleanRun;
            if (p < n) run = clean[p] ? run + 1 : 0;
        }
        int lastCut = 0;
        for (int x = 0; x < n; ++x) {
            if (cut[x]) lastCut = x;
            if (!dirty[x]) continue;
            int s = lastCut, e = x + 1;
            while (!cut[e]) ++e;
            Motion m = slice(sane_, s, e);
            m.contacts.assign(contacts_.begin() + s, contacts_.begin() + e);
            std::vector<uint8_t> only(near.begin() + s, near.begin() + e);
            rig::lockFeet(m, kLockBlend, &only);
            if (opt.groundClamp) clampSlice(m, &fl, s);
            for (int f = s; f < e; ++f) {
                const Pose& p = m.frames[f - s];
                if (f >= forceFrom || !same(p, out_.frames[f])) {
                    dL[f] = 1;
                    out_.frames[f] = p;
                }
            }
            recomputed_ += e - s;
            x = e - 1;  // cut[e] holds: the next slice starts at e at the earliest
            lastCut = e;
        }
    } else {
        for (int f = 0; f < n; ++f) {
            if (!dS[f] && f < forceFrom && fl[f] == floor_[f]) continue;
            Pose p = sane_[f];
            if (opt.groundClamp) {
                Motion one = slice(sane_, f, f + 1);
                clampSlice(one, &fl, f);
                p = one.frames[0];
            }
            dL[f] = 1;
            out_.frames[f] = p;
            ++recomputed_;
        }
    }
    std::vector<uint8_t> dFinal;
    updateContacts(out_.frames, dL, forceFrom, out_.contacts, dFinal);
    in_ = std::move(frames);  // the same values as updating the changed frames in place
    near_ = near;
    floor_ = std::move(fl);
    return out_;
}

}  // namespace mar::compose
