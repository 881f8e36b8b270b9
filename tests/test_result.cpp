// Status / Result error codes: the code survives construction, copying into Result and the
// "file: message" wrapping of the loaders, so callers can branch on it instead of the wording.
#include <doctest/doctest.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "core/format/npz.h"
#include "core/io/bvh.h"
#include "core/io/gltf_import.h"
#include "core/io/motion_file.h"
#include "core/io/motion_json.h"
#include "core/timeline/project_json.h"
#include "core/timeline/stmc_text.h"
#include "core/util/file_io.h"
#include "core/util/result.h"
#include "support.h"

using namespace mar;

namespace {
Motion twoFrames() {
    Motion m;
    m.frames.resize(2);
    return m;
}
}  // namespace

TEST_CASE("status: codes and messages") {
    Status ok = Status::ok();
    CHECK(ok.isOk());
    CHECK(ok.code() == Code::Ok);

    Status io = Status::error(Code::Io, "cannot open x");
    CHECK_FALSE(io.isOk());
    CHECK(io.code() == Code::Io);
    CHECK(io.message() == "cannot open x");

    // The message-only form still fails, with the unclassified code.
    Status plain = Status::error("something went wrong");
    CHECK_FALSE(plain);
    CHECK(plain.code() == Code::Failed);
    // An error built with Code::Ok must still be an error.
    Status notOk = Status::error(Code::Ok, "contradiction");
    CHECK_FALSE(notOk);
    CHECK(notOk.code() == Code::Failed);
}

TEST_CASE("result: code follows the value or the status") {
    Result<int> good = 3;
    CHECK(good.code() == Code::Ok);
    Result<int> bad = Result<int>::error(Code::OutOfRange, "fps must be in (0, 1000]");
    CHECK_FALSE(bad);
    CHECK(bad.code() == Code::OutOfRange);
    CHECK(bad.status().code() == Code::OutOfRange);
    Result<int> fromStatus = Status::error(Code::NotFound, "unknown action 'x'");
    CHECK(fromStatus.code() == Code::NotFound);
    CHECK(Result<int>::error("plain").code() == Code::Failed);
    // A Result built from an ok Status holds no value: it must not report Ok.
    Result<int> empty = Status::ok();
    CHECK_FALSE(empty);
    CHECK(empty.code() == Code::Failed);
}

TEST_CASE("result: every code has its own name") {
    const std::vector<Code> all = {Code::Ok,          Code::Failed, Code::InvalidArgument, Code::OutOfRange,
                                   Code::NotFound,    Code::Unsupported, Code::Parse,       Code::Corrupt,
                                   Code::Io,          Code::Internal};
    std::set<std::string> names;
    for (Code c : all) names.insert(codeName(c));
    CHECK(names.size() == all.size());
    CHECK(std::string(codeName(Code::OutOfRange)) == "out_of_range");
}

TEST_CASE("result: loaders report the kind of failure") {
    const auto dir = test::outputDir() / "result_codes";
    std::filesystem::create_directories(dir);

    // File system.
    CHECK(readFileText(dir / "missing.txt", 1000).code() == Code::Io);
    CHECK(readMotionFile(dir / "missing.json").code() == Code::Io);
    CHECK(readMotionJson(dir / "missing.json").code() == Code::Io);
    CHECK(timeline::loadProject(dir).code() == Code::Io);  // a folder
    CHECK(writeMotionJson(twoFrames(), dir / "no_such_folder" / "m.json").code() == Code::Io);

    // Unknown formats.
    CHECK(readMotionFile(dir).code() == Code::Io);  // a folder, not a motion file
    CHECK(writeMotionFile(twoFrames(), dir / "m.xyz").code() == Code::Unsupported);

    // Text that does not follow its grammar; the "file: " prefix keeps the code.
    CHECK(motionFromJson("{").code() == Code::Parse);
    CHECK(motionFromJson("[]").code() == Code::Parse);
    CHECK(parseBvh("HIERARCHY\nROOT").code() == Code::Parse);
    CHECK(timeline::projectFromJson("{").code() == Code::Parse);
    CHECK(timeline::importStmc("").code() == Code::Parse);
    const auto bad = dir / "bad.bvh";
    REQUIRE(writeFileAtomic(bad, "HIERARCHY\nROOT pelvis\n{"));
    Result<Motion> fromFile = readBvh(bad);
    CHECK(fromFile.code() == Code::Parse);
    CHECK(fromFile.message().rfind("bad.bvh: ", 0) == 0);

    // Numbers out of range.
    CHECK(timeline::importStmc("a # 0 # 1\n", nullptr, 2).code() == Code::OutOfRange);
    BvhExportOptions scale;
    scale.unitScale = -1.0f;
    CHECK(scale.validate().code() == Code::OutOfRange);

    // Binary data that is not what it claims.
    const std::vector<uint8_t> junk = {'P', 'K', 0, 0, 1, 2, 3};
    CHECK(readNpzFromMemory(junk).code() == Code::Corrupt);
    CHECK(parseNpy(junk).code() == Code::Corrupt);
    const std::vector<uint8_t> glb = {'g', 'l', 'T', 'F', 2, 0, 0, 0};
    CHECK(readGlbFromMemory(glb).code() == Code::Corrupt);
}
