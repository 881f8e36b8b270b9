#include "core/body/mannequin_cache.h"

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <unistd.h>

#include "core/body/mannequin.h"
#include "core/util/hash.h"

#ifndef MARIONETTE_MESHER_HASH
#define MARIONETTE_MESHER_HASH "unversioned"
#endif

namespace mar {
namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'M', 'A', 'R', 'B', 'O', 'D', 'Y', '1'};
constexpr uint32_t kMaxVertices = 1u << 20;  // the mannequin has ~10k; anything near this is not ours

template <class T>
void put(std::string& out, const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void putArray(std::string& out, const std::vector<T>& a) {
    if (!a.empty()) out.append(reinterpret_cast<const char*>(a.data()), a.size() * sizeof(T));
}

struct Reader {
    const std::string& s;
    size_t at = 0;
    bool ok = true;
    template <class T>
    T get() {
        T v{};
        if (at + sizeof v > s.size()) { ok = false; return v; }
        std::memcpy(static_cast<void*>(&v), s.data() + at, sizeof v);  // glm types are trivially copyable in fact
        at += sizeof v;
        return v;
    }
    template <class T>
    void getArray(std::vector<T>& a, size_t n) {
        if (!ok || n > (s.size() - at) / sizeof(T)) { ok = false; return; }
        a.resize(n);
        if (n) std::memcpy(static_cast<void*>(a.data()), s.data() + at, n * sizeof(T));
        at += n * sizeof(T);
    }
};

uint64_t checksum(const char* p, size_t n) {
    Fnv1a h;
    h.bytes(p, n);
    return h.h;
}

std::optional<BodyMesh> readCache(const fs::path& file) {
    // Straight into one string: a stringstream copy of the ~0.8 MB file cost page faults in every command.
    std::ifstream in(file, std::ios::binary | std::ios::ate);
    if (!in) return std::nullopt;
    const std::streamoff size = in.tellg();
    if (size <= 0 || size > (std::streamoff(1) << 30)) return std::nullopt;
    std::string bytes(static_cast<size_t>(size), '\0');
    in.seekg(0);
    if (!in.read(bytes.data(), size)) return std::nullopt;
    return decodeBodyMesh(bytes);
}

// Temp file then rename in the same folder: a reader sees the old file, the new one, or none.
void writeCache(const fs::path& file, const BodyMesh& m) {
    std::error_code ec;
    fs::create_directories(file.parent_path(), ec);
    if (ec) return;
    fs::path tmp = file;
    tmp += ".tmp" + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) return;
        std::string bytes = encodeBodyMesh(m);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        if (!out) { out.close(); fs::remove(tmp, ec); return; }
    }
    fs::rename(tmp, file, ec);
    if (ec) fs::remove(tmp, ec);
}

}  // namespace

std::optional<std::string> mannequinCacheDir() {
    if (const char* e = std::getenv("MARIONETTE_CACHE_DIR"); e && *e) {
        if (std::string(e) == "none") return std::nullopt;
        return std::string(e);
    }
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return (fs::path(x) / "marionette").string();
    if (const char* h = std::getenv("HOME"); h && *h) return (fs::path(h) / ".cache" / "marionette").string();
    return std::nullopt;
}

std::string mannequinCacheName(const Skeleton& skel) {
    Fnv1a h;
    h.str(MARIONETTE_MESHER_HASH);
    for (const vec3& o : skel.offsets) h.pod(o);
    char buf[40];
    std::snprintf(buf, sizeof buf, "mannequin-%016llx.bin", static_cast<unsigned long long>(h.h));
    return buf;
}

std::string encodeBodyMesh(const BodyMesh& m) {
    std::string out(kMagic, sizeof kMagic);
    put(out, static_cast<uint32_t>(m.positions.size()));
    put(out, static_cast<uint32_t>(m.indices.size()));
    put(out, static_cast<uint32_t>(m.name.size()));
    out += m.name;
    for (const vec3& o : m.skeleton.offsets) put(out, o);
    putArray(out, m.positions);
    putArray(out, m.normals);
    putArray(out, m.indices);
    putArray(out, m.joints);
    putArray(out, m.weights);
    put(out, checksum(out.data(), out.size()));
    return out;
}

std::optional<BodyMesh> decodeBodyMesh(const std::string& bytes) {
    if (bytes.size() < sizeof kMagic + sizeof(uint64_t) || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
        return std::nullopt;
    const size_t body = bytes.size() - sizeof(uint64_t);
    uint64_t sum;
    std::memcpy(&sum, bytes.data() + body, sizeof sum);
    if (sum != checksum(bytes.data(), body)) return std::nullopt;
    Reader r{bytes, sizeof kMagic};
    const auto nv = r.get<uint32_t>(), ni = r.get<uint32_t>(), nn = r.get<uint32_t>();
    if (!r.ok || nv > kMaxVertices || ni > 8 * kMaxVertices || nn > 4096 || nn > body - r.at) return std::nullopt;
    BodyMesh m;
    m.name.assign(bytes.data() + r.at, nn);
    r.at += nn;
    for (vec3& o : m.skeleton.offsets) o = r.get<vec3>();
    r.getArray(m.positions, nv);
    r.getArray(m.normals, nv);
    r.getArray(m.indices, ni);
    r.getArray(m.joints, nv);
    r.getArray(m.weights, nv);
    if (!r.ok || r.at != body || !m.validate()) return std::nullopt;
    return m;
}

BodyMesh buildMannequin(const Skeleton& skel) {
    // The last body in memory: batch exports and the editor ask for the same skeleton again and again.
    static std::mutex mu;
    static std::optional<std::pair<Skeleton, BodyMesh>> last;
    {
        std::lock_guard<std::mutex> lock(mu);
        if (last && last->first == skel) return last->second;
    }
    std::optional<BodyMesh> m;
    std::optional<std::string> dir = mannequinCacheDir();
    fs::path file = dir ? fs::path(*dir) / mannequinCacheName(skel) : fs::path();
    if (dir) m = readCache(file);
    if (!m) {
        m = meshMannequin(skel);
        if (dir) writeCache(file, *m);
    }
    std::lock_guard<std::mutex> lock(mu);
    last.emplace(skel, *m);
    return *m;
}

}  // namespace mar
