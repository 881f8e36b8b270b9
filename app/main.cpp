#include <malloc.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "app/cmd_edit.h"
#include "app/cmd_editor.h"
#include "app/cmd_metrics.h"
#include "app/cmd_parse.h"
#include "app/cmd_validate.h"
#include "app/commands.h"
#include "bench/bench_goals.h"
#include "core/models/builtin.h"

namespace mar::app {
int fail(const std::string& msg) {
    std::fprintf(stderr, "marionette: %s\n", msg.c_str());
    return 1;
}
int cmdLibrary(const ArgList& args);            // app/cmd_library.cpp
int cmdBenchMocapSearch(const ArgList& args);   // bench/bench_mocap.cpp
}  // namespace mar::app

namespace {
// For `marionette bench`, which starts commands as children and cannot read their own peak:
// this process's VmHWM, or a waited-for child's peak when that is larger.
std::string gPeakFile;
void writePeak() {
    long kib = 0;
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
        if (line.rfind("VmHWM:", 0) == 0) kib = std::atol(line.c_str() + 6);
    rusage ru{};
    if (getrusage(RUSAGE_CHILDREN, &ru) == 0) kib = std::max(kib, ru.ru_maxrss);
    if (kib > 0) std::ofstream(gPeakFile) << kib << "\n";
}

#if defined(__GLIBC__)
// The heap (brk) in 32 MiB steps marked for transparent huge pages. On this VM a 4 KiB page fault
// costs ~14 us, and a contact sheet's heap (the motion's JSON tree, the mannequin, the skinned
// vertices) was ~600 of them; 2 MiB pages take a few. The heap is grown once here and the range
// advised: a later growth is a new mapping without the advice, and pages never touched cost nothing.
void hugePageHeap() {
    constexpr uintptr_t kHuge = uintptr_t(2) << 20;
    constexpr size_t kPad = size_t(32) << 20;
    mallopt(M_TOP_PAD, static_cast<int>(kPad));
    const auto before = reinterpret_cast<uintptr_t>(sbrk(0));
    void* volatile block = malloc(size_t(1) << 20);  // more than the top chunk holds: the heap grows by it and the pad
    free(block);  // (volatile: the compiler would drop a malloc/free pair)
    const auto after = reinterpret_cast<uintptr_t>(sbrk(0));
    mallopt(M_TOP_PAD, 128 << 10);  // glibc's default again
    const uintptr_t lo = (before + kHuge - 1) & ~(kHuge - 1), hi = after & ~(kHuge - 1);
    if (after > before && hi > lo) (void)madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);  // advice only
}
#endif
}  // namespace

int main(int argc, char** argv) {
    using namespace mar::app;
#if defined(__GLIBC__)
    // A compose frees and makes again vectors of ~1 MB (the frames). glibc raises its mmap and trim
    // thresholds only after freeing a large malloc'd block; the library now loads into its own
    // mapping, so nothing raised them, and every compose got fresh pages back from the kernel (page
    // faults were ~12 ms of a 60 s compose on this VM, against ~3 ms for the whole composition).
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
    hugePageHeap();
#endif
    if (const char* p = std::getenv(mar::app::kPeakFileEnv); p && *p) {
        gPeakFile = p;
        unsetenv(mar::app::kPeakFileEnv);  // this command's own children report through it
        std::atexit(writePeak);
    }
    ArgList args(argv + 1, argv + argc);
    // --library FILE.mdb (any command): the motion database of the "mocap" model.
    for (size_t i = 0; i + 1 < args.size(); ++i)
        if (args[i] == "--library") {
            mar::models::setLibraryPath(args[i + 1]);
            // A library the user named must load: falling back silently would hide a typo.
            if (args[i + 1] != "none" && (mar::models::defaultModels(), !mar::models::libraryNote().empty())) {
                std::fprintf(stderr, "marionette: --library %s: %s\n", args[i + 1].c_str(), mar::models::libraryNote().c_str());
                return 1;
            }
            args.erase(args.begin() + static_cast<long>(i), args.begin() + static_cast<long>(i) + 2);
            break;
        }
    if (!args.empty() && args[0].size() && args[0][0] != '-') {
        std::string cmd = args[0];
        ArgList rest(args.begin() + 1, args.end());
        if (cmd == "render") return cmdRender(rest);
        if (cmd == "editor") return cmdEditor(rest);
        if (cmd == "edit") return cmdEdit(rest);
        if (cmd == "export") return cmdExport(rest);
        if (cmd == "import") return cmdImport(rest);
        if (cmd == "generate") return cmdGenerate(rest);
        if (cmd == "parse") return cmdParse(rest);
        if (cmd == "metrics") return cmdMetrics(rest);
        if (cmd == "validate") return cmdValidate(rest);
        if (cmd == "bench" && std::find(rest.begin(), rest.end(), "--mocap-search") != rest.end()) return cmdBenchMocapSearch(rest);
        if (cmd == "bench") return cmdBench(rest);
        if (cmd == "library") return cmdLibrary(rest);
        return fail("unknown command '" + cmd + "' (see marionette --help)");
    }
    return cmdMain(args);
}
