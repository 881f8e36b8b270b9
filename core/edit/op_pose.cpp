// Pose operators: amplitude, height (IK on end effectors), posture offsets, suppressing parts,
// and the smoother / sharper filters.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/edit/op_internal.h"
#include "core/rig/anatomy.h"
#include "core/rig/blend.h"
#include "core/plan/catalog.h"
#include "core/rig/rig.h"

namespace mar::edit::detail {
namespace {

const Side kSides[2] = {Side::Left, Side::Right};

// Decreasing details shrink; anything else (none included) grows.
bool isUp(const EditOperator& op) {
    return !(detailIs(op, AmplitudeKind::Less) || detailIs(op, AmplitudeKind::Narrower) || detailIs(op, AmplitudeKind::Smaller) ||
             detailIs(op, HeightDir::Lower));
}

PartSet resolveParts(const EditOperator& op, const Env& env) {
    PartSet p = op.parts ? op.parts : env.active;
    return p ? p : kAllParts;
}

}  // namespace

OpResult opAmplitude(Work& w, const EditOperator& op, const Env& env) {
    PartSet parts = resolveParts(op, env);
    float k = directedFactor(op.magnitude, isUp(op));
    Range r = windowFrames(w.m, op.window);
    auto wt = windowWeights(w.n(), r);
    std::vector<int> js = jointsOf(parts);
    const int len = r.len();
    for (int j : js) {
        std::vector<quat> seq;
        for (int f = r.a; f <= r.b; ++f) {
            const Pose& p = w.m.frames[f];
            seq.push_back(j == Pelvis ? removeYaw(p.rot[0]) : p.rot[j]);
        }
        // Reference: the window's first pose, so the clip still starts (and, for actions that
        // return, ends) where it did and the movement grows or shrinks around it (jacks, walk,
        // squat). A joint that leaves that pose and works far from it (the raised arm of a wave)
        // scales only its fast movement, around its running mean, so the raise itself stays.
        float maxA = 0.0f, coreMin = INFINITY;
        for (int i = 0; i < len; ++i) {
            float ang = 2.0f * std::acos(std::min(1.0f, std::fabs(glm::dot(seq[i], seq[0]))));
            maxA = std::max(maxA, ang);
            if (i >= len / 5 && i <= len - 1 - len / 5) coreMin = std::min(coreMin, ang);
        }
        bool heldAway = maxA > deg2rad(20.0f) && coreMin > 0.5f * maxA;
        std::vector<quat> ref(len, seq[0]);
        if (heldAway) {
            const int h = 12;
            for (int i = 0; i < len; ++i) {
                std::vector<quat> win;
                for (int d = -h; d <= h; ++d) win.push_back(seq[std::clamp(i + d, 0, len - 1)]);
                ref[i] = meanRotation(win);
            }
        }
        const float y0 = w.m.frames[r.a].root.y;
        for (int i = 0; i < len; ++i) {
            int f = r.a + i;
            Pose& p = w.m.frames[f];
            float kk = 1.0f + (k - 1.0f) * wt[f];
            if (j == Pelvis) {
                float h = headingOf(p.rot[0]);
                p.rot[0] = normalizeSafe(yawRotation(h) * slerpExt(ref[i], seq[i], kk));
                p.root.y = y0 + (p.root.y - y0) * kk;
            } else p.rot[j] = slerpExt(ref[i], seq[i], kk);
        }
    }
    for (int f = r.a; f <= r.b; ++f)
        if (wt[f] > 0.0f) w.touched[f] |= parts;
    return fmt("movement x%.2f on ", k) + partSetToString(parts);
}

// World height of a named level on a pose (-9 for an unknown name).
float levelY(const JointPositions& j, const std::string& level) {
    if (level == "floor") return 0.1f;
    if (level == "knee") return 0.5f * (j[LeftKnee].y + j[RightKnee].y);
    if (level == "waist" || level == "hip" || level == "hips") return j[Pelvis].y + 0.05f;
    if (level == "chest") return j[Spine3].y + 0.05f;
    if (level == "shoulder") return 0.5f * (j[LeftShoulder].y + j[RightShoulder].y);
    if (level == "head" || level == "face") return j[Head].y + 0.05f;
    if (level == "overhead" || level == "above_head") return j[Head].y + 0.35f;
    return -9.0f;
}

OpResult opHeight(Work& w, const EditOperator& op, const Env& env) {
    const Skeleton& s = w.m.skeleton;
    const JointPositions J0 = jointPositions(s, w.m.frames.front());
    const int n = w.n();
    bool up = isUp(op);
    float delta = op.magnitude.meters && std::isfinite(*op.magnitude.meters) ? std::fabs(*op.magnitude.meters)
                                                                             : 0.25f * relAmount(op.magnitude);
    delta = std::min(delta, 0.6f) * (up ? 1.0f : -1.0f);
    // "to_shoulder", "to_head", ...: the peak is brought to that level instead.
    std::optional<std::string> toLevel;
    if (detailIs(op, HeightDir::ToLevel)) toLevel = op.target;
    if (toLevel && levelY(J0, *toLevel) < -1.0f) return OpResult::error("height: unknown level '" + *toLevel + "'");
    Range r = windowFrames(w.m, op.window);
    auto wt = windowWeights(n, r);
    PartSet parts = op.parts;
    auto flights = flightPhases(w.m);
    if (!parts) {
        if (!flights.empty()) parts = partBit(Part::Root);
        else if (env.active & kArms) parts = env.active & kArms;
        else if (env.active & kLegs) parts = env.active & kLegs;
        else return OpResult::error("height: nothing in the clip rises or falls to raise");
    }
    std::vector<JointPositions> J;
    for (const Pose& p : w.m.frames) J.push_back(jointPositions(s, p));
    std::string what;
    for (int si = 0; si < 2; ++si) {
        Side sd = kSides[si];
        PartSet arm = partBit(si == 0 ? Part::LeftArm : Part::RightArm);
        PartSet leg = partBit(si == 0 ? Part::LeftLeg : Part::RightLeg);
        if (parts & arm) {
            // Weight by how far the wrist is raised above its lowest height: the peak gets the
            // whole offset, a hanging arm none (a quiet arm is raised as a whole).
            int wr = rig::sideJoint(sd, LeftWrist);
            float lo = INFINITY, hi = -INFINITY;
            int peak = r.a;
            for (int f = r.a; f <= r.b; ++f) {
                lo = std::min(lo, J[f][wr].y);
                if (J[f][wr].y > hi) hi = J[f][wr].y, peak = f;
            }
            bool rising = hi - lo > 0.05f;
            if (toLevel) {
                delta = std::clamp(levelY(J[peak], *toLevel) - hi, -0.6f, 0.6f);
                if (std::fabs(delta) < 0.01f) continue;
            }
            for (int f = r.a; f <= r.b; ++f) {
                float a = rising ? rig::smooth(std::clamp((J[f][wr].y - lo) / (hi - lo), 0.0f, 1.0f)) : 1.0f;
                float dy = delta * a * wt[f];
                if (std::fabs(dy) < 1e-5f) continue;
                placeWrist(s, w.m.frames[f], sd, J[f][wr] + vec3(0, dy, 0));
                w.touched[f] |= arm;
            }
            what += std::string(what.empty() ? "" : ", ") + sideName(sd) + " wrist";
        }
        if (parts & leg) {
            // Swing only: the ankle's height above its lowest point, relative to its highest.
            int an = sd == Side::Left ? LeftAnkle : RightAnkle;
            float lo = INFINITY, hi = -INFINITY;
            int peak = r.a;
            for (int f = r.a; f <= r.b; ++f) {
                lo = std::min(lo, J[f][an].y);
                if (J[f][an].y > hi) hi = J[f][an].y, peak = f;
            }
            if (hi - lo < 0.03f) continue;
            if (toLevel) {
                delta = std::clamp(levelY(J[peak], *toLevel) - hi, -0.6f, 0.6f);
                if (std::fabs(delta) < 0.01f) continue;
            }
            for (int f = r.a; f <= r.b; ++f) {
                float a = rig::smooth(std::clamp((J[f][an].y - lo - 0.01f) / (hi - lo), 0.0f, 1.0f));
                float dy = delta * a * wt[f];
                if (std::fabs(dy) < 1e-5f) continue;
                placeAnkle(s, w.m.frames[f], sd, J[f][an] + vec3(0, dy, 0));
                w.touched[f] |= leg;
            }
            what += std::string(what.empty() ? "" : ", ") + sideName(sd) + " foot";
        }
    }
    if (parts & partBit(Part::Root)) {
        if (flights.empty()) {
            if (what.empty()) return OpResult::error("height: the clip has no jump to raise");
        } else {
            for (const FrameSpan& fl : flights)
                for (int f = std::max(fl.begin, r.a); f < std::min(fl.end, r.b + 1); ++f) {
                    float u = (f - fl.begin + 0.5f) / fl.length();
                    w.m.frames[f].root.y += delta * 4.0f * u * (1.0f - u) * wt[f];
                    w.touched[f] |= partBit(Part::Root);
                }
            what += std::string(what.empty() ? "" : ", ") + "jumps";
        }
    }
    if (what.empty()) return OpResult::error("height: the named parts do not move up or down");
    if (toLevel) return "raised to " + *toLevel + " level: " + what;
    return fmt("%+.0f cm on ", delta * 100.0f) + what;
}

OpResult opPosture(Work& w, const EditOperator& op, const Env&) {
    const Skeleton& s = w.m.skeleton;
    const int n = w.n();
    using P = PostureKind;
    const auto d = detailAs<PostureKind>(op);
    Range r = windowFrames(w.m, op.window);
    auto wt = windowWeights(n, r);
    float deg = op.magnitude.degrees && std::isfinite(*op.magnitude.degrees) ? std::fabs(*op.magnitude.degrees)
                                                                             : 15.0f * intensity(op.magnitude);
    deg = std::min(deg, 60.0f);
    static constexpr int kSpine[3] = {Spine1, Spine2, Spine3};
    static constexpr float kSpineW[3] = {0.42f, 0.33f, 0.25f};
    auto spineFlex = [&](float total) {
        for (int f = r.a; f <= r.b; ++f) {
            if (wt[f] <= 0.0f) continue;
            for (int i = 0; i < 3; ++i) {
                int j = kSpine[i];
                w.m.frames[f].rot[j] = normalizeSafe(w.m.frames[f].rot[j] * anat::rot(j, anat::Dof::Flexion, total * kSpineW[i] * wt[f]));
            }
            w.touched[f] |= partBit(Part::Spine);
        }
    };
    if (d == P::LeanForward || d == P::LeanBack || d == P::Bend) {
        if (d == P::Bend) {
            float maxFlex = 0;
            for (int f = r.a; f <= r.b; ++f) {
                float t = 0;
                for (int j : kSpine) t += anat::decompose(j, w.m.frames[f].rot[j]).flex;
                maxFlex = std::max(maxFlex, t);
            }
            if (maxFlex > 10.0f && !op.magnitude.degrees) {
                // Already bending: bend further, in proportion.
                float k = std::min(directedFactor(op.magnitude, true), 1.8f);
                for (int f = r.a; f <= r.b; ++f) {
                    if (wt[f] <= 0.0f) continue;
                    for (int j : kSpine) {
                        anat::Angles a = anat::decompose(j, w.m.frames[f].rot[j]);
                        float add = std::max(0.0f, a.flex) * (k - 1.0f) * wt[f];
                        w.m.frames[f].rot[j] = normalizeSafe(w.m.frames[f].rot[j] * anat::rot(j, anat::Dof::Flexion, add));
                    }
                    w.touched[f] |= partBit(Part::Spine);
                }
                return fmt("spine flexion x%.2f", k);
            }
        }
        float sgn = d == P::LeanBack ? -1.0f : 1.0f;
        if (sgn < 0) deg = std::min(deg, 20.0f);  // extension has less range
        spineFlex(sgn * deg);
        return fmt("spine %+.0f deg flexion", sgn * deg);
    }
    if (d == P::Straighten || d == P::BackStraight) {
        // "Keep the back straight" while bending over hinges at the hips instead: the flexion
        // taken out of the spine tilts the pelvis (70 %), the thighs keep their world
        // orientation, so the feet do not move. "Straighten" just removes it.
        const bool hinge = d == P::BackStraight;
        float moved = 0.0f;
        for (int f = r.a; f <= r.b; ++f) {
            if (wt[f] <= 0.0f) continue;
            Pose& p = w.m.frames[f];
            float removed = 0.0f;
            for (int j : kSpine) {
                anat::Angles a = anat::decompose(j, p.rot[j]);
                quat flat = anat::joint3(j, 0.0f, a.abd, a.rot);
                p.rot[j] = slerpShortest(p.rot[j], flat, wt[f]);
                removed += std::max(0.0f, a.flex) * wt[f];
            }
            w.touched[f] |= partBit(Part::Spine);
            if (hinge && removed > 0.5f) {
                auto j0 = jointPositions(s, p);
                quat delta = axisAngle(vec3(1, 0, 0), deg2rad(0.7f * removed));
                p.rot[0] = normalizeSafe(p.rot[0] * delta);
                for (int hip : {LeftHip, RightHip}) p.rot[hip] = normalizeSafe(glm::conjugate(delta) * p.rot[hip]);
                // The hip joints swing with the pelvis (back and up): lower the pelvis by what
                // the legs would have to grow, then put the ankles back where they were.
                for (int it = 0; it < 2; ++it) {
                    auto j1 = jointPositions(s, p);
                    float grow = 0.0f;
                    for (int hip : {LeftHip, RightHip})
                        grow = std::max(grow, glm::length(j1[hip] - j0[hip + 6]) - glm::length(j0[hip] - j0[hip + 6]));
                    p.root.y -= grow;
                }
                placeAnkle(s, p, Side::Left, j0[LeftAnkle]);
                placeAnkle(s, p, Side::Right, j0[RightAnkle]);
                w.touched[f] |= kLegsAndRoot;
                moved = std::max(moved, 0.7f * removed);
            }
        }
        return moved > 0.5f ? fmt("spine flexion removed; up to %.0f deg moved to the hips", moved) : std::string("spine flexion removed");
    }
    if (d == P::LeanLeft || d == P::LeanRight) {
        float sgn = d == P::LeanLeft ? 1.0f : -1.0f, lat = std::min(deg, 30.0f);
        for (int f = r.a; f <= r.b; ++f) {
            if (wt[f] <= 0.0f) continue;
            for (int i = 0; i < 3; ++i) {
                int j = kSpine[i];
                w.m.frames[f].rot[j] = normalizeSafe(w.m.frames[f].rot[j] * anat::rot(j, anat::Dof::LateralBend, sgn * lat * kSpineW[i] * wt[f]));
            }
            w.touched[f] |= partBit(Part::Spine);
        }
        return fmt("spine bent %.0f deg to the ", lat) + (sgn > 0 ? "left" : "right");
    }
    if (d == P::LookForward || d == P::LookLeft || d == P::LookRight) {
        float turn = d == P::LookForward ? 0.0f : (d == P::LookLeft ? 1.0f : -1.0f) * std::min(op.magnitude.degrees ? deg : 35.0f * intensity(op.magnitude), 70.0f);
        for (int f = r.a; f <= r.b; ++f) {
            if (wt[f] <= 0.0f) continue;
            Pose& p = w.m.frames[f];
            for (int j : {Neck, Head}) {
                quat target;
                if (d == P::LookForward) {
                    anat::Angles a = anat::decompose(j, p.rot[j]);
                    target = anat::joint3(j, 0.0f, a.abd, 0.0f);
                } else target = normalizeSafe(p.rot[j] * anat::rot(j, anat::Dof::Rotation, (j == Neck ? 0.55f : 0.45f) * turn));
                p.rot[j] = slerpShortest(p.rot[j], target, wt[f]);
            }
            w.touched[f] |= partBit(Part::Head);
        }
        return d == P::LookForward ? std::string("head straightened") : fmt("head turned %+.0f deg", turn);
    }
    if (d == P::LookDown || d == P::LookUp) {
        float sgn = d == P::LookDown ? 1.0f : -1.0f;
        float hd = std::min(op.magnitude.degrees ? deg : 20.0f * intensity(op.magnitude), 45.0f);
        for (int f = r.a; f <= r.b; ++f) {
            if (wt[f] <= 0.0f) continue;
            Pose& p = w.m.frames[f];
            p.rot[Neck] = normalizeSafe(p.rot[Neck] * anat::rot(Neck, anat::Dof::Flexion, 0.55f * sgn * hd * wt[f]));
            p.rot[Head] = normalizeSafe(p.rot[Head] * anat::rot(Head, anat::Dof::Flexion, 0.45f * sgn * hd * wt[f]));
            w.touched[f] |= partBit(Part::Head);
        }
        return fmt("head %+.0f deg flexion", sgn * hd);
    }
    if (d == P::ArmsShoulderHeight) {
        PartSet parts = op.parts & kArms ? op.parts & kArms : kArms;
        for (int f = r.a; f <= r.b; ++f) {
            if (wt[f] <= 0.0f) continue;
            for (int si = 0; si < 2; ++si) {
                Side sd = kSides[si];
                PartSet arm = partBit(si == 0 ? Part::LeftArm : Part::RightArm);
                if (!(parts & arm)) continue;
                Pose& p = w.m.frames[f];
                auto j = jointPositions(s, p);
                int sh = rig::sideJoint(sd, LeftShoulder), wr = sh + 4;
                // Keep the arm's horizontal direction (forward-out when it hangs straight down).
                vec3 hz = j[wr] - j[sh];
                hz.y = 0;
                mat4 chest = rig::chestFrame(s, p);
                vec3 fwdOut = vec3(chest * vec4(rig::sideSign(sd) * 0.5f, 0.0f, 0.85f, 0.0f));
                fwdOut.y = 0;
                vec3 dir = glm::length(hz) > 0.15f ? glm::normalize(hz) : glm::normalize(fwdOut);
                // A hand already out in front (a clap) keeps its horizontal place and only rises;
                // a hanging one swings out to a comfortable, near-straight reach.
                float reach = glm::length(s.offsets[sh + 2]) + glm::length(s.offsets[wr]);
                float h = glm::length(hz), far = 0.25f;
                float dist = h >= far ? h : glm::mix(0.8f * reach, far, h / far);
                vec3 target = j[sh] + dir * std::min(dist, 0.92f * reach);
                placeWrist(s, p, sd, glm::mix(j[wr], target, wt[f]));
                w.touched[f] |= arm;
            }
        }
        return "arms at shoulder height (" + partSetToString(parts) + ")";
    }
    if (d == P::KneesBent) {
        float drop = std::min(0.08f * intensity(op.magnitude), 0.25f);
        if (op.magnitude.meters) drop = std::min(std::fabs(*op.magnitude.meters), 0.3f);
        for (int f = r.a; f <= r.b; ++f) {
            if (wt[f] <= 0.0f) continue;
            Pose& p = w.m.frames[f];
            auto j = jointPositions(s, p);
            p.root.y -= drop * wt[f];
            placeAnkle(s, p, Side::Left, j[LeftAnkle]);
            placeAnkle(s, p, Side::Right, j[RightAnkle]);
            w.touched[f] |= kLegsAndRoot;
        }
        return fmt("knees bent (pelvis %.0f cm lower)", drop * 100.0f);
    }
    return OpResult::error("posture: unknown kind '" + detailName(op) + "'");
}

OpResult opSuppress(Work& w, const EditOperator& op, const Env&) {
    const int n = w.n();
    Range r = windowFrames(w.m, op.window);
    auto wt = windowWeights(n, r);
    PartSet parts = op.parts;
    if (op.action && !op.action->action.empty() && !parts) {
        const std::string& id = op.action->action;
        auto fl = flightPhases(w.m);
        bool jumpy = id == "jump" || id == "hop" || id == "jumping_jacks" || id == "skip";
        if (jumpy) {
            if (fl.empty()) return OpResult::error("don't " + id + ": the clip has no jump");
            // Each jump (the pelvis away from its stance height around a flight) becomes the
            // surrounding stance; the distance it travelled is taken out of what follows.
            Motion src = w.m;
            std::vector<Range> segs;
            for (const FrameSpan& f : fl) {
                int a = f.begin, b = f.end - 1;
                int lo = a;
                for (int k = std::max(0, a - 30); k <= a; ++k)
                    if (src.frames[k].root.y < src.frames[lo].root.y) lo = k;
                a = lo;
                while (a > 0 && src.frames[a].root.y < src.frames[0].root.y - 0.01f) --a;
                int lo2 = b;
                for (int k = b; k < std::min(n, b + 30); ++k)
                    if (src.frames[k].root.y < src.frames[lo2].root.y) lo2 = k;
                b = lo2;
                while (b < n - 1 && src.frames[b].root.y < src.frames.back().root.y - 0.01f) ++b;
                if (!segs.empty() && a <= segs.back().b) segs.back().b = std::max(segs.back().b, b);
                else segs.push_back({a, b});
            }
            vec3 shift(0.0f);
            int si = 0;
            for (int f = 0; f < n; ++f) {
                Pose before = w.m.frames[f];
                while (si < static_cast<int>(segs.size()) && f > segs[si].b) {
                    vec3 d = src.frames[segs[si].b].root - src.frames[segs[si].a].root;
                    shift += vec3(d.x, 0.0f, d.z);
                    ++si;
                }
                if (si < static_cast<int>(segs.size()) && f >= segs[si].a) {
                    const Range& g = segs[si];
                    Pose pa = src.frames[g.a], pb = src.frames[g.b];
                    vec3 d = pb.root - pa.root;
                    pb.root -= vec3(d.x, 0.0f, d.z);
                    float u = rig::minJerk(static_cast<float>(f - g.a) / std::max(1, g.b - g.a));
                    w.m.frames[f] = lerpPose(pa, pb, u);
                    w.m.frames[f].root -= shift;
                    w.touched[f] = kAllParts;
                } else if (glm::length(shift) > 0.0f) {
                    w.m.frames[f].root -= shift;
                    touchDiff(w, f, before, partBit(Part::Root));
                }
            }
            return "removed " + std::to_string(fl.size()) + " jump(s)";
        }
        const ActionInfo* info = actionCatalog().find(id);
        if (!info) return OpResult::error("suppress: unknown action '" + id + "'");
        parts = actionCatalog().partsFor(*info, op.action->params.side);
        if (info->sideParts && !op.action->params.side) parts |= kArms;
        // The action is left out from where it begins to the end of the clip ("don't stand
        // up" stays seated).
        if (op.window.kind == TimeWindow::Kind::Whole) {
            int on = actionOnset(w.m, id);
            if (on < 0) return OpResult::error("don't " + id + ": found no '" + id + "' in the clip");
            r = {on, n - 1};
            wt = windowWeights(n, r);
        }
    }
    if (!parts) return OpResult::error("suppress: no body part or action named");
    if (parts & kLegs) parts |= partBit(Part::Root) | kLegs;
    const Pose hold = w.m.frames[r.a];
    for (int f = r.a; f <= r.b; ++f) {
        if (wt[f] <= 0.0f) continue;
        Pose before = w.m.frames[f];
        rig::blendInto(w.m.frames[f], hold, rig::JointWeights::of(parts, wt[f]));
        touchDiff(w, f, before, parts);
    }
    return "held still: " + partSetToString(parts);
}

OpResult opFilter(Work& w, const EditOperator& op, const Env& env) {
    const int n = w.n();
    bool sharper = detailIs(op, StyleKind::Sharper);
    float k = intensity(op.magnitude);
    PartSet parts = op.parts ? op.parts : (env.active ? env.active : kAllParts);
    Range r = windowFrames(w.m, op.window);
    auto wt = windowWeights(n, r);
    const float sigma = 1.5f * (sharper ? 1.0f : k);
    const int h = std::max(1, static_cast<int>(std::ceil(2.5f * sigma)));
    std::vector<float> g(2 * h + 1);
    for (int i = -h; i <= h; ++i) g[i + h] = std::exp(-0.5f * i * i / (sigma * sigma));
    Motion src = w.m;
    std::vector<int> js = jointsOf(parts);
    for (int f = r.a; f <= r.b; ++f) {
        if (wt[f] <= 0.0f) continue;
        Pose& p = w.m.frames[f];
        for (int j : js) {
            quat c = src.frames[f].rot[j];
            quat s(0, 0, 0, 0);
            vec3 root(0.0f);
            float tw = 0;
            for (int i = -h; i <= h; ++i) {
                const Pose& q = src.frames[std::clamp(f + i, 0, n - 1)];
                quat a = alignSign(q.rot[j], c);
                s = quat(s.w + g[i + h] * a.w, s.x + g[i + h] * a.x, s.y + g[i + h] * a.y, s.z + g[i + h] * a.z);
                root += g[i + h] * q.root;
                tw += g[i + h];
            }
            quat lp = normalizeSafe(s);
            // Smoother: towards the low-pass; sharper: away from it (high frequencies boosted).
            float t = sharper ? -0.6f * k * wt[f] : wt[f];
            p.rot[j] = slerpExt(c, lp, t);
            if (j == Pelvis) {
                vec3 lr = root / tw;
                p.root = src.frames[f].root + t * (lr - src.frames[f].root);
            }
        }
        w.touched[f] |= parts;
    }
    return std::string(sharper ? "sharper" : "smoother") + " (" + partSetToString(parts) + ")";
}

}  // namespace mar::edit::detail
