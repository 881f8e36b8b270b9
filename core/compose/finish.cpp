#include "core/compose/finish.h"

#include <algorithm>
#include <cstring>

#include "core/math/rotation.h"
#include "core/compose/workers.h"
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


// With FinishOptions::twoThreads, below this many frames the cold stages still run on one thread.
constexpr int kMinParallelFrames = 240;

// Motion::sanitize, with the normalising (per frame) in two halves on two threads and the sign
// pass (sequential) after it: the same operations on the same values.
// Each of these returns the CPU (ms) its second thread used.
double sanitizeInHalves(std::vector<Pose>& frames) {
    const int n = static_cast<int>(frames.size()), h = n / 2;
    const double other = runParallel(2, [&](int i) {
        for (int f = i ? h : 0; f < (i ? n : h); ++f)
            for (quat& q : frames[f].rot) q = normalizeSafe(q);
    });
    for (int f = 1; f < n; ++f)
        for (int j = 0; j < kNumJoints; ++j) frames[f].rot[j] = alignSign(frames[f].rot[j], frames[f - 1].rot[j]);
    return other;
}

// rig::detectContacts of the whole motion in two halves on two threads: each half's flags come
// from its frames and kContactReach + 1 more on the inner side, as updateContacts slices them.
std::vector<FootContact> contactsInHalves(const std::vector<Pose>& frames, double& cpu) {
    const int n = static_cast<int>(frames.size()), h = n / 2;
    std::vector<FootContact> c(n, FootContact{false, false});
    cpu += runParallel(2, [&](int i) {
        const int a = i ? h : 0, b = i ? n : h;
        const int s = std::max(0, a - kContactReach - 1), e = std::min(n, b + kContactReach + 1);
        auto part = rig::detectContacts(slice(frames, s, e));
        std::copy(part.begin() + (a - s), part.begin() + (b - s), c.begin() + a);
    });
    return c;
}

// A frame p where lockFeet may cut the motion in two: on each foot no contact interval crosses
// p (no contact at p - 1) and no blend-out from before p reaches it (a contact starts at p, or
// none in the kLockBlend frames before it). The one nearest the middle; 0 when there is none.
int lockCut(const std::vector<FootContact>& c) {
    const int n = static_cast<int>(c.size());
    auto ok = [&](int p) {
        for (int side = 0; side < 2; ++side) {
            if (c[p - 1][side]) return false;
            if (c[p][side]) continue;
            for (int k = std::max(0, p - kLockBlend); k < p; ++k)
                if (c[k][side]) return false;
        }
        return true;
    };
    for (int d = 0; d < n / 2; ++d) {
        if (n / 2 - d >= 1 && ok(n / 2 - d)) return n / 2 - d;
        if (n / 2 + d < n && ok(n / 2 + d)) return n / 2 + d;
    }
    return 0;
}

// lockFeet (only `near` frames) and the ground clamp of the whole motion; in two pieces on two
// threads when lockCut finds a frame to cut at (locking each piece alone is then exact).
double lockAndClamp(Motion& m, const std::vector<uint8_t>& near, const FinishOptions& opt, const std::vector<float>& fl) {
    const int n = m.numFrames();
    const int p = opt.footLock ? lockCut(m.contacts) : n / 2;
    if (p <= 0) {
        rig::lockFeet(m, kLockBlend, &near);
        if (opt.groundClamp) clampSlice(m, &fl, 0);
        return 0.0;
    }
    return runParallel(2, [&](int i) {
        const int s = i ? p : 0, e = i ? n : p;
        Motion piece = slice(m.frames, s, e);
        if (opt.footLock) {
            piece.contacts.assign(m.contacts.begin() + s, m.contacts.begin() + e);
            std::vector<uint8_t> only(near.begin() + s, near.begin() + e);
            rig::lockFeet(piece, kLockBlend, &only);
        }
        if (opt.groundClamp) clampSlice(piece, &fl, s);
        std::copy(piece.frames.begin(), piece.frames.end(), m.frames.begin() + s);
    });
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
    helperCpuMs_ = 0;
    std::vector<float> fl(n);
    for (int f = 0; f < n; ++f) fl[f] = floorAt(floor, f);
    if (!valid_ || !(opt == opt_) || n == 0) {
        // Cold: the whole-motion stages, keeping what each produced.
        // Long motions take two threads where the split is exact.
        Motion m;
        m.fps = 30.0f;
        m.frames = frames;
        if (n < kMinParallelFrames || !opt.twoThreads) {
            sanitize(m);
            sane_ = m.frames;
            if (opt.footLock) {
                m.contacts = rig::detectContacts(m);
                contacts_ = m.contacts;
                rig::lockFeet(m, kLockBlend, &near);
            }
            if (opt.groundClamp) clampSlice(m, &fl, 0);
            m.contacts = rig::detectContacts(m);
        } else {
            helperCpuMs_ += sanitizeInHalves(m.frames);
            sane_ = m.frames;
            if (opt.footLock) {
                m.contacts = contactsInHalves(m.frames, helperCpuMs_);
                contacts_ = m.contacts;
            }
            if (opt.footLock || opt.groundClamp) helperCpuMs_ += lockAndClamp(m, near, opt, fl);
            m.contacts = contactsInHalves(m.frames, helperCpuMs_);
        }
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
