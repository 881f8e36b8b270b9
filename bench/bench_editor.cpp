// `marionette bench --editor`: the whole editor driven headlessly (ui/editor_harness.h) on
// OSMesa with a 4-lane, 60 s project. Prints figures; never fails because of a figure.
#include "bench/bench_editor.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "ui/editor_harness.h"

namespace mar::app {

using timeline::LaneId;
using ui::EditorHarness;
using ui::EditorState;
using ui::TimelineView;

namespace {

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    size_t i = static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
    return v[std::min(i, v.size() - 1)];
}

timeline::Document benchDocument() {
    timeline::Document d;
    d.name = "bench 4 lanes 60 s";
    const char* body[] = {"walk forward", "turn left", "jog in place", "sit down", "stand up", "walk backwards",
                          "jump", "squat", "walk to the right", "stand still", "kick with the left leg", "walk forward slowly"};
    const char* arms[] = {"wave with the right hand", "clap", "raise both arms", "point forward with the left hand"};
    const char* head[] = {"look left", "nod", "look up", "shake the head"};
    const char* spine[] = {"bend forward", "lean to the left", "twist the torso", "stretch"};
    LaneId l0 = timeline::addLane(d, "Body").id, l1 = timeline::addLane(d, "Arms").id;
    LaneId l2 = timeline::addLane(d, "Head").id, l3 = timeline::addLane(d, "Spine").id;
    for (int i = 0; i < 12; ++i) timeline::addClip(d, l0, i * 5.0, 5.0, body[i]);
    for (int i = 0; i < 8; ++i) timeline::addClip(d, l1, i * 7.5 + 1.0, 3.0, arms[i % 4]);
    for (int i = 0; i < 6; ++i) timeline::addClip(d, l2, i * 10.0 + 4.0, 2.5, head[i % 4]);
    for (int i = 0; i < 5; ++i) timeline::addClip(d, l3, i * 12.0 + 6.0, 3.0, spine[i % 4]);
    return d;
}

}  // namespace

int runEditorBench() {
    EditorHarness h(1280, 720, EditorHarness::defaultOptions(), render::Backend::OSMesa);
    if (!h.status()) {
        std::fprintf(stderr, "marionette: bench --editor: no OSMesa context: %s\n", h.status().message().c_str());
        return 1;
    }
    EditorState& st = h.state();
    auto t0 = std::chrono::steady_clock::now();
    st.replaceDocument(benchDocument(), {});
    if (!h.waitForComposition(600.0)) {
        std::fprintf(stderr, "marionette: bench --editor: composition timed out\n");
        return 1;
    }
    double cold = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("editor bench: 1280x720, %zu lanes, %zu clips, %.1f s (OSMesa)\n", st.doc.lanes.size(), st.doc.clips.size(), st.duration());
    std::printf("  first composition (cold, incl. UI frames): %.0f ms\n", cold * 1000.0);

    st.select(st.doc.clips[3].id, false);
    st.playing = true;
    h.frame(10);
    std::vector<double> times;
    for (int i = 0; i < 120; ++i) {
        h.frame();
        times.push_back(h.frameSeconds());
    }
    std::printf("  UI frame (playing, full editor, interactive half-res 3D view): median %.1f ms, p95 %.1f ms over %zu frames\n",
                percentile(times, 0.5) * 1000.0, percentile(times, 0.95) * 1000.0, times.size());
    st.view.fullQualityPlayback = true;
    h.frame(3);
    times.clear();
    for (int i = 0; i < 40; ++i) {
        h.frame();
        times.push_back(h.frameSeconds());
    }
    st.view.fullQualityPlayback = false;
    std::printf("  UI frame (playing, full-resolution 3D view): median %.1f ms, p95 %.1f ms over %zu frames\n",
                percentile(times, 0.5) * 1000.0, percentile(times, 0.95) * 1000.0, times.size());
    st.playing = false;
    h.frame(3);

    // Idle: the window host's policy (ui/editor_app.cpp runEditor) draws only while
    // wantsFrames(), else it sleeps in glfwWaitEventsTimeout(0.5); the sleep stands in for it.
    {
        auto cpu = [] {
            rusage r{};
            getrusage(RUSAGE_SELF, &r);
            return static_cast<double>(r.ru_utime.tv_sec + r.ru_stime.tv_sec) + 1e-6 * static_cast<double>(r.ru_utime.tv_usec + r.ru_stime.tv_usec);
        };
        const double c0 = cpu();
        auto w0 = std::chrono::steady_clock::now();
        int drawn = 0;
        while (std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count() < 3.0) {
            if (h.app().wantsFrames()) {
                h.frame();
                ++drawn;
            } else {
                std::this_thread::sleep_for(std::chrono::milliseconds(500));
            }
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        std::printf("  idle (nothing playing or composing): %.1f%% CPU, %d frames drawn in %.1f s\n", 100.0 * (cpu() - c0) / wall, drawn, wall);
    }

    // Typing a prompt into a new clip -> motion on screen. Lane 4 has a gap at 0..6 s.
    std::vector<double> lat;
    for (int rep = 0; rep < 3; ++rep) {
        TimelineView& tv = h.timeline();
        tv.scrollSeconds = 0;
        tv.pixelsPerSecond = 60;
        h.frame();
        float x = tv.xAt(0.5 + rep * 1.6), y = tv.laneCenterY(3);
        h.doubleClick(x, y);
        const char* prompts[] = {"raise the right arm", "bow", "look right"};
        h.type(prompts[rep]);
        auto k0 = std::chrono::steady_clock::now();
        h.key(GLFW_KEY_ENTER);
        h.waitForComposition(120.0);
        lat.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - k0).count());
        h.frame();
    }
    std::printf("  prompt typed -> motion shown: median %.0f ms (3 runs: %.0f, %.0f, %.0f ms)\n", percentile(lat, 0.5) * 1000.0,
                lat[0] * 1000.0, lat[1] * 1000.0, lat[2] * 1000.0);
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf("  peak memory (RSS): %.0f MiB\n", static_cast<double>(ru.ru_maxrss) / 1024.0);
    return 0;
}

int runEditorMemory(timeline::Document doc) {
    EditorHarness h(1280, 720, EditorHarness::defaultOptions(), render::Backend::OSMesa);
    if (!h.status()) {
        std::fprintf(stderr, "marionette: bench --editor-memory: no OSMesa context: %s\n", h.status().message().c_str());
        return 1;
    }
    EditorState& st = h.state();
    auto t0 = std::chrono::steady_clock::now();
    st.replaceDocument(std::move(doc), {});
    if (!h.waitForComposition(600.0)) {
        std::fprintf(stderr, "marionette: bench --editor-memory: composition timed out\n");
        return 1;
    }
    double cold = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    st.select(st.doc.clips[st.doc.clips.size() / 2].id, false);
    st.playing = true;
    h.frame(60);
    st.playing = false;
    h.frame(2);
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf("editor with %zu clips on %zu lanes, %.0f s: composed in %.0f ms, peak memory (RSS) %.0f MiB\n", st.doc.clips.size(),
                st.doc.lanes.size(), st.duration(), cold * 1000.0, static_cast<double>(ru.ru_maxrss) / 1024.0);
    return 0;
}

}  // namespace mar::app
