// The motion database and the "mocap" model: building a library from a folder (procedural walks
// written as BVH by the test), the .mdb round trip, hostile files, mirrored copies, motion
// matching that keeps the plan's meaning, discrete segments, determinism, and auto's fallback.
#include <doctest/doctest.h>

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>

#include "core/edit/operators.h"
#include "core/metrics/naturalness.h"
#include "core/io/bvh.h"
#include "core/mocap/database.h"
#include "core/mocap/mocap_model.h"
#include "core/models/builtin.h"
#include "core/rig/rig.h"
#include "core/synth/procedural_model.h"
#include "core/util/hash.h"
#include "support.h"

using namespace mar;

namespace {

ActionSpec spec(const std::string& action, std::optional<Direction> d = {}, std::optional<int> count = {}) {
    ActionSpec s;
    s.action = action;
    s.params.direction = d;
    s.params.count = count;
    return s;
}

Motion procedural(const ActionSpec& s, float duration, uint32_t seed) {
    synth::ProceduralModel p;
    model::StepRequest r;
    r.spec = s;
    r.duration = duration;
    r.seed = seed;
    auto m = p.generate(r);
    REQUIRE(m);
    return m->motion;
}

// A tiny library: walks (straight, curving both ways) and a labelled jump, as BVH files.
const std::filesystem::path& fixtureDir() {
    static const std::filesystem::path dir = [] {
        auto d = test::outputDir() / "mocap_fixture";
        std::filesystem::remove_all(d);
        std::filesystem::create_directories(d / "sub");
        REQUIRE(writeBvh(procedural(spec("walk"), 6.0f, 1), d / "w_01.bvh"));
        REQUIRE(writeBvh(procedural(spec("walk", Direction::CounterClockwise), 8.0f, 2), d / "w_02.bvh"));
        REQUIRE(writeBvh(procedural(spec("walk", Direction::Clockwise), 8.0f, 3), d / "sub" / "w_03.bvh"));
        REQUIRE(writeBvh(procedural(spec("jump"), 2.0f, 4), d / "sub" / "j_01.bvh"));
        REQUIRE(writeBvh(procedural(spec("walk"), 3.0f, 5), d / "held_01.bvh"));
        std::ofstream(d / "labels.json") << R"({"format":"marionette-mocap-labels","version":1,"segments":[
            {"trial":"w_01","start":0,"end":6,"action":"walk","side":null,"direction":"forward","quality":"good","notes":""},
            {"trial":"w_02","start":0,"end":8,"action":"walk","side":null,"direction":"counterclockwise","quality":"good"},
            {"trial":"w_03","start":0,"end":8,"action":"walk","direction":"clockwise","quality":"ok"},
            {"trial":"j_01","start":0.1,"end":1.9,"action":"jump","quality":"good"},
            {"trial":"nope","start":0,"end":1,"action":"walk","quality":"good"}]})";
        return d;
    }();
    return dir;
}

std::shared_ptr<const mocap::Database> fixtureDb() {
    static const std::shared_ptr<const mocap::Database> db = [] {
        mocap::BuildOptions o;
        o.labels = fixtureDir() / "labels.json";
        o.exclude = {"held_01"};
        mocap::BuildReport rep;
        auto r = mocap::buildDatabase(fixtureDir(), o, &rep);
        REQUIRE_MESSAGE(r, r.message());
        CHECK(rep.imported == 4);
        CHECK(rep.excluded == 1);
        CHECK(rep.labelled == 4);
        return std::make_shared<const mocap::Database>(std::move(*r));
    }();
    return db;
}

// Rotation difference in 1 - |cos(half angle)|, insensitive to the quantised length of either.
float rotDiff(const quat& a, const quat& b) { return 1.0f - std::fabs(glm::dot(glm::normalize(a), glm::normalize(b))); }
// Angle between two rotations, degrees, in double precision (for quantisation-sized errors).
double angleDeg(const quat& a, const quat& b) {
    glm::dquat x = glm::normalize(glm::dquat(a)), y = glm::normalize(glm::dquat(b));
    return 2.0 * std::acos(std::min(1.0, std::fabs(glm::dot(x, y)))) * 180.0 / 3.14159265358979;
}

float headingChangeDeg(const Motion& m) {
    float total = 0;
    for (int f = 1; f < m.numFrames(); ++f) {
        float d = headingOf(m.frames[f].rot[0]) - headingOf(m.frames[f - 1].rot[0]);
        while (d > kPi) d -= 2 * kPi;
        while (d < -kPi) d += 2 * kPi;
        total += d;
    }
    return rad2deg(total);
}

Result<model::StepMotion> gen(const model::MotionModel& m, const ActionSpec& s, std::optional<float> dur = {}, uint32_t seed = 1) {
    model::StepRequest r;
    r.spec = s;
    r.duration = dur;
    r.seed = seed;
    return m.generate(r);
}

// The model over the committed library, or nothing (the test says it skipped) when it is absent.
std::unique_ptr<mocap::MocapModel> committedModel() {
    std::string note;
    auto db = mocap::loadLibrary({}, &note);
    if (!db) {
        MESSAGE("skipped: " << note);
        return nullptr;
    }
    return std::make_unique<mocap::MocapModel>(db);
}

// An .mdb around an arbitrary index and payload (valid header and checksum), for the reader's own checks.
std::string wrap(const std::string& index, const std::string& payload) {
    uLongf cap = compressBound(payload.size());
    std::string comp(cap, '\0');
    compress2(reinterpret_cast<Bytef*>(comp.data()), &cap, reinterpret_cast<const Bytef*>(payload.data()), payload.size(), 6);
    comp.resize(cap);
    Fnv1a h;
    h.bytes(index.data(), index.size());
    h.bytes(payload.data(), payload.size());
    std::string out = "MARMDB\r\n";
    auto put = [&](auto v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); };
    put(uint32_t{1});
    put(static_cast<uint32_t>(index.size()));
    put(static_cast<uint32_t>(payload.size()));
    put(static_cast<uint32_t>(comp.size()));
    put(h.h);
    return out + index + comp;
}

}  // namespace

TEST_CASE("library build: a folder of BVH files becomes a database that round-trips through .mdb") {
    auto db = fixtureDb();
    CHECK(db->numOriginals() == 4);
    CHECK(db->clips.size() == 8);  // + mirrored copies
    for (const auto& c : db->clips) {
        CHECK(c.name != "held_01");
        CHECK(c.contacts.size() == c.frames.size());
    }
    // The jump is not searched by motion matching: it stays packed until played.
    auto jump = std::find_if(db->clips.begin(), db->clips.end(), [](const mocap::Clip& c) { return c.name == "j_01" && !c.mirrored; });
    REQUIRE(jump != db->clips.end());
    CHECK(jump->frames.empty());
    CHECK(jump->stored == 61);  // 2 s at 30 fps
    CHECK(db->secondsOf("walk") > 20.0f);
    CHECK(db->secondsOf("jump") == doctest::Approx(1.8f).epsilon(0.05));
    auto path = test::outputDir() / "mocap_fixture.mdb";
    REQUIRE(mocap::writeDatabase(*db, path));
    auto back = mocap::readDatabase(path);
    REQUIRE_MESSAGE(back, back.message());
    CHECK(back->hash == db->hash);
    REQUIRE(back->clips.size() == db->clips.size());
    REQUIRE(back->segments.size() == db->segments.size());
    float maxRoot = 0, maxRot = 0;
    for (size_t c = 0; c < db->clips.size(); ++c) {
        mocap::Clip s1, s2;  // clips matching does not search are decoded on demand
        const mocap::Clip& x = back->clipFrames(static_cast<int>(c), s1);
        const mocap::Clip& y = db->clipFrames(static_cast<int>(c), s2);
        REQUIRE(x.numFrames() == y.numFrames());
        REQUIRE(x.numFrames() > 0);
        CHECK(x.name == y.name);
        CHECK(x.contacts == y.contacts);
        for (int f = 0; f < y.numFrames(); ++f) {
            maxRoot = std::max(maxRoot, glm::length(x.frames[f].root - y.frames[f].root));
            for (int j = 0; j < kNumJoints; ++j) maxRot = std::max(maxRot, rotDiff(x.frames[f].rot[j], y.frames[f].rot[j]));
        }
    }
    CHECK(maxRoot < 1e-6f);  // the fixture was already quantised by the build's own round trip
    CHECK(maxRot < 1e-6f);
    // Quantisation itself: a frame of the source BVH survives to within a millimetre and 0.01 deg.
    auto src = readBvh(fixtureDir() / "w_01.bvh");
    REQUIRE(src);
    auto w01 = std::find_if(db->clips.begin(), db->clips.end(), [](const mocap::Clip& c) { return c.name == "w_01" && !c.mirrored; });
    REQUIRE(w01 != db->clips.end());
    REQUIRE(w01->numFrames() == src->numFrames());
    const Pose& a = src->frames[40];
    const Pose& b = w01->frames[40];
    CHECK(glm::length(a.root - b.root) < 1e-3f);
    for (int j = 0; j < kNumJoints; ++j) CHECK(angleDeg(a.rot[j], b.rot[j]) < 0.02);
}

TEST_CASE("library build: missing folders, empty folders and bad label files are errors") {
    CHECK_FALSE(mocap::buildDatabase(test::outputDir() / "no_such_folder"));
    auto empty = test::outputDir() / "mocap_empty";
    std::filesystem::create_directories(empty);
    CHECK_FALSE(mocap::buildDatabase(empty));
    mocap::Database db = *fixtureDb();
    CHECK_FALSE(mocap::applyLabels(db, "{not json"));
    CHECK_FALSE(mocap::applyLabels(db, R"({"format":"other","segments":[]})"));
    CHECK_FALSE(mocap::applyLabels(db, R"({"format":"marionette-mocap-labels","segments":[{"trial":"w_01"}]})"));
    int unmatched = 0;
    CHECK(mocap::applyLabels(db, R"({"format":"marionette-mocap-labels","segments":[{"trial":"zz","start":0,"end":1,"action":"walk"}]})", &unmatched));
    CHECK(unmatched == 1);
}

TEST_CASE("mdb reader: a rotation is unit exactly where |sqrt(sum of squares) / 32767 - 1| <= 1e-3") {
    // The reader checks an integer range found once; it must agree with the expression at both edges
    // (squared length 1071530011 .. 1075824715) and on either side of them.
    auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const std::string index = u32(1) + u32(0) + std::string("\x01\x00" "a", 3) + u32(1);
    auto unitByFormula = [](double sq) { return !(std::fabs(std::sqrt(sq) / 32767.0 - 1.0) > 1e-3); };
    int passed = 0, failed = 0;
    for (int w : {32734, 32767})
        for (int x = w == 32767 ? 1455 : 110; x < (w == 32767 ? 1475 : 135); ++x)
            for (int y = 0; y < 4; ++y) {
                std::string frame(12, '\0');
                int16_t q[4] = {static_cast<int16_t>(w), static_cast<int16_t>(x), static_cast<int16_t>(y), 0};
                frame.append(reinterpret_cast<const char*>(q), 8);
                for (int j = 1; j < kNumJoints; ++j) frame += std::string("\xff\x7f\0\0\0\0\0\0", 8);
                frame += '\0';
                bool expect = unitByFormula(double(w) * w + double(x) * x + double(y) * y);
                CHECK(static_cast<bool>(mocap::parseDatabase(wrap(index, frame))) == expect);
                (expect ? passed : failed) += 1;
            }
    CHECK(passed > 0);  // both sides of both edges were tried
    CHECK(failed > 0);
}

TEST_CASE("mdb reader: hostile bytes give errors, never a crash") {
    std::string good = mocap::serializeDatabase(*fixtureDb());
    REQUIRE(mocap::parseDatabase(good));
    CHECK_FALSE(mocap::parseDatabase(""));
    CHECK_FALSE(mocap::parseDatabase("MARMDB\r\n"));
    CHECK_FALSE(mocap::parseDatabase(std::string(good.size(), 'x')));
    for (size_t cut : {size_t{9}, size_t{20}, size_t{28}, size_t{40}, good.size() / 2, good.size() - 1})
        CHECK_FALSE(mocap::parseDatabase(good.substr(0, cut)));
    for (size_t at : {size_t{8}, size_t{12}, size_t{16}, size_t{24}, size_t{30}, good.size() / 3, good.size() - 2}) {
        std::string bad = good;
        bad[at] = static_cast<char>(bad[at] ^ 0x5a);
        CHECK_FALSE(mocap::parseDatabase(bad));
    }
    // Valid checksums but lying counts: checked before anything is allocated.
    auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    std::string frame(12, '\0');
    for (int j = 0; j < kNumJoints; ++j) frame += std::string("\xff\x7f\0\0\0\0\0\0", 8);
    frame += '\0';
    const std::string clipA = std::string("\x01\x00" "a", 3);
    CHECK(mocap::parseDatabase(wrap(u32(1) + u32(0) + clipA + u32(1), frame)));
    CHECK_FALSE(mocap::parseDatabase(wrap(u32(0xffffffffu) + u32(0), frame)));
    CHECK_FALSE(mocap::parseDatabase(wrap(u32(1) + u32(0) + clipA + u32(0x7fffffff), frame)));
    CHECK_FALSE(mocap::parseDatabase(wrap(u32(1) + u32(0) + clipA + u32(0), frame)));
    CHECK_FALSE(mocap::parseDatabase(wrap(u32(1) + u32(0) + clipA + u32(2), frame)));
    CHECK_FALSE(mocap::parseDatabase(wrap(u32(1) + u32(0) + clipA + u32(1) + "junk", frame)));
    std::string zeroRot = frame;
    std::fill(zeroRot.begin() + 12, zeroRot.begin() + 20, '\0');  // the pelvis quaternion
    CHECK_FALSE(mocap::parseDatabase(wrap(u32(1) + u32(0) + clipA + u32(1), zeroRot)));
    std::string badContact = frame;
    badContact.back() = 9;
    CHECK_FALSE(mocap::parseDatabase(wrap(u32(1) + u32(0) + clipA + u32(1), badContact)));
    // A segment pointing at clip 7 of 1, and one ending before it starts.
    std::string seg7 = u32(7) + std::string(8, '\0') + std::string("\x04walk", 5) + std::string("\xff\xff\x00", 3);
    CHECK_FALSE(mocap::parseDatabase(wrap(u32(1) + u32(1) + clipA + u32(1) + seg7, frame)));
    float se[2] = {1.0f, 0.5f};
    std::string backwards = u32(0) + std::string(reinterpret_cast<const char*>(se), 8) + std::string("\x04walk", 5) + std::string("\xff\xff\x00", 3);
    CHECK_FALSE(mocap::parseDatabase(wrap(u32(1) + u32(1) + clipA + u32(1) + backwards, frame)));
    // The index alone is readable without the frames; the full read verifies the checksum.
    std::string corrupt = good;
    corrupt[corrupt.size() - 3] = static_cast<char>(corrupt[corrupt.size() - 3] ^ 0x11);
    CHECK(mocap::parseDatabase(corrupt, true));
    CHECK_FALSE(mocap::parseDatabase(corrupt));
}

TEST_CASE("mirrored copies are true mirrors (edit::mirrorMotion) with contacts swapped") {
    auto db = fixtureDb();
    for (int i = 0; i < static_cast<int>(db->clips.size()); ++i) {
        if (!db->clips[i].mirrored) continue;
        mocap::Clip scratch;
        const auto& m = db->clipFrames(i, scratch);  // the jump's mirror is made on demand
        REQUIRE(m.source >= 0);
        mocap::Clip scratch2;
        const auto& o = db->clipFrames(m.source, scratch2);
        Motion orig;
        orig.frames = o.frames;
        orig.contacts = o.contacts;
        Motion ref = edit::mirrorMotion(orig);
        REQUIRE(ref.numFrames() == m.numFrames());
        float worst = 0;
        for (int f = 0; f < m.numFrames(); ++f) {
            worst = std::max(worst, glm::length(ref.frames[f].root - m.frames[f].root));
            for (int j = 0; j < kNumJoints; ++j) worst = std::max(worst, rotDiff(ref.frames[f].rot[j], m.frames[f].rot[j]));
        }
        CHECK(worst < 1e-5f);
        CHECK(ref.contacts == m.contacts);
    }
    // The clockwise circle's mirror turns the other way, and its segment says so.
    int cw = -1;
    for (const auto& s : db->segments)
        if (s.direction == Direction::Clockwise && db->clips[s.clip].mirrored) cw = s.clip;
    REQUIRE(cw >= 0);
    CHECK(db->clips[db->clips[cw].source].name == "w_02");
}

TEST_CASE("motion matching keeps the plan's distances, headings and turns") {
    mocap::MocapModel mm(fixtureDb());
    CHECK(mm.covers(spec("walk")));
    CHECK(mm.covers(spec("jump")));
    CHECK_FALSE(mm.covers(spec("wave")));
    CHECK_FALSE(mm.covers(spec("walk", Direction::Backward)));  // no backward data in the fixture
    CHECK(mm.cacheKey() == "mocap:" + fixtureDb()->hash);

    auto four = gen(mm, spec("walk", Direction::Forward, 4), mm.naturalDuration(spec("walk", Direction::Forward, 4)));
    REQUIRE(four);
    const Motion& w = four->motion;
    CHECK(w.validate());
    CHECK(w.hasContacts());
    CHECK(four->model == "mocap");
    CHECK(w.frames.back().root.z == doctest::Approx(4 * 0.65f).epsilon(0.3));
    CHECK(std::fabs(w.frames.back().root.x) < 0.3f);
    CHECK(std::fabs(headingChangeDeg(w)) < 15.0f);
    CHECK(mocap::MocapModel::lastStats().searches > 3);

    for (auto [d, sign] : {std::pair{Direction::Left, 1.0f}, std::pair{Direction::Right, -1.0f}}) {
        ActionSpec t = spec("turn", d);
        t.params.angleDeg = 90.0f;
        auto r = gen(mm, t, 2.0f);
        REQUIRE(r);
        float h = headingChangeDeg(r->motion);
        CHECK(h * sign == doctest::Approx(90.0f).epsilon(0.2));
        CHECK(glm::length(vec2(r->motion.frames.back().root.x, r->motion.frames.back().root.z)) < 0.4f);
    }
    auto circle = gen(mm, spec("walk", Direction::CounterClockwise));
    REQUIRE(circle);
    CHECK(headingChangeDeg(circle->motion) == doctest::Approx(360.0f).epsilon(0.1));
    // Starting elsewhere: the motion begins where the body is and walks where it faces.
    model::StepRequest r;
    r.spec = spec("walk");
    r.duration = 3.0f;
    Pose start = w.frames.back();
    start.root += vec3(5, 0, -2);
    start.rot[0] = normalizeSafe(yawRotation(deg2rad(90.0f)) * start.rot[0]);
    r.start = start;
    auto moved = mm.generate(r);
    REQUIRE(moved);
    CHECK(glm::length(moved->motion.frames[0].root - start.root) < 0.05f);
    vec3 d = moved->motion.frames.back().root - start.root;
    CHECK(d.x > 2.0f);  // heading +90 deg faces +X
    CHECK(std::fabs(d.z) < 0.5f);
}

TEST_CASE("mocap: the same seed gives the same motion; discrete actions play labelled segments") {
    mocap::MocapModel mm(fixtureDb());
    auto a = gen(mm, spec("walk"), 4.0f, 7), b = gen(mm, spec("walk"), 4.0f, 7);
    REQUIRE(a);
    REQUIRE(b);
    REQUIRE(a->motion.numFrames() == b->motion.numFrames());
    for (int f = 0; f < a->motion.numFrames(); ++f) {
        CHECK(a->motion.frames[f].root == b->motion.frames[f].root);
        CHECK(a->motion.frames[f].rot == b->motion.frames[f].rot);
    }
    auto j = gen(mm, spec("jump"), 2.5f, 3);
    REQUIRE(j);
    CHECK(j->motion.numFrames() == 76);
    float top = 0;
    for (const Pose& p : j->motion.frames) top = std::max(top, p.root.y);
    CHECK(top > j->motion.frames.front().root.y + 0.1f);  // it leaves the ground
    auto none = gen(mm, spec("wave"), 2.0f);
    CHECK_FALSE(none);
}

TEST_CASE("auto routes to mocap where the library covers the action and to procedural elsewhere") {
    auto mm = std::make_shared<mocap::MocapModel>(fixtureDb());
    auto proc = std::make_shared<synth::ProceduralModel>();
    model::FirstCovering autoModel("auto", {mm, proc});
    CHECK(autoModel.chooses(spec("walk")) == "mocap");
    CHECK(autoModel.chooses(spec("wave")) == "procedural");
    CHECK(autoModel.chooses(spec("walk", Direction::Backward)) == "procedural");
    auto w = gen(autoModel, spec("wave"), 2.0f);
    REQUIRE(w);
    CHECK(w->model == "procedural");
    // Lazy: the index answers covers(); the frames load on the first generate.
    auto path = test::outputDir() / "mocap_lazy.mdb";
    REQUIRE(mocap::writeDatabase(*fixtureDb(), path));
    auto index = mocap::readDatabase(path, true);
    REQUIRE(index);
    CHECK(index->clips.size() == 4);
    CHECK(index->clips[0].frames.empty());
    mocap::MocapModel lazy(std::make_shared<const mocap::Database>(std::move(*index)), path);
    CHECK(lazy.cacheKey() == mm->cacheKey());
    CHECK(lazy.covers(spec("walk")));
    CHECK(lazy.naturalDuration(spec("jump")) == mm->naturalDuration(spec("jump")));
    auto lw = gen(lazy, spec("walk"), 3.0f), ew = gen(*mm, spec("walk"), 3.0f);
    REQUIRE(lw);
    REQUIRE(ew);
    CHECK(lw->motion.frames.back().root == ew->motion.frames.back().root);
    // The index-only read touches only the header and index, yet still refuses a file whose
    // sections do not add up (cut short, or with bytes appended).
    {
        std::ifstream in(path, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        auto cut = test::outputDir() / "mocap_cut.mdb";
        for (std::string variant : {bytes.substr(0, bytes.size() - 1), bytes + "x", bytes.substr(0, 20)}) {
            std::ofstream(cut, std::ios::binary | std::ios::trunc) << variant;
            CHECK_FALSE(mocap::readDatabase(cut, true));
            CHECK_FALSE(mocap::readDatabase(cut, false));
        }
    }
    // A library that cannot be read: no mocap model, and a note saying why.
    std::string note;
    CHECK(mocap::loadLibrary(test::outputDir() / "no_such.mdb", &note) == nullptr);
    CHECK_FALSE(note.empty());
    // The built-in set names mocap exactly when its database was found.
    auto set = models::builtinModels();
    CHECK((set.find("mocap") != nullptr) == models::libraryNote().empty());
    CHECK(set.find("procedural") != nullptr);
}

TEST_CASE("mocap walk from the committed library keeps the captured trunk motion and covers the ground") {
    auto committed = committedModel();
    if (!committed) return;
    mocap::MocapModel& mm = *committed;
    using metrics::Figure;
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        auto out = gen(mm, spec("walk"), 6.0f, seed);
        REQUIRE(out);
        metrics::Figures f = metrics::measureNaturalness(out->motion, partBit(Part::Head));
        auto at = [&](Figure k) { return f[static_cast<int>(k)]; };
        // Playback keeps the pelvis' yaw and the shoulders' counter-rotation of the capture
        // (real walks: pelvis 12-56 deg, shoulder line 7-68 deg, speed +-11-68% in a stride).
        CHECK(at(Figure::PelvisYaw) > 10.0f);
        CHECK(at(Figure::ShoulderYaw) > 7.0f);
        CHECK(at(Figure::SpeedVariation) > 8.0f);
        // The clip plays at a rate that makes its legs cover the trajectory: little slide, no
        // knee pop beyond the real clips' largest one-frame change (31 deg).
        CHECK(at(Figure::FootSlide) < 0.5f);
        CHECK(at(Figure::KneeStepMax) < 31.0f);
    }
}

TEST_CASE("mocap run and jog from the committed library: no knee pop beyond the captured runs' largest") {
    auto committed = committedModel();
    if (!committed) return;
    mocap::MocapModel& mm = *committed;
    for (const char* gait : {"run", "jog"}) {
        for (uint32_t seed = 1; seed <= 3; ++seed) {
            CAPTURE(gait);
            CAPTURE(seed);
            auto out = gen(mm, spec(gait), 6.0f, seed);
            REQUIRE(out);
            // The library has few fast frames: a run borrows brisk walks (toe-off 31 deg/frame)
            // and jumps often; before the leg rate limit it popped 31 (run) and 59 (jog) deg/frame.
            metrics::Figures f = metrics::measureNaturalness(out->motion, partBit(Part::Head));
            CHECK(f[static_cast<int>(metrics::Figure::KneeStepMax)] <= 20.7f);  // real runs: 16.4-20.7
            float worst = 0;
            const auto& fr = out->motion.frames;
            for (size_t i = 1; i < fr.size(); ++i)
                for (int j : {LeftHip, RightHip, LeftKnee, RightKnee, LeftAnkle, RightAnkle}) {
                    float d = std::min(1.0f, std::fabs(glm::dot(fr[i - 1].rot[j], fr[i].rot[j])));
                    worst = std::max(worst, glm::degrees(2.0f * std::acos(d)));
                }
            CHECK(worst <= 20.5f);
        }
    }
}

TEST_CASE("mocap circles from the committed library keep walking: a foot stays on the floor") {
    auto committed = committedModel();
    if (!committed) return;
    mocap::MocapModel& mm = *committed;
    // Forced (auto does not send circles here): before the no-return rule, every search at the
    // end of a short island of turning frames jumped back to its start, the body replayed those
    // frames and the re-applied offsets folded the legs up (lower ankle 0.4-0.7 m off the floor
    // for the whole circle at 4, 9, 10 and 12 s).
    for (Direction d : {Direction::Clockwise, Direction::CounterClockwise}) {
        for (float T : {4.0f, 9.0f, 12.0f}) {
            CAPTURE(T);
            auto out = gen(mm, spec("walk", d), T, 2);
            REQUIRE(out);
            float highestLowerAnkle = 0, lowestPelvis = 1e9f;
            for (const Pose& p : out->motion.frames) {
                auto j = jointPositions(out->motion.skeleton, p);
                highestLowerAnkle = std::max(highestLowerAnkle, std::min(j[LeftAnkle].y, j[RightAnkle].y));
                lowestPelvis = std::min(lowestPelvis, j[Pelvis].y);
            }
            CHECK(highestLowerAnkle < 0.32f);  // a walker's stance ankle: about 0.1-0.25 m
            CHECK(lowestPelvis > 0.7f);
        }
    }
}

TEST_CASE("the committed library: what auto sends to mocap stays an upright walker at every length") {
    auto committed = committedModel();
    if (!committed) return;
    mocap::MocapModel& mm = *committed;
    // Curved paths need walking-while-turning data the library lacks: matching them froze the
    // body on one captured frame and let it drift to lying on the floor (a 9 s circle).
    ActionSpec circle = spec("walk", Direction::CounterClockwise);
    CHECK_FALSE(mm.covers(circle));
    for (Direction d : {Direction::Forward, Direction::Backward}) {
        ActionSpec s = spec("walk", d);
        if (!mm.covers(s)) continue;
        for (float T : {4.0f, 7.0f, 9.0f, 12.0f}) {
            CAPTURE(T);
            model::StepRequest r;
            r.spec = s;
            r.duration = T;
            auto out = mm.generate(r);
            REQUIRE(out);
            float lowestHead = 1e9f;
            for (const Pose& p : out->motion.frames) {
                auto j = jointPositions(out->motion.skeleton, p);
                lowestHead = std::min(lowestHead, j[Head].y - j[Pelvis].y);
            }
            CHECK(lowestHead > 0.4f);
        }
    }
}

TEST_CASE("mocap run from the committed library: run frames preferred, the stride's speed variation kept") {
    std::string note;
    auto db = mocap::loadLibrary({}, &note);
    if (!db) {
        MESSAGE("skipped: " << note);
        return;
    }
    mocap::MocapModel mm(db);
    using metrics::Figure;
    for (const char* gait : {"run", "walk"}) {
        for (uint32_t seed = 1; seed <= 3; ++seed) {
            CAPTURE(gait);
            CAPTURE(seed);
            auto out = gen(mm, spec(gait), 6.0f, seed);
            REQUIRE(out);
            const auto played = mocap::MocapModel::lastStats().played;
            REQUIRE(played.size() == out->motion.frames.size());
            // The gait label's cost: most frames come from segments of the requested gait (a run
            // played the brisk walk 07_12 before it).
            std::map<int, int> perClip;
            int same = 0;
            for (int g : played) {
                same += db->frameGait[g] == mocap::gaitOf(gait);
                ++perClip[db->frameClip[g]];
            }
            CHECK(same * 2 > static_cast<int>(played.size()));
            if (std::string(gait) != "run") continue;
            // The played root speed varies within a stride as its source clip's does: a rate set
            // from the last few frames' speed flattened it (+-7.6% against the capture's 10%).
            int src = std::max_element(perClip.begin(), perClip.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
            mocap::Clip scratch;
            Motion m;
            m.fps = kDefaultFps;
            m.frames = db->clipFrames(src, scratch).frames;
            float have = metrics::measureNaturalness(m, 0, true)[static_cast<int>(Figure::SpeedVariation)];
            float got = metrics::measureNaturalness(out->motion, partBit(Part::Head), true)[static_cast<int>(Figure::SpeedVariation)];
            CAPTURE(db->clips[src].name);
            CAPTURE(have);
            CHECK(std::isfinite(have));
            CHECK(got >= 0.85f * have);
        }
    }
}

TEST_CASE("motion matching: the box-pruned, seeded search picks the frames a plain scan picks") {
    // A copy without block and group boxes makes every search a plain scan of every frame; the
    // pruned searches must play the same database frames and give bit-identical poses.
    std::string note;
    std::shared_ptr<const mocap::Database> db = mocap::loadLibrary({}, &note);
    if (!db) {
        MESSAGE("committed library absent (" << note << "): the fixture only");
        db = fixtureDb();
    }
    auto plainDb = std::make_shared<mocap::Database>(*db);
    plainDb->blockAny.clear();
    plainDb->groupAny.clear();
    mocap::MocapModel pruned(db), plain(plainDb);
    ActionSpec turn = spec("turn", Direction::Left);
    turn.params.angleDeg = 120.0f;
    for (const ActionSpec& s : {spec("walk"), spec("jog"), spec("walk", Direction::Clockwise), turn}) {
        for (uint32_t seed = 1; seed <= 3; ++seed) {  // seed % 3 > 0: the first search picks among clips
            CAPTURE(s.action);
            CAPTURE(seed);
            auto a = gen(pruned, s, 5.0f, seed);
            auto statsA = mocap::MocapModel::lastStats();
            auto b = gen(plain, s, 5.0f, seed);
            auto statsB = mocap::MocapModel::lastStats();
            REQUIRE(a.isOk() == b.isOk());
            if (!a) continue;
            CHECK(statsA.searches > 3);
            CHECK(statsA.played == statsB.played);
            REQUIRE(a->motion.numFrames() == b->motion.numFrames());
            bool same = true;
            for (int f = 0; f < a->motion.numFrames(); ++f)
                same = same && a->motion.frames[f].root == b->motion.frames[f].root && a->motion.frames[f].rot == b->motion.frames[f].rot;
            CHECK(same);
        }
    }
}

// A walk from the foot of a stair descent walks on that lower floor: the mocap model plays its
// captured heights on a floor raised to the start's own (rig::startFloor) instead of putting the
// pelvis back at its captured 0.94 m over y = 0. The fixture library always runs; the committed one
// (what auto plays) when it is found.
TEST_CASE("mocap walk after a stair descent stays on the lower floor") {
    ActionSpec down = spec("climb_stairs", Direction::Down);
    std::string note;
    auto committed = mocap::loadLibrary({}, &note);
    std::vector<std::shared_ptr<const mocap::Database>> dbs = {fixtureDb()};
    if (committed) dbs.push_back(committed);
    else MESSAGE("committed library skipped: " << note);
    for (const auto& db : dbs) {
        mocap::MocapModel mm(db);
        for (uint32_t seed : {1u, 2u, 3u}) {
            CAPTURE(seed);
            Motion d = procedural(down, 5.0f, seed);
            const float floorY = rig::lowestSole(d.skeleton, d.frames.back());
            REQUIRE(floorY < -0.4f);
            model::StepRequest r;
            r.spec = spec("walk");
            r.duration = 3.0f;
            r.seed = seed;
            r.start = d.frames.back();
            auto w = mm.generate(r);
            REQUIRE(w);
            const Motion& m = w->motion;
            CHECK(m.frames.front().root.y == doctest::Approx(d.frames.back().root.y).epsilon(0.01));
            float high = -1e9f, lowest = 1e9f;
            for (const Pose& p : m.frames) {
                high = std::max(high, p.root.y);
                lowest = std::min(lowest, rig::lowestSole(m.skeleton, p));
            }
            CHECK(high - floorY < 1.0f);       // walking height over the lower floor, no climb back
            CHECK(lowest > floorY - 0.01f);    // nothing sinks through it
            CHECK(lowest < floorY + 0.02f);    // and the feet stand on it
            const vec3 travel = m.frames.back().root - m.frames.front().root;
            CHECK(std::hypot(travel.x, travel.z) > 1.5f);  // still a walk
        }
    }
}

// The side is kept when no segment has the asked direction: "raise up the left hand" (direction up,
// which no captured raise is labelled with) played the right-hand raises, the free right wrist
// rising ~1 m, because the fallback dropped the side with the direction.
TEST_CASE("mocap raise_arm keeps the side when the data lacks the direction") {
    auto committed = committedModel();
    if (!committed) return;
    mocap::MocapModel& mm = *committed;
    for (Side side : {Side::Left, Side::Right}) {
        for (std::optional<Direction> dir : {std::optional<Direction>{}, std::optional<Direction>{Direction::Up}}) {
            ActionSpec s = spec("raise_arm", dir);
            s.params.side = side;
            for (uint32_t seed : {1u, 2u, 3u}) {
                CAPTURE(seed);
                CAPTURE(static_cast<int>(side));
                CAPTURE(dir.has_value());
                auto out = gen(mm, s, {}, seed);
                REQUIRE(out);
                const Motion& m = out->motion;
                const int work = side == Side::Left ? LeftWrist : RightWrist, free = side == Side::Left ? RightWrist : LeftWrist;
                const auto p0 = jointPositions(m.skeleton, m.frames.front());
                float riseWork = 0.0f, riseFree = 0.0f;
                for (const Pose& p : m.frames) {
                    const auto j = jointPositions(m.skeleton, p);
                    riseWork = std::max(riseWork, j[work].y - p0[work].y);
                    riseFree = std::max(riseFree, j[free].y - p0[free].y);
                }
                CHECK(riseWork > 0.5f);   // the asked hand goes up (above the head in the capture)
                CHECK(riseFree < 0.1f);   // the other one does not
            }
        }
    }
}
