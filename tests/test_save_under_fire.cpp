// Save under fire (issue 16): a forked child saves and autosaves a project in a tight loop
// through EditorState (File > Save and the autosave path), and the parent SIGKILLs it at random
// moments, many times. After every kill the project and the autosave are each exactly one of the
// versions the child writes (never empty, truncated or mixed) and load; a temporary file left by
// the kill is never what open/recover read, and the next save removes it.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/timeline/commands.h"
#include "core/timeline/project_json.h"
#include "support.h"
#include "ui/editor_state.h"

using namespace mar;
using namespace mar::timeline;

namespace {

constexpr int kVersions = 4;

// Version k: a few hundred clips (a file of ~100 KB, so a kill often lands inside a write).
Document version(int k) {
    Document d;
    d.name = "fire " + std::to_string(k);
    for (int l = 0; l < 4; ++l) {
        const LaneId lane = addLane(d, "lane " + std::to_string(l)).id;
        for (int c = 0; c < 60 + 20 * k; ++c) addClip(d, lane, c * 2.0, 1.5, "walk forward then wave " + std::to_string(k * 1000 + c));
    }
    return d;
}

// What the child's document is after its one edit of version k (the edit makes it dirty, so the
// autosave writes it too).
Document edited(int k) {
    Document d = version(k);
    History h(d);
    REQUIRE(h.execute(setPrompt(d.clips.front().id, "edited " + std::to_string(k))));
    return d;
}

std::string readAll(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

ui::EditorOptions childOptions(const std::filesystem::path& dir) {
    ui::EditorOptions opt;
    opt.autosave = true;
    opt.autosaveInterval = 0.0;
    opt.stateDir = dir / "state";
    return opt;
}

// Saves and autosaves forever; writes one byte to `ready` after the first round so the parent's
// kills land inside the loop, not in the start-up.
[[noreturn]] void childLoop(const std::filesystem::path& dir, const std::filesystem::path& project, int first, int ready) {
    alarm(60);  // never outlives a parent that failed to kill it
    ui::EditorState st(childOptions(dir));
    std::vector<Document> docs;
    for (int k = 0; k < kVersions; ++k) docs.push_back(version(k));
    for (int k = first, round = 0;; k = (k + 1) % kVersions, ++round) {
        st.replaceDocument(docs[static_cast<size_t>(k)], project);
        st.execute(setPrompt(st.doc.clips.front().id, "edited " + std::to_string(k)));
        st.update(0.0);  // autosave (dirty, interval 0)
        st.save(project);
        if (round == 0 && (::write(ready, "r", 1) != 1 || ::close(ready) != 0)) _exit(2);
    }
}

size_t countTemps(const std::filesystem::path& dir, const std::string& prefix) {
    size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().filename().string().rfind(prefix + ".tmp-", 0) == 0) ++n;
    return n;
}

}  // namespace

TEST_CASE("save under fire: SIGKILL during save and autosave leaves the old or the new version") {
    const auto dir = test::outputDir() / "save_fire";
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    std::filesystem::create_directories(dir / "state");
    const auto project = dir / "project.json";
    const auto autosave = dir / "state" / ui::EditorState::autosaveName(project);

    std::set<std::string> valid;
    for (int k = 0; k < kVersions; ++k) valid.insert(projectToJson(edited(k)));
    REQUIRE(valid.size() == kVersions);
    REQUIRE(saveProject(edited(0), project));

    std::mt19937 rng(16);
    const int kills = 50;
    int interruptedProject = 0, interruptedAutosave = 0;
    std::set<std::string> seen;  // versions found after a kill
    for (int i = 0; i < kills; ++i) {
        int fds[2];
        REQUIRE(::pipe(fds) == 0);
        const pid_t pid = fork();
        REQUIRE(pid >= 0);
        if (pid == 0) {
            ::close(fds[0]);
            childLoop(dir, project, i % kVersions, fds[1]);
        }
        ::close(fds[1]);
        char byte = 0;
        const bool started = ::read(fds[0], &byte, 1) == 1;
        ::close(fds[0]);
        if (!started) kill(pid, SIGKILL);
        REQUIRE_MESSAGE(started, "the saving child died before its first save");
        // Where the kill lands varies from run to run; every landing must leave a valid file.
        std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, 30000)(rng)));
        REQUIRE(kill(pid, SIGKILL) == 0);
        int wstatus = 0;
        REQUIRE(waitpid(pid, &wstatus, 0) == pid);
        CHECK(WIFSIGNALED(wstatus));

        CAPTURE(i);
        const std::string text = readAll(project);
        REQUIRE_MESSAGE(valid.count(text) == 1, "project file is not one whole version (" << text.size() << " bytes)");
        auto loaded = loadProject(project);
        REQUIRE_MESSAGE(loaded, loaded.message());
        if (std::filesystem::exists(autosave)) {
            REQUIRE(valid.count(readAll(autosave)) == 1);
            REQUIRE(loadProject(autosave));
        }
        seen.insert(text);
        interruptedProject += countTemps(dir, "project.json") > 0;
        interruptedAutosave += countTemps(dir / "state", autosave.filename().string()) > 0;
    }

    // The editor opens the project and recovers the autosave, never a temporary beside them.
    {
        ui::EditorState st(childOptions(dir));
        REQUIRE(st.open(project));
        CHECK(valid.count(projectToJson(st.doc)) == 1);
        if (st.recoveryAvailable()) {
            REQUIRE(st.recover());
            CHECK(valid.count(projectToJson(st.doc)) == 1);
        }
        // A save after the crashes clears the temporaries the killed writers left.
        REQUIRE(st.save(project));
    }
    CHECK(countTemps(dir, "project.json") == 0);
    std::printf("save under fire: %d kills, %zu of %d versions seen after a kill, a temporary left beside the project after %d kills, "
                "beside the autosave after %d\n",
                kills, seen.size(), kVersions, interruptedProject, interruptedAutosave);
}
