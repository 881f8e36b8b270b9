#include "core/io/motion_json.h"

#include "core/util/file_io.h"
#include "core/util/json_util.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "core/motion/kinematics.h"

namespace mar {
namespace {

using nlohmann::json;

constexpr int kMaxDepth = 64;                         // the format needs 4
constexpr std::uintmax_t kMaxFileBytes = 4ull << 30;  // 4 GiB

// ---- writing ----------------------------------------------------------------------------------

// Shortest text that reads back as the same float (std::to_chars), or null for NaN/inf.
void appendNumber(std::string& out, float v) {
    if (!std::isfinite(v)) {
        out += "null";
        return;
    }
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

void appendVec(std::string& out, const float* v, int n) {
    out += '[';
    for (int i = 0; i < n; ++i) {
        if (i) out += ',';
        appendNumber(out, v[i]);
    }
    out += ']';
}
void appendVec3(std::string& out, const vec3& v) {
    const float a[3] = {v.x, v.y, v.z};
    appendVec(out, a, 3);
}
void appendQuat(std::string& out, const quat& q) {
    const float a[4] = {q.x, q.y, q.z, q.w};  // file order x,y,z,w
    appendVec(out, a, 4);
}

// Writes the document with a fixed layout: compact, or one field / one frame per line.
class Writer {
public:
    explicit Writer(int indent) : indent_(indent) { out_ += '{'; }
    std::string finish() {
        if (indent_ >= 0) out_ += '\n';
        out_ += "}\n";
        return std::move(out_);
    }
    std::string& key(const char* k) {
        if (!first_) out_ += ',';
        first_ = false;
        if (indent_ >= 0) out_ += '\n' + std::string(indent_, ' ');
        out_ += '"';
        out_ += k;
        out_ += indent_ >= 0 ? "\": " : "\":";
        return out_;
    }
    // An array whose elements are written by `item(i)`, one per line when indenting.
    template <class F>
    void array(const char* k, size_t n, F item) {
        key(k) += '[';
        for (size_t i = 0; i < n; ++i) {
            if (i) out_ += ',';
            if (indent_ >= 0) out_ += '\n' + std::string(2 * indent_, ' ');
            item(out_, i);
        }
        if (indent_ >= 0 && n > 0) out_ += '\n' + std::string(indent_, ' ');
        out_ += ']';
    }

private:
    int indent_;
    bool first_ = true;
    std::string out_;
};

// ---- reading ----------------------------------------------------------------------------------

std::string idx(std::string base, size_t i) { return base + "[" + std::to_string(i) + "]"; }

// Schema errors are Parse unless said otherwise: the text is JSON but not a motion document.
Status fail(const std::string& where, const std::string& what, Code code = Code::Parse) {
    return Status::error(code, where + ": " + what);
}

Status getNumber(const json& j, const std::string& where, double& out) {
    if (!j.is_number()) return fail(where, "expected a number, got " + jsonTypeName(j));
    out = j.get<double>();
    if (!std::isfinite(out)) return fail(where, "number is not finite");
    if (std::fabs(out) > 1e30) return fail(where, "number is out of range", Code::OutOfRange);
    return Status::ok();
}

// A fixed-length array of finite numbers, e.g. [x,y,z].
Status getFloats(const json& j, const std::string& where, int n, float* out, const char* shape) {
    if (!j.is_array() || j.size() != static_cast<size_t>(n))
        return fail(where, std::string("expected an array of ") + std::to_string(n) + " numbers " + shape +
                               ", got " + (j.is_array() ? "an array of " + std::to_string(j.size()) : jsonTypeName(j)));
    for (int i = 0; i < n; ++i) {
        double d;
        if (Status s = getNumber(j[i], idx(where, i), d); !s) return s;
        out[i] = static_cast<float>(d);
    }
    return Status::ok();
}

// An array with exactly `n` elements.
Status getArray(const json& doc, const char* key, size_t n, const json*& out) {
    auto it = doc.find(key);
    if (it == doc.end()) return Status::error(Code::Parse, std::string("missing field \"") + key + "\"");
    if (!it->is_array()) return fail(key, "expected an array, got " + jsonTypeName(*it));
    if (it->size() != n)
        return fail(key, "has " + std::to_string(it->size()) + " entries, expected " + std::to_string(n) +
                             (std::string_view(key) == "joint_names" || std::string_view(key) == "parents" ||
                                      std::string_view(key) == "offsets"
                                  ? " (one per joint)"
                                  : " (one per frame)"));
    out = &*it;
    return Status::ok();
}

Result<Motion> parseDocument(const json& doc) {
    if (!doc.is_object()) return Result<Motion>::error(Code::Parse, "motion JSON must be an object, got " + jsonTypeName(doc));
    Motion m;

    if (auto it = doc.find("format"); it != doc.end()) {
        if (!it->is_string() || it->get<std::string>() != "marionette-motion")
            return Result<Motion>::error(Code::Parse, "format: expected \"marionette-motion\", got " +
                                         (it->is_string() ? "\"" + it->get<std::string>() + "\"" : jsonTypeName(*it)));
    }
    if (auto it = doc.find("format_version"); it != doc.end()) {
        if (!it->is_number_integer())
            return Result<Motion>::error(Code::Parse, "format_version: expected an integer, got " + jsonTypeName(*it));
        long long v = it->get<long long>();
        if (v < 1) return Result<Motion>::error(Code::Parse, "format_version: " + std::to_string(v) + " is not a valid version");
        if (v > kMotionJsonVersion)
            return Result<Motion>::error(Code::Unsupported, "format_version: " + std::to_string(v) +
                                         " is newer than this Marionette reads (" +
                                         std::to_string(kMotionJsonVersion) + ")");
    }

    auto fpsIt = doc.find("fps");
    if (fpsIt == doc.end()) return Result<Motion>::error(Code::Parse, "missing field \"fps\"");
    double fps;
    if (Status s = getNumber(*fpsIt, "fps", fps); !s) return s;
    if (!(fps > 0.0) || fps > 1000.0)
        return Result<Motion>::error(Code::OutOfRange, "fps: must be in (0, 1000], got " + std::to_string(fps));
    m.fps = static_cast<float>(fps);

    const json* names = nullptr;
    if (Status s = getArray(doc, "joint_names", kNumJoints, names); !s) return s;
    for (int j = 0; j < kNumJoints; ++j) {
        const json& n = (*names)[j];
        if (!n.is_string()) return fail(idx("joint_names", j), "expected a string, got " + jsonTypeName(n));
        if (n.get<std::string>() != jointName(j))
            return fail(idx("joint_names", j), std::string("expected the SMPL joint \"") + jointName(j) + "\", got \"" +
                                                   n.get<std::string>() + "\" (joints must be the 24 SMPL joints in SMPL order)");
    }
    if (doc.contains("parents")) {
        const json* parents = nullptr;
        if (Status s = getArray(doc, "parents", kNumJoints, parents); !s) return s;
        for (int j = 0; j < kNumJoints; ++j) {
            const json& p = (*parents)[j];
            if (!p.is_number_integer()) return fail(idx("parents", j), "expected an integer, got " + jsonTypeName(p));
            if (p.get<long long>() != jointParent(j))
                return fail(idx("parents", j), "expected " + std::to_string(jointParent(j)) + " (the SMPL parent of " +
                                                   jointName(j) + "), got " + std::to_string(p.get<long long>()));
        }
    }
    if (doc.contains("offsets")) {
        const json* offsets = nullptr;
        if (Status s = getArray(doc, "offsets", kNumJoints, offsets); !s) return s;
        for (int j = 0; j < kNumJoints; ++j) {
            float v[3];
            if (Status s = getFloats((*offsets)[j], idx("offsets", j), 3, v, "[x,y,z]"); !s) return s;
            m.skeleton.offsets[j] = vec3(v[0], v[1], v[2]);
        }
    }

    auto framesIt = doc.find("frames");
    if (framesIt == doc.end()) return Result<Motion>::error(Code::Parse, "missing field \"frames\"");
    if (!framesIt->is_number_integer())
        return Result<Motion>::error(Code::Parse, "frames: expected an integer frame count, got " +
                                     (framesIt->is_number() ? std::string("a fractional number") : jsonTypeName(*framesIt)));
    long long nFrames = framesIt->get<long long>();
    if (nFrames == 0) return Result<Motion>::error(Code::Parse, "frames: motion has no frames");
    if (nFrames < 0) return Result<Motion>::error(Code::OutOfRange, "frames: negative frame count " + std::to_string(nFrames));
    if (nFrames > kMotionJsonMaxFrames)
        return Result<Motion>::error(Code::OutOfRange, "frames: " + std::to_string(nFrames) + " exceeds the limit of " +
                                     std::to_string(kMotionJsonMaxFrames) + " frames");
    const size_t n = static_cast<size_t>(nFrames);

    if (!doc.contains("rotations"))
        return Result<Motion>::error(Code::Parse, doc.contains("positions")
                                         ? "missing field \"rotations\": local joint rotations are required "
                                           "(positions alone cannot be turned into a motion)"
                                         : "missing field \"rotations\"");
    const json* roots = nullptr;
    const json* rots = nullptr;
    if (Status s = getArray(doc, "root_translation", n, roots); !s) return s;
    if (Status s = getArray(doc, "rotations", n, rots); !s) return s;

    m.frames.resize(n);
    for (size_t f = 0; f < n; ++f) {
        Pose& p = m.frames[f];
        float t[3];
        if (Status s = getFloats((*roots)[f], idx("root_translation", f), 3, t, "[x,y,z]"); !s) return s;
        p.root = vec3(t[0], t[1], t[2]);
        const json& fr = (*rots)[f];
        std::string where = idx("rotations", f);
        if (!fr.is_array() || fr.size() != kNumJoints)
            return fail(where, "expected an array of 24 quaternions, got " +
                                   (fr.is_array() ? "an array of " + std::to_string(fr.size()) : jsonTypeName(fr)));
        for (int j = 0; j < kNumJoints; ++j) {
            float q[4];
            std::string w = idx(where, j);
            if (Status s = getFloats(fr[j], w, 4, q, "[x,y,z,w]"); !s) return s;
            quat r(q[3], q[0], q[1], q[2]);
            float norm = std::sqrt(glm::dot(r, r));
            if (!(norm > 1e-6f)) return fail(w, "quaternion has zero length");
            if (std::fabs(norm - 1.0f) > 0.1f)
                return fail(w, "not a unit quaternion (norm " + std::to_string(norm) + ")");
            // Unit quaternions (as we write them) are kept bit for bit, so a motion survives the
            // JSON round trip exactly and keeps its content hash (timeline caches, MotionRef).
            p.rot[j] = std::fabs(norm - 1.0f) <= 4.0f * std::numeric_limits<float>::epsilon() ? r : r / norm;
        }
    }

    if (auto it = doc.find("contacts"); it != doc.end()) {
        const json* contacts = nullptr;
        if (Status s = getArray(doc, "contacts", n, contacts); !s) return s;
        m.contacts.resize(n);
        for (size_t f = 0; f < n; ++f) {
            const json& c = (*contacts)[f];
            std::string where = idx("contacts", f);
            if (!c.is_array() || c.size() != 2 || !c[0].is_boolean() || !c[1].is_boolean())
                return fail(where, "expected [left, right] booleans");
            m.contacts[f] = {c[0].get<bool>(), c[1].get<bool>()};
        }
    }
    if (Status s = m.validate(); !s) return s;
    return m;
}

}  // namespace

std::string motionToJson(const Motion& m, int indent) {
    Writer w(indent);
    w.key("format") += "\"marionette-motion\"";
    w.key("format_version") += std::to_string(kMotionJsonVersion);
    appendNumber(w.key("fps"), m.fps);
    std::string& names = w.key("joint_names");
    names += '[';
    for (int j = 0; j < kNumJoints; ++j) {
        if (j) names += ',';
        names += '"';
        names += jointName(j);
        names += '"';
    }
    names += ']';
    std::string& parents = w.key("parents");
    parents += '[';
    for (int j = 0; j < kNumJoints; ++j) {
        if (j) parents += ',';
        parents += std::to_string(jointParent(j));
    }
    parents += ']';
    std::string& offsets = w.key("offsets");
    offsets += '[';
    for (int j = 0; j < kNumJoints; ++j) {
        if (j) offsets += ',';
        appendVec3(offsets, m.skeleton.offsets[j]);
    }
    offsets += ']';
    w.key("frames") += std::to_string(m.frames.size());
    w.array("root_translation", m.frames.size(), [&](std::string& o, size_t f) { appendVec3(o, m.frames[f].root); });
    w.array("rotations", m.frames.size(), [&](std::string& o, size_t f) {
        o += '[';
        for (int j = 0; j < kNumJoints; ++j) {
            if (j) o += ',';
            appendQuat(o, m.frames[f].rot[j]);
        }
        o += ']';
    });
    w.array("positions", m.frames.size(), [&](std::string& o, size_t f) {
        JointPositions pos = jointPositions(m.skeleton, m.frames[f]);
        o += '[';
        for (int j = 0; j < kNumJoints; ++j) {
            if (j) o += ',';
            appendVec3(o, pos[j]);
        }
        o += ']';
    });
    if (m.hasContacts())
        w.array("contacts", m.contacts.size(), [&](std::string& o, size_t f) {
            o += m.contacts[f][0] ? "[true," : "[false,";
            o += m.contacts[f][1] ? "true]" : "false]";
        });
    return w.finish();
}

Status writeMotionJson(const Motion& m, const std::filesystem::path& path, int indent) {
    if (Status s = m.validate(); !s) return Status::error(s.code(), "cannot write " + path.string() + ": " + s.message());
    try {
        return writeFileAtomic(path, motionToJson(m, indent));
    } catch (const std::exception& e) {
        return Status::error(Code::Io, "cannot write " + path.string() + ": " + e.what());
    }
}

Result<Motion> motionFromJson(std::string_view text) {
    if (Status s = checkJsonDepth(text, kMaxDepth, "motion JSON"); !s) return s;
    try {
        json doc = json::parse(text.begin(), text.end());
        return parseDocument(doc);
    } catch (const json::parse_error& e) {
        return Result<Motion>::error(Code::Parse, "motion JSON is not valid JSON (byte " + std::to_string(e.byte) +
                                     "): " + cleanJsonError(e.what()));
    } catch (const json::exception& e) {  // e.g. out_of_range: "number overflow parsing '1e999'"
        return Result<Motion>::error(Code::Parse, "motion JSON could not be read: " + cleanJsonError(e.what()));
    } catch (const std::exception& e) {
        return Result<Motion>::error(Code::Parse, std::string("motion JSON could not be read: ") + e.what());
    }
}

Result<Motion> readMotionJson(const std::filesystem::path& path) {
    try {
        auto text = readFileText(path, kMaxFileBytes);
        if (!text) return text.status();
        Result<Motion> r = motionFromJson(*text);
        if (!r) return Result<Motion>::error(r.code(), path.filename().string() + ": " + r.message());
        return r;
    } catch (const std::exception& e) {
        return Result<Motion>::error(Code::Io, "cannot read " + path.string() + ": " + e.what());
    }
}

}  // namespace mar
