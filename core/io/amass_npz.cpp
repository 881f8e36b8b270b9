#include "core/io/amass_npz.h"

#include <cmath>

#include "core/format/npz.h"

namespace mar {
namespace {

constexpr int kSmplhJoints = 52;
constexpr double kMaxSeconds = 3600.0;

// R = Rx(-90°): Z-up (AMASS) -> Y-up (ours), (x,y,z) -> (x,z,-y).
const quat kZupToYup = axisAngle(vec3(1, 0, 0), -kPi / 2);
vec3 zupToYup(const vec3& v) { return {v.x, v.z, -v.y}; }
vec3 yupToZup(const vec3& v) { return {v.x, -v.z, v.y}; }

}  // namespace

Status writeAmassNpz(const Motion& m, const std::filesystem::path& path, const vec3& j0) {
    if (Status s = m.validate(); !s) return Status::error(s.code(), "cannot export AMASS npz: " + s.message());
    const size_t nf = m.frames.size();
    std::vector<double> poses(nf * kSmplhJoints * 3, 0.0), trans(nf * 3);
    const quat toZup = glm::inverse(kZupToYup);
    for (size_t f = 0; f < nf; ++f) {
        const Pose& p = m.frames[f];
        for (int j = 0; j < 22; ++j) {
            quat q = j == 0 ? toZup * normalizeSafe(p.rot[0]) : normalizeSafe(p.rot[j]);
            vec3 rv = toRotationVector(q);
            for (int c = 0; c < 3; ++c) poses[(f * kSmplhJoints + j) * 3 + c] = rv[c];
        }
        vec3 t = yupToZup(p.root) - j0;  // root = R (trans + J0)
        for (int c = 0; c < 3; ++c) trans[f * 3 + c] = t[c];
    }
    NpzArchive a;
    a["poses"] = NpyArray::fromDoubles({nf, size_t(kSmplhJoints * 3)}, poses);
    a["trans"] = NpyArray::fromDoubles({nf, 3}, trans);
    a["mocap_framerate"] = NpyArray::fromDoubles({}, {double(m.fps)});
    a["betas"] = NpyArray::fromDoubles({16}, std::vector<double>(16, 0.0));
    a["gender"] = NpyArray::fromString("neutral");
    return writeNpz(path, a, false);
}

Result<Motion> readAmassNpz(const std::filesystem::path& path, const vec3& j0) {
    using R = Result<Motion>;
    const std::string where = path.filename().string() + ": ";
    auto arc = readNpz(path);
    if (!arc) return R::error(arc.code(), arc.message());
    const NpzArchive& a = *arc;
    auto member = [&](const char* k) -> const NpyArray* {
        auto it = a.find(k);
        return it == a.end() ? nullptr : &it->second;
    };
    const NpyArray* poses = member("poses");
    const NpyArray* trans = member("trans");
    if (!poses) return R::error(Code::Corrupt, where + "no 'poses' array (not an AMASS motion file)");
    if (!trans) return R::error(Code::Corrupt, where + "no 'trans' array (not an AMASS motion file)");
    if (poses->ndim() != 2) return R::error(Code::Corrupt, where + "'poses' must be F x 66/72/156/165, got " + poses->shapeString());
    const size_t nf = poses->shape[0], width = poses->shape[1];
    if (width != 66 && width != 72 && width != 156 && width != 165)
        return R::error(Code::Corrupt, where + "'poses' must be F x 66/72/156/165, got " + poses->shapeString());
    if (nf == 0) return R::error(Code::Corrupt, where + "'poses' has no frames");
    if (trans->ndim() != 2 || trans->shape[0] != nf || trans->shape[1] != 3)
        return R::error(Code::Corrupt, where + "'trans' must be " + std::to_string(nf) + " x 3, got " + trans->shapeString());
    const NpyArray* rate = member("mocap_framerate");
    if (!rate) rate = member("mocap_frame_rate");
    if (!rate) rate = member("fps");
    if (!rate) return R::error(Code::Corrupt, where + "no frame rate ('mocap_framerate', 'mocap_frame_rate' or 'fps')");
    auto rv = rate->toDoubles();
    if (!rv) return R::error(rv.code(), where + rv.message());
    if (rv->size() != 1) return R::error(Code::Corrupt, where + "frame rate must be a single number, got shape " + rate->shapeString());
    const double fps = (*rv)[0];
    if (!(fps > 0.0 && fps <= 1000.0)) return R::error(Code::OutOfRange, where + "frame rate must be in (0, 1000], got " + std::to_string(fps));
    if ((nf - 1) / fps > kMaxSeconds) return R::error(Code::OutOfRange, where + "motion is longer than one hour");
    if (const NpyArray* g = member("gender"); g && g->unreadable.empty() && !g->isNumeric()) {
        auto gs = g->asString();  // str or bytes; only checked, the motion has no body shape
        if (!gs) return R::error(gs.code(), where + gs.message());
    }
    auto pv = poses->toDoubles();
    if (!pv) return R::error(pv.code(), where + pv.message());
    auto tv = trans->toDoubles();
    if (!tv) return R::error(tv.code(), where + tv.message());

    const int used = width == 72 ? 24 : 22;  // SMPL has our hand joints; SMPL+H/X have fingers instead
    Motion m;
    m.fps = static_cast<float>(fps);
    m.skeleton = defaultSkeleton();
    m.frames.resize(nf);
    for (size_t f = 0; f < nf; ++f) {
        Pose& p = m.frames[f];
        for (int j = 0; j < used; ++j) {
            const double* r = &(*pv)[f * width + j * 3];
            if (!std::isfinite(r[0]) || !std::isfinite(r[1]) || !std::isfinite(r[2]) || std::abs(r[0]) > 1e3 ||
                std::abs(r[1]) > 1e3 || std::abs(r[2]) > 1e3)
                return R::error(Code::Corrupt, where + "'poses' has a non-finite or huge value at frame " + std::to_string(f));
            quat q = fromRotationVector(vec3(float(r[0]), float(r[1]), float(r[2])));
            p.rot[j] = j == 0 ? normalizeSafe(kZupToYup * q) : q;
        }
        const double* t = &(*tv)[f * 3];
        if (!std::isfinite(t[0]) || !std::isfinite(t[1]) || !std::isfinite(t[2]) || std::abs(t[0]) > 1e5 ||
            std::abs(t[1]) > 1e5 || std::abs(t[2]) > 1e5)
            return R::error(Code::Corrupt, where + "'trans' has a non-finite or huge value at frame " + std::to_string(f));
        p.root = zupToYup(vec3(float(t[0]), float(t[1]), float(t[2])) + j0);
    }
    sanitize(m);
    if (std::abs(fps - 30.0) > 1e-6) {
        auto r = resample(m, 30.0f);
        if (!r) return R::error(r.code(), where + r.message());
        m = std::move(*r);
    }
    m.fps = 30.0f;
    if (Status s = m.validate(); !s) return R::error(s.code(), where + s.message());
    return m;
}

}  // namespace mar
