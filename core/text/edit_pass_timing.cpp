// Windows inside the clause ("at the end", "the second time"), speed phrases ("half the speed"), holds.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "core/plan/catalog.h"
#include "core/text/edit_distance.h"
#include "core/text/edit_internal.h"
#include "core/text/numbers.h"
#include "core/text/tokenizer.h"

namespace mar::text::edit {

// Windows inside the clause: "at the end", "the second time", "first".
void Analyzer::windowsPass() {
    for (size_t p = 0; p < idx.size(); ++p) {
        T& x = at(p);
        if (x.used && x.role != "window") continue;
        if (auto w = E.windows.find(x.key); w != E.windows.end()) {
            setWindow(w->second, x.surface);
            mark(p, "window", w->second);
            continue;
        }
        // The prompt parser merges "second time" into one word.
        if (auto sp = x.key.find(' '); sp != std::string::npos && E.ordinals.count(x.key.substr(0, sp)) && E.repeatUnits.count(x.key.substr(sp + 1))) {
            int n = E.ordinals.at(x.key.substr(0, sp));
            TimeWindow w;
            w.kind = n == -1 ? TimeWindow::Kind::End : TimeWindow::Kind::Occurrence;
            if (n == -1) w.from = 0.67f;
            w.occurrence = n;
            w.words = x.surface;
            window = w;
            windowSet = true;
            mark(p, "window", "occurrence");
            continue;
        }
        if (auto o = E.ordinals.find(x.key); o != E.ordinals.end()) {
            size_t q = p + 1;
            bool article = p > 0;  // "the second jump", "do second bow"; a leading "first" is a start
            if (valid(static_cast<long>(q)) && (E.repeatUnits.count(key(q)) || E.strideNouns.count(key(q)) || (!at(q).action.empty() && article) || key(q) == "one")) {
                TimeWindow w;
                w.kind = TimeWindow::Kind::Occurrence;
                w.occurrence = o->second;
                w.words = x.surface + " " + at(q).surface;
                if (o->second == -1) {
                    w.kind = TimeWindow::Kind::End;
                    w.from = 0.67f;
                }
                if (!at(q).action.empty()) w.during = at(q).action;
                window = w;
                windowSet = true;
                mark(p, "window", "occurrence");
                if (at(q).action.empty()) mark(q, "window", "occurrence");
                continue;
            }
            if (x.key == "first" && p == 0) {
                setWindow("start", x.surface);
                mark(p, "window", "start");
            }
            if ((x.key == "last" || x.key == "final") && p + 1 == idx.size()) {
                setWindow("end", x.surface);
                mark(p, "window", "end");
            }
        }
        // "start with/by X", "begin by", "end with", "finish by".
        std::string vc = verbClassOf(p);
        if ((vc == "start" || vc == "end") && valid(static_cast<long>(p) + 1) && is(p + 1, {"with", "by", "from", "in", "on"})) {
            setWindow(vc == "start" ? "start" : "end", x.surface + " " + at(p + 1).surface);
            mark(p, "window", vc);
            mark(p + 1, "window", vc);
        }
    }
}

// "half the speed", "double the tempo", "at twice the pace".
void Analyzer::speedPhrasesPass() {
    for (size_t p = 0; p < idx.size(); ++p) {
        if (!E.speedNouns.count(key(p)) || at(p).used) continue;
        for (long q = static_cast<long>(p) - 1; q >= 0 && q >= static_cast<long>(p) - 3; --q) {
            const std::string& k = key(static_cast<size_t>(q));
            if (k == "half" || k == "double" || k == "twice") {
                bool faster = k != "half";
                EditOperator& o = emit(EditOp::Speed, faster ? "faster" : "slower", p, false);
                o.magnitude.factor = faster ? 2.0f : 0.5f;
                if (std::find(o.words.begin(), o.words.end(), at(static_cast<size_t>(q)).surface) == o.words.end())
                    o.words.insert(o.words.begin(), at(static_cast<size_t>(q)).surface);
                mark(static_cast<size_t>(q), "magnitude", faster ? "x2" : "x0.5");
                break;
            }
            if (!gapWords().count(k)) break;
        }
    }
}

// Hold / pause words that named no other operator ("hold it", "pause in the middle").
void Analyzer::holdsPass() {
    for (size_t p : holdCandidates) {
        if (at(p).used) continue;
        std::string d = E.cues.at(key(p)).second;
        bool otherOps = ops.size() > before;
        if (d == "hold" && otherOps) {
            mark(p, "filler", "light verb");
            continue;
        }
        EditOperator& o = emit(EditOp::Timing, d, p, true);
        scoped(o, "", -1, "");
    }
}

}  // namespace mar::text::edit
