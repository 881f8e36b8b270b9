// Motion JSON: every malformed or inconsistent document is rejected with a message naming the
// field; a motion survives JSON and file round trips with the same joint positions.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "core/io/motion_json.h"
#include "core/motion/kinematics.h"
#include "support.h"

using namespace mar;
using nlohmann::json;

namespace {

quat randomQuat(std::mt19937& rng) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    return normalizeSafe(quat(n(rng), n(rng), n(rng), n(rng)));
}

Motion randomMotion(int frames, unsigned seed, bool contacts = true) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    Motion m;
    for (int f = 0; f < frames; ++f) {
        Pose p;
        p.root = vec3(0.3f * f * u(rng), 0.9f + 0.05f * u(rng), 0.04f * f);
        for (int j = 0; j < kNumJoints; ++j) p.rot[j] = randomQuat(rng);
        m.frames.push_back(p);
        if (contacts) m.contacts.push_back({u(rng) > 0.0f, u(rng) > 0.0f});
    }
    return m;
}

json validDoc(int frames = 3) { return json::parse(motionToJson(randomMotion(frames, 7))); }

std::string errorOf(const json& doc) {
    Result<Motion> r = motionFromJson(doc.dump());
    return r ? std::string() : r.message();
}

bool contains(const std::string& s, const char* what) { return s.find(what) != std::string::npos; }

float maxPositionError(const Motion& a, const Motion& b) {
    float worst = 0.0f;
    for (int f = 0; f < a.numFrames(); ++f) {
        JointPositions pa = jointPositions(a.skeleton, a.frames[f]);
        JointPositions pb = jointPositions(b.skeleton, b.frames[f]);
        for (int j = 0; j < kNumJoints; ++j) worst = std::max(worst, glm::length(pa[j] - pb[j]));
    }
    return worst;
}

}  // namespace

TEST_CASE("motion JSON: text that is not JSON is rejected with the byte position") {
    for (const char* bad : {"", "{", "hello", "[1,2", "{\"fps\": 30,}", "{\"fps\": 3O}", "\xff\xfe"}) {
        Result<Motion> r = motionFromJson(bad);
        CAPTURE(bad);
        CHECK(r.code() == Code::Parse);
        CHECK(contains(r.message(), "not valid JSON (byte"));
        CHECK(r.message().find('\n') == std::string::npos);
    }
    Result<Motion> r = motionFromJson("{\"fps\": 30, \"frames\": tru}");
    REQUIRE_FALSE(r);
    CHECK(contains(r.message(), "(byte 26)"));  // where "tru}" stops being a literal
}

TEST_CASE("motion JSON: deep nesting and wrong top-level types do not crash") {
    std::string deep(200000, '[');
    Result<Motion> r = motionFromJson(deep);
    CHECK(r.code() == Code::Parse);
    // Braces inside strings do not count.
    json doc = validDoc();
    doc["note"] = std::string(500, '[');
    CHECK(motionFromJson(doc.dump()));
    for (const char* top : {"[]", "3", "\"motion\"", "null", "true"}) {
        Result<Motion> t = motionFromJson(top);
        CHECK(t.code() == Code::Parse);
    }
}

TEST_CASE("motion JSON: missing required fields are named") {
    for (const char* field : {"fps", "joint_names", "frames", "root_translation", "rotations"}) {
        json doc = validDoc();
        doc.erase(field);
        std::string e = errorOf(doc);
        CAPTURE(field);
        CHECK(contains(e, "missing field"));
        CHECK(contains(e, field));
    }
    json doc = validDoc();
    doc.erase("rotations");
    CHECK(contains(errorOf(doc), "rotations are required"));
    doc.erase("positions");
    CHECK(contains(errorOf(doc), "missing field \"rotations\""));
}

TEST_CASE("motion JSON: wrong types name the field and index") {
    struct Case { const char* path; json value; const char* expect; };
    const Case cases[] = {
        {"/fps", "30", "fps: expected a number, got a string"},
        {"/fps", nullptr, "fps: expected a number, got null"},
        {"/fps", -30, "fps: must be in (0, 1000]"},
        {"/fps", 0, "fps: must be in (0, 1000]"},
        {"/joint_names", "pelvis", "joint_names: expected an array"},
        {"/joint_names/3", 3, "joint_names[3]: expected a string"},
        {"/parents/4", 2, "parents[4]: expected 1"},
        {"/parents/4", "1", "parents[4]: expected an integer"},
        {"/offsets/5", json::array({0, 1}), "offsets[5]: expected an array of 3 numbers"},
        {"/offsets/5/1", "NaN", "offsets[5][1]: expected a number, got a string"},
        {"/frames", 2.5, "frames: expected an integer frame count, got a fractional number"},
        {"/frames", "3", "frames: expected an integer"},
        {"/root_translation/1", json::array({0, 1, 2, 3}), "root_translation[1]: expected an array of 3 numbers"},
        {"/root_translation/2/0", nullptr, "root_translation[2][0]: expected a number, got null"},
        {"/rotations/1", json::array(), "rotations[1]: expected an array of 24 quaternions"},
        {"/rotations/2/7", json::array({0, 0, 1}), "rotations[2][7]: expected an array of 4 numbers [x,y,z,w]"},
        {"/rotations/2/7/3", "inf", "rotations[2][7][3]: expected a number, got a string"},
        {"/rotations/0/0/0", true, "rotations[0][0][0]: expected a number, got a boolean"},
        {"/contacts/1", json::array({true}), "contacts[1]: expected [left, right] booleans"},
        {"/contacts/1", json::array({1, 0}), "contacts[1]: expected [left, right] booleans"},
        {"/format", "other-format", "format: expected \"marionette-motion\""},
        {"/format_version", 99, "format_version: 99 is newer"},
        {"/format_version", 0, "format_version: 0 is not a valid version"},
        {"/format_version", "1", "format_version: expected an integer"},
    };
    for (const Case& c : cases) {
        json doc = validDoc();
        doc[json::json_pointer(c.path)] = c.value;
        std::string e = errorOf(doc);
        CAPTURE(c.path);
        CHECK_MESSAGE(contains(e, c.expect), e);
        CHECK(e.find('\n') == std::string::npos);
    }
}

TEST_CASE("motion JSON: frame counts, joint names and quaternions are checked") {
    SUBCASE("frame count mismatch") {
        json doc = validDoc(3);
        doc["frames"] = 4;
        CHECK(contains(errorOf(doc), "root_translation: has 3 entries, expected 4"));
        doc = validDoc(3);
        doc["rotations"].erase(2);
        CHECK(contains(errorOf(doc), "rotations: has 2 entries, expected 3"));
        doc = validDoc(3);
        doc["contacts"].erase(0);
        CHECK(contains(errorOf(doc), "contacts: has 2 entries"));
    }
    SUBCASE("zero, negative and huge frame counts") {
        json doc = validDoc(1);
        doc["frames"] = 0;
        doc["root_translation"] = json::array();
        doc["rotations"] = json::array();
        CHECK(contains(errorOf(doc), "motion has no frames"));
        doc["frames"] = -2;
        CHECK(contains(errorOf(doc), "negative frame count"));
        doc["frames"] = 20'000'000;
        CHECK(contains(errorOf(doc), "exceeds the limit"));
    }
    SUBCASE("joint names must be the SMPL names in SMPL order") {
        json doc = validDoc();
        std::swap(doc["joint_names"][1], doc["joint_names"][2]);
        CHECK(contains(errorOf(doc), "joint_names[1]: expected the SMPL joint \"left_hip\", got \"right_hip\""));
        doc = validDoc();
        doc["joint_names"].erase(23);
        CHECK(contains(errorOf(doc), "joint_names: has 23 entries, expected 24"));
        doc = validDoc();
        doc["joint_names"][0] = "Pelvis";
        CHECK(contains(errorOf(doc), "joint_names[0]"));
    }
    SUBCASE("numbers beyond float range") {
        std::string text = motionToJson(randomMotion(2, 3));
        size_t at = text.find("\"root_translation\":[[") + 21;
        text.insert(at, "1e39 ");
        text.erase(at + 5, text.find(',', at + 5) - (at + 5));
        Result<Motion> r = motionFromJson(text);
        CHECK(r.code() == Code::OutOfRange);
        CHECK(contains(r.message(), "root_translation[0][0]: number is out of range"));
        Result<Motion> overflow = motionFromJson("{\"fps\": 1e999}");
        CHECK(overflow.code() == Code::Parse);
        CHECK(contains(overflow.message(), "number overflow"));
        CHECK_FALSE(contains(overflow.message(), "json.exception"));
    }
    SUBCASE("quaternions: zero and far-from-unit rejected, small deviations renormalised") {
        json doc = validDoc();
        doc["rotations"][1][5] = json::array({0, 0, 0, 0});
        CHECK(contains(errorOf(doc), "rotations[1][5]: quaternion has zero length"));
        doc["rotations"][1][5] = json::array({0, 0, 0, 2});
        CHECK(contains(errorOf(doc), "rotations[1][5]: not a unit quaternion (norm 2"));
        doc["rotations"][1][5] = json::array({0, 0.6, 0, 0.84});  // norm 1.032
        Result<Motion> r = motionFromJson(doc.dump());
        REQUIRE(r);
        quat q = r->frames[1].rot[5];
        CHECK(glm::length(q) == doctest::Approx(1.0f).epsilon(1e-6));
        CHECK(q.y == doctest::Approx(0.6 / std::sqrt(0.36 + 0.84 * 0.84)));
    }
}

TEST_CASE("motion JSON: randomly corrupted documents fail cleanly or give valid motions") {
    const std::string text = motionToJson(randomMotion(3, 4));
    std::mt19937 rng(99);
    const std::string alphabet = "0123456789-+.eE[]{},:\" \ntrufalsn";
    int rejected = 0;
    for (int i = 0; i < 400; ++i) {
        std::string t = text;
        for (int k = 0; k < 1 + i % 4; ++k) t[rng() % t.size()] = alphabet[rng() % alphabet.size()];
        Result<Motion> r = motionFromJson(t);
        if (r) {
            CHECK(r->validate());
        } else {
            ++rejected;
            CHECK(r.message().find('\n') == std::string::npos);
        }
    }
    CHECK(rejected > 200);
}

TEST_CASE("motion JSON: unknown fields are ignored; optional fields may be absent") {
    json doc = validDoc();
    doc["generator"] = {{"name", "other tool"}, {"version", 3}};
    doc["extra"] = json::array({1, 2, 3});
    CHECK(motionFromJson(doc.dump()));
    doc.erase("offsets");
    doc.erase("parents");
    doc.erase("format");
    doc.erase("format_version");
    doc.erase("contacts");
    doc.erase("positions");
    Result<Motion> r = motionFromJson(doc.dump());
    REQUIRE(r);
    CHECK(r->skeleton == defaultSkeleton());
    CHECK_FALSE(r->hasContacts());
}

TEST_CASE("motion JSON: round trip keeps joint positions, skeleton, fps and contacts") {
    Motion m = randomMotion(40, 11);
    m.fps = 24.0f;
    // A non-default skeleton must survive too.
    for (int j = 0; j < kNumJoints; ++j) m.skeleton.offsets[j] *= 1.1f;
    for (int indent : {-1, 0, 2}) {
        std::string text = motionToJson(m, indent);
        Result<Motion> r = motionFromJson(text);
        REQUIRE_MESSAGE(r, r.message());
        CHECK(r->fps == m.fps);
        CHECK(r->numFrames() == m.numFrames());
        CHECK(r->skeleton == m.skeleton);
        CHECK(r->contacts == m.contacts);
        CHECK(maxPositionError(m, *r) < 1e-5f);
        // The positions field is what a tool reads: world FK positions in metres.
        json doc = json::parse(text);
        CHECK(doc["joint_names"][15] == "head");
        CHECK(doc["parents"][15] == 12);
        JointPositions pos = jointPositions(m.skeleton, m.frames[17]);
        for (int j = 0; j < kNumJoints; ++j)
            for (int a = 0; a < 3; ++a) CHECK(doc["positions"][17][j][a].get<float>() == doctest::Approx(pos[j][a]).epsilon(1e-6));
        CHECK(doc["rotations"][3][4][3].get<float>() == m.frames[3].rot[4].w);  // x,y,z,w order
        CHECK(doc["rotations"][3][4][0].get<float>() == m.frames[3].rot[4].x);
    }
    Motion noContacts = randomMotion(2, 5, false);
    CHECK(json::parse(motionToJson(noContacts)).contains("contacts") == false);
}

TEST_CASE("motion JSON: files are written atomically and read back") {
    auto dir = test::outputDir() / "motion_json";
    std::filesystem::create_directories(dir);
    auto path = dir / "walk.json";
    Motion m = randomMotion(10, 21);
    REQUIRE(writeMotionJson(m, path, 1));
    Motion m2 = randomMotion(12, 22);
    REQUIRE(writeMotionJson(m2, path));  // overwrite
    Result<Motion> r = readMotionJson(path);
    REQUIRE_MESSAGE(r, r.message());
    CHECK(r->numFrames() == 12);
    CHECK(maxPositionError(m2, *r) < 1e-5f);
    for (const auto& e : std::filesystem::directory_iterator(dir))
        CHECK_MESSAGE(e.path().filename().string().find(".tmp") == std::string::npos, e.path().string());

    Status bad = writeMotionJson(m, dir / "no_such_folder" / "x.json");
    CHECK(bad.code() == Code::Io);
    CHECK(contains(bad.message(), "no_such_folder"));
    Motion empty;
    CHECK(writeMotionJson(empty, dir / "empty.json").code() == Code::InvalidArgument);
    CHECK_FALSE(std::filesystem::exists(dir / "empty.json"));

    Result<Motion> missing = readMotionJson(dir / "missing.json");
    CHECK(missing.code() == Code::Io);
    CHECK(contains(missing.message(), "missing.json"));
    {
        std::ofstream(dir / "broken.json") << "{\"fps\": 30, \"frames\": ";
    }
    Result<Motion> broken = readMotionJson(dir / "broken.json");
    CHECK(broken.code() == Code::Parse);
    CHECK(contains(broken.message(), "broken.json: motion JSON is not valid JSON"));
}
