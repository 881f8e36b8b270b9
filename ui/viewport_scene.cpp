#include "ui/viewport_scene.h"

#include <algorithm>
#include <cmath>

#include "core/motion/kinematics.h"
#include "render/motion_view.h"

namespace mar::ui {
namespace {

vec3 laneLinear(uint32_t rgba) {
    auto ch = [&](int shift) { return std::pow(((rgba >> shift) & 255) / 255.0f, 2.2f); };
    return vec3(ch(24), ch(16), ch(8));
}

// A thick line on the ground: several parallel 1-pixel lines (GL core profiles have no wide
// lines), so the root path reads against the light floor.
void groundRibbon(std::vector<render::LineVertex>& out, vec3 a, vec3 b, vec4 col, float halfWidth) {
    vec3 d = b - a;
    d.y = 0;
    float len = glm::length(d);
    vec3 side = len > 1e-6f ? vec3(-d.z, 0, d.x) / len : vec3(1, 0, 0);
    for (int k = -2; k <= 2; ++k) {
        vec3 o = side * (halfWidth * static_cast<float>(k) / 2.0f);
        out.push_back({a + o, col});
        out.push_back({b + o, col});
    }
}

const Motion* composedMotion(const EditorState& st) {
    const timeline::Composition* comp = st.composition();
    return comp && comp->motion.numFrames() > 0 ? &comp->motion : nullptr;
}

}  // namespace

int viewportFrame(const EditorState& st, int frameOverride) {
    const Motion* m = composedMotion(st);
    if (!m) return -1;
    return frameOverride >= 0 ? std::min(frameOverride, m->numFrames() - 1) : st.frame();
}

void updateViewportCamera(EditorState& st, float aspect, int frameOverride) {
    const Motion* m = composedMotion(st);
    if (!m) return;
    const int f = viewportFrame(st, frameOverride);
    if (st.frameRequest) {
        st.camera = render::cameraFor(*m, f, aspect, render::ViewOptions{});
        st.frameRequest = false;
    }
    if (st.view.follow) {
        const vec3 r = m->frames[static_cast<size_t>(f)].root;
        st.camera.target.x = r.x;
        st.camera.target.z = r.z;
    }
}

void JointPathCache::update(const EditorState& st) {
    const timeline::Composition* comp = st.composition();
    const Motion* m = composedMotion(st);
    if (!m || !(st.view.trajectories || st.view.contacts)) return;
    if (of_ != comp || revision_ != st.compositionRevision() || positions_.size() != static_cast<size_t>(m->numFrames())) {
        positions_ = motionJointPositions(*m);
        of_ = comp;
        revision_ = st.compositionRevision();
    }
}

render::Scene buildScene(const EditorState& st, const SceneInputs& in, int frameOverride) {
    render::Scene scene;
    const timeline::Composition* comp = st.composition();
    if (comp && comp->motion.numFrames() > 0 && in.mesh && in.meshHandle >= 0) {
        const Motion& m = comp->motion;
        const BodyMesh& mesh = *in.mesh;
        const int f = viewportFrame(st, frameOverride);
        render::BodyDraw body = render::bodyAt(mesh, in.meshHandle, m, f);
        // Source vs edit (MotionFix style): the parent version in translucent red, the current
        // one in blue, while the selected clip is on screen.
        const Motion* src = st.compareMotion();
        const timeline::Clip* cc = st.doc.clip(st.compareClip);
        const bool compare = src && cc && f >= static_cast<int>(std::lround(cc->start * m.fps)) - 1 &&
                             f <= static_cast<int>(std::lround(cc->end() * m.fps)) + 1;
        if (compare) {
            body.color = vec3(0.2f, 0.4f, 0.9f);
        } else if (st.view.partColors && f < static_cast<int>(comp->owner.size())) {
            body.partColors = true;
            for (int p = 0; p < kNumParts; ++p) {
                ClipId owner = comp->owner[static_cast<size_t>(f)][static_cast<size_t>(p)];
                const timeline::Clip* c = st.doc.clip(owner);
                const timeline::Lane* l = c ? st.doc.lane(c->lane) : nullptr;
                body.partColor[static_cast<size_t>(p)] = l ? laneLinear(l->color) * 0.85f + vec3(0.08f) : vec3(0.45f, 0.42f, 0.40f);
            }
        }
        const bool preview = in.character && in.character->active();
        if (preview)
            in.character->appendLines(f, scene.lines);
        else
            scene.bodies.push_back(body);
        if (compare) {
            // The parent overlaps the body: its pelvis is moved over the ground to where the
            // body's is at this frame, so the two differ only in pose (an edit that walks
            // faster would otherwise put the parent metres behind, beside the body).
            const int ff = std::clamp(f, 0, m.numFrames() - 1);
            const int sf = std::clamp(f, 0, src->numFrames() - 1);
            Motion shifted;
            shifted.fps = src->fps;
            shifted.skeleton = src->skeleton;
            shifted.frames.push_back(src->frames[static_cast<size_t>(sf)]);
            vec3 off = m.frames[static_cast<size_t>(ff)].root - src->frames[static_cast<size_t>(sf)].root;
            off.y = 0;
            shifted.frames[0].root += off;
            render::BodyDraw sb = render::bodyAt(mesh, in.meshHandle, shifted, 0);
            sb.alpha = 0.35f;
            sb.color = vec3(0.9f, 0.2f, 0.2f);
            sb.castShadow = false;
            scene.bodies.push_back(sb);
        }
        if (st.view.ghosts) {
            for (int d : {-20, -10, 10, 20}) {
                int g = f + d;
                if (g < 0 || g >= m.numFrames()) continue;
                render::BodyDraw gb = render::bodyAt(mesh, in.meshHandle, m, g);
                gb.alpha = 0.22f;
                gb.castShadow = false;
                gb.color = d < 0 ? vec3(0.35f, 0.55f, 0.95f) : vec3(0.95f, 0.55f, 0.35f);
                scene.bodies.push_back(gb);
            }
        }
        const std::vector<JointPositions> none;
        const auto& P = in.positions ? *in.positions : none;
        if (st.view.trajectories && P.size() == static_cast<size_t>(m.numFrames())) {
            auto path = [&](int joint, vec4 col) {
                for (size_t i = 2; i < P.size(); i += 2) {
                    scene.lines.push_back({P[i - 2][static_cast<size_t>(joint)], col});
                    scene.lines.push_back({P[i][static_cast<size_t>(joint)], col});
                }
            };
            // Root: its ground projection as a dark orange ribbon, with a tick every second.
            const vec4 rootCol(0.95f, 0.45f, 0.05f, 1.0f);
            for (size_t i = 2; i < P.size(); i += 2) {
                vec3 a = P[i - 2][0], b = P[i][0];
                a.y = b.y = 0.01f;
                groundRibbon(scene.lines, a, b, rootCol, 0.025f);
            }
            for (size_t i = 0; i < P.size(); i += static_cast<size_t>(std::max(1, static_cast<int>(std::lround(m.fps))))) {
                vec3 c = P[i][0];
                c.y = 0.01f;
                scene.lines.push_back({c, rootCol});
                scene.lines.push_back({c + vec3(0, 0.12f, 0), rootCol});
            }
            path(20, vec4(0.3f, 0.9f, 1.0f, 0.8f));
            path(21, vec4(1.0f, 0.4f, 0.8f, 0.8f));
        }
        if (st.view.contacts && m.hasContacts() && P.size() == static_cast<size_t>(m.numFrames())) {
            for (int foot = 0; foot < 2; ++foot) {
                const size_t j = foot == 0 ? 10 : 11;
                for (int i = 0; i < m.numFrames(); ++i) {
                    bool on = m.contacts[static_cast<size_t>(i)][static_cast<size_t>(foot)];
                    bool prev = i > 0 && m.contacts[static_cast<size_t>(i - 1)][static_cast<size_t>(foot)];
                    bool now = i == f && on;
                    if (!(on && !prev) && !now) continue;
                    vec3 c = P[static_cast<size_t>(i)][j];
                    c.y = 0.01f;
                    float r = now ? 0.09f : 0.05f;
                    vec4 col = now ? vec4(0.2f, 1.0f, 0.3f, 1.0f) : vec4(0.1f, 0.75f, 0.2f, 1.0f);
                    groundRibbon(scene.lines, c - vec3(r, 0, 0), c + vec3(r, 0, 0), col, 0.02f);
                    groundRibbon(scene.lines, c - vec3(0, 0, r), c + vec3(0, 0, r), col, 0.02f);
                }
            }
        }
    }
    scene.camera = st.camera;
    scene.grid = st.view.grid;
    scene.skeleton = st.view.skeleton;
    return scene;
}

}  // namespace mar::ui
