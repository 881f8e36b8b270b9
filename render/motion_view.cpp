#include "render/motion_view.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace mar::render {

BodyDraw bodyAt(const BodyMesh& mesh, int meshHandle, const Motion& m, int f) {
    BodyDraw b;
    b.mesh = meshHandle;
    Pose p = m.frames.empty() ? Pose::rest(mesh.skeleton) : m.frames[std::clamp(f, 0, m.numFrames() - 1)];
    // The mesh has its own rest skeleton (mannequin or a user's SMPL body): pose it with the
    // motion's rotations, and the motion's root path shifted by the difference in pelvis height.
    p.root += mesh.skeleton.offsets[0] - m.skeleton.offsets[0];
    b.skin = skinningMatrices(mesh.skeleton, p);
    b.joints = jointPositions(mesh.skeleton, p);
    b.partColor = defaultPartColors();
    return b;
}

OrbitCamera cameraFor(const Motion& m, int f, float aspect, const ViewOptions& v) {
    OrbitCamera cam;
    cam.yaw = v.yaw;
    cam.pitch = v.pitch;
    vec3 lo(0.0f, 0.0f, 0.0f), hi(0.0f, 1.8f, 0.0f);
    if (!m.frames.empty()) {
        auto j = jointPositions(m.skeleton, m.frames[std::clamp(f, 0, m.numFrames() - 1)]);
        lo = hi = j[0];
        for (const vec3& p : j) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        lo -= vec3(0.12f, 0.0f, 0.12f);
        hi += vec3(0.12f, 0.24f, 0.12f);   // the crown is ~0.2 m above the head joint
        lo.y = std::min(lo.y, 0.0f) - 0.05f;
        // Keep a standing-height frame so crouches do not zoom in.
        hi.y = std::max(hi.y, lo.y + 1.85f);
    }
    cam.frame(lo, hi, aspect);
    return cam;
}

Scene sceneAt(const BodyMesh& mesh, int meshHandle, const Motion& m, int f, float aspect, const ViewOptions& v) {
    Scene s;
    s.camera = cameraFor(m, f, aspect, v);
    s.bodies.push_back(bodyAt(mesh, meshHandle, m, f));
    s.skeleton = v.skeleton;
    s.grid = v.grid;
    s.shadow = v.shadow;
    return s;
}

Result<std::vector<int>> parseFrameRange(const std::string& spec, int n) {
    using R = Result<std::vector<int>>;
    if (n <= 0) return R::error("motion has no frames");
    std::vector<std::string> parts;
    size_t start = 0;
    for (;;) {
        size_t c = spec.find(':', start);
        parts.push_back(spec.substr(start, c == std::string::npos ? std::string::npos : c - start));
        if (c == std::string::npos) break;
        start = c + 1;
    }
    if (parts.size() > 3) return R::error("frame range '" + spec + "' must look like a:b:step");
    auto num = [&](const std::string& s, long def, long& out) -> bool {
        if (s.empty()) { out = def; return true; }
        char* end = nullptr;
        long v = std::strtol(s.c_str(), &end, 10);
        if (!end || *end != '\0' || std::labs(v) > 100000000L) return false;
        out = v;
        return true;
    };
    long a = 0, b = n - 1, step = 1;
    if (!num(parts[0], 0, a) || (parts.size() > 1 && !num(parts[1], n - 1, b)) || (parts.size() > 2 && !num(parts[2], 1, step)))
        return R::error("frame range '" + spec + "' has a part that is not an integer");
    if (parts.size() == 1) b = a;
    if (a < 0) a += n;
    if (b < 0) b += n;
    if (step <= 0) return R::error("frame range step must be positive");
    if (a < 0 || a >= n || b < 0 || b >= n)
        return R::error("frame range '" + spec + "' is outside the motion's frames 0.." + std::to_string(n - 1));
    if (b < a) return R::error("frame range '" + spec + "' ends before it starts");
    std::vector<int> out;
    for (long i = a; i <= b; i += step) out.push_back(static_cast<int>(i));
    if (out.size() > 400) return R::error("frame range selects " + std::to_string(out.size()) + " frames; at most 400 fit a sheet");
    return out;
}

Image contactSheet(OffscreenRenderer& r, const BodyMesh& mesh, int meshHandle, const Motion& m,
                   const std::vector<int>& frames, int cols, const ViewOptions& v, const Motion* overlay) {
    // Each tile is drawn into its place in the sheet (as tile() lays them out), so the tile
    // images are never all held at once; only the scenes are.
    if (frames.empty() || cols <= 0) return {};
    const int n = static_cast<int>(frames.size()), tw = r.width(), th = r.height();
    const int rows = (n + cols - 1) / cols;
    Image sheet(std::min(cols, n) * tw, rows * th);
    // Only the empty places of the last row get the background: every tile overwrites its own.
    for (int i = n; i < rows * std::min(cols, n); ++i)
        for (int y = (i / cols) * th; y < (i / cols + 1) * th; ++y) {
            uint8_t* p = sheet.pixel((i % cols) * tw, y);
            for (int x = 0; x < tw; ++x, p += 4) p[0] = p[1] = p[2] = 40, p[3] = 255;
        }
    float aspect = static_cast<float>(r.width()) / static_cast<float>(std::max(1, r.height()));
    std::vector<Scene> scenes;
    std::vector<std::pair<int, int>> origins;
    for (int i = 0; i < n; ++i) {
        const int f = frames[i];
        Scene s = sceneAt(mesh, meshHandle, m, f, aspect, v);
        if (overlay && !overlay->frames.empty()) {
            s.bodies[0].color = vec3(0.15f, 0.35f, 0.9f);
            BodyDraw src = bodyAt(mesh, meshHandle, *overlay, std::min(f, overlay->numFrames() - 1));
            src.color = vec3(0.9f, 0.15f, 0.12f);
            src.alpha = 0.45f;
            src.castShadow = false;
            s.bodies.push_back(src);
        }
        scenes.push_back(std::move(s));
        origins.emplace_back((i % cols) * tw, (i / cols) * th);
    }
    r.renderTiles(scenes, sheet, origins);
    return sheet;
}

}  // namespace mar::render
