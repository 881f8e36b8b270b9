// [SECTION] index: edit vocabulary · words (prompt analysis + alignment) · phrases · clauses ·
// clause analysis (cues, parts, windows, negation, contrast) · program assembly · output.
#include "core/text/edit_parser.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "core/plan/catalog.h"
#include "core/text/analysis_output.h"
#include "core/text/edit_internal.h"
#include "core/text/edit_distance.h"
#include "core/text/numbers.h"
#include "core/text/prompt_parser.h"
#include "core/text/tokenizer.h"
#include "core/text/vocabulary.h"
#include "core/util/embedded_assets.h"

namespace mar {


const char* windowKindName(TimeWindow::Kind k) {
    switch (k) {
        case TimeWindow::Kind::Whole: return "whole";
        case TimeWindow::Kind::Start: return "start";
        case TimeWindow::Kind::End: return "end";
        case TimeWindow::Kind::Middle: return "middle";
        case TimeWindow::Kind::Occurrence: return "occurrence";
        case TimeWindow::Kind::During: return "during";
    }
    return "?";
}

namespace text {
namespace edit {

using json = nlohmann::json;



// ---------------------------------------------------------------------------------------------
// [SECTION] program assembly
// ---------------------------------------------------------------------------------------------

TimeWindow windowFromClause(Ctx& c, const Clause& cl) {
    TimeWindow w;
    std::string action;
    std::string words;
    for (int g : cl.windowToks) {
        T& y = c.t[static_cast<size_t>(g)];
        words += (words.empty() ? "" : " ") + y.surface;
        if (action.empty() && !y.action.empty() && !y.comboPart) action = y.action;
    }
    w.words = words;
    if (cl.windowIntro == "before" && (words == "the end" || words == "end" || words == "in_the_end")) return w;  // "until the end"
    if (action.empty()) {
        // "when you reach the top": no action to locate; the whole clip.
        if (words.find("end") != std::string::npos) {
            w.kind = TimeWindow::Kind::End;
            w.from = 0.67f;
        }
        return w;
    }
    w.kind = TimeWindow::Kind::During;
    w.during = cl.windowIntro == "during" ? action : cl.windowIntro + " " + action;
    return w;
}

// "instead of Y": Y's action is removed (what replaces it was added by the clause).
void suppressReplaced(Ctx& c, const Clause& cl, Analyzer& a, EditProgram& prog) {
    if (cl.replaced.empty() || a.replaceHandled) return;
    for (int g : cl.replaced) {
        T& y = c.t[static_cast<size_t>(g)];
        if (y.action.empty() || y.action == "idle" || y.comboPart || !y.anchor) continue;
        if (a.wordVerbClassOf(y) == "move") continue;  // "instead of moving hands haphazardly"
        EditOperator o;
        o.op = EditOp::Suppress;
        o.detail = SuppressKind::Action;
        ActionSpec s;
        s.action = y.action;
        for (const auto& step : c.steps)
            for (const auto& sp : step)
                if (sp.action == y.action && std::find(sp.words.begin(), sp.words.end(), y.surface) != sp.words.end()) s = sp;
        if (s.words.empty()) {
            s.words = {y.surface};
            if (const ActionInfo* info = actionCatalog().find(y.action)) s.parts = actionCatalog().partsFor(*info, std::nullopt);
        }
        o.action = s;
        o.words = {"instead of", y.surface};
        o.magnitude.factor = 1.0f;
        if (a.windowSet) o.window = a.window;
        y.role = "action";
        y.detail = y.action + " (replaced)";
        y.used = true;
        prog.ops.push_back(o);
        break;
    }
}

// Every word's final role (fillers, unused words, "not understood") and the program's unused list and notes.
void finishWords(Ctx& c, EditAnalysis& out) {
    EditProgram& prog = out.program;
    const EditVocab& E = c.E;
    bool empty = std::none_of(c.t.begin(), c.t.end(), [](const T& x) { return !x.brk; });
    std::set<std::string> seen;
    for (auto& x : c.t) {
        if (x.brk) continue;
        if (!x.used || x.role == "unused") {
            bool filler = c.V.fillers.count(x.lemma) || E.fillers.count(x.key) || gapWords().count(x.key) || c.V.gapWords.count(x.lemma) ||
                          (x.lemma == "#" && false);
            if (x.role == "connective" || x.role == "window") {
            } else if (filler && prog.understood) {
                x.role = "filler";
                x.detail = c.V.fillers.count(x.lemma) ? c.V.fillers.at(x.lemma) : "edit filler";
            } else if (!prog.understood && (filler || x.role == "negation")) {
                x.role = "filler";
            } else {
                x.role = "unused";
                if (x.detail.empty()) x.detail = x.known ? "no meaning here" : "unknown word";
            }
        }
        if (!prog.understood && x.role != "filler" && x.role != "connective") {
            x.role = "unused";
            x.detail = "not understood";
        }
        if (x.role == "unused" && seen.insert(x.surface).second) prog.unused.push_back(x.surface);
        EditWordInfo wi;
        wi.word = x.surface;
        wi.role = x.role;
        wi.detail = x.detail;
        wi.corrected = x.corrected;
        out.words.push_back(wi);
    }
    if (empty) c.note("empty edit");
    else if (!prog.understood) c.note("edit not understood: no operator recognised (the clip stays as it is)");
}

EditAnalysis analyze(std::string_view text) {
    EditAnalysis out;
    EditProgram& prog = out.program;
    prog.input = std::string(text);
    const EditVocab& E = editVocab();
    Ctx c{vocabulary(), E, {}, {}, {}};
    if (!E.status) c.note(E.status.message());
    PromptAnalysis pa = analyzePrompt(text);
    c.steps = pa.plan.understood ? pa.plan.steps : std::vector<std::vector<ActionSpec>>{};
    for (const auto& n : pa.plan.notes)
        if (n.rfind("typo", 0) == 0 || n.rfind("joined", 0) == 0 || n.rfind("ignored", 0) == 0 || n.rfind("input is long", 0) == 0) c.note(n);
    readWords(c, text, pa);
    mergePhrases(c);

    std::vector<Clause> clauses = splitClauses(c);
    ClauseState prev;
    std::optional<TimeWindow> pendingWindow;
    size_t lastOpsStart = 0;
    for (size_t ci = 0; ci < clauses.size(); ++ci) {
        Clause& cl = clauses[ci];
        size_t before = prog.ops.size();
        bool elliptic = true;
        for (int g : cl.toks) {
            const T& y = c.t[static_cast<size_t>(g)];
            if (!y.action.empty()) elliptic = false;
        }
        Analyzer a(c, cl.toks, prog.ops);
        a.prev = prev;
        a.replace = cl.replace;
        a.replacedToks = cl.replaced;
        a.opsBefore = before;
        if (pendingWindow) {
            a.window = *pendingWindow;
            a.windowSet = true;
            pendingWindow.reset();
        }
        a.run(elliptic);
        if (a.state.hasParts || !a.state.verbClass.empty()) prev = a.state;
        suppressReplaced(c, cl, a, prog);
        // A window clause: "..., while turning" / "when picking".
        if (!cl.windowToks.empty()) {
            TimeWindow w = windowFromClause(c, cl);
            bool main = prog.ops.size() > before;
            // "walk while waving": a main clause that only names an action restates the clip's
            // movement; the action to add is the window's.
            if (main && w.kind == TimeWindow::Kind::During && cl.windowIntro == "during" &&
                std::all_of(prog.ops.begin() + static_cast<long>(before), prog.ops.end(),
                            [](const EditOperator& o) { return o.op == EditOp::AddAction && detailIs(o, AddActionKind::Add); })) {
                prog.ops.resize(before);
                prog.notes.push_back("the main clause restates the clip's movement; the 'while' action is added");
                main = false;
            }
            if (!main && w.kind == TimeWindow::Kind::During && cl.windowIntro == "during") {
                // Nothing to scope: the window's action is what the edit adds ("while waving").
                Analyzer wa(c, cl.windowToks, prog.ops);
                wa.prev = prev;
                wa.windowSet = false;
                wa.run(false);
                for (size_t k = before; k < prog.ops.size(); ++k)
                    if (prog.ops[k].op != EditOp::AddAction) {
                        prog.ops[k].window = w;
                        prog.ops[k].window.kind = TimeWindow::Kind::Whole;
                        prog.ops[k].window.during.clear();
                    }
            } else if (!main && ci + 1 < clauses.size() && cl.toks.empty()) {
                pendingWindow = w;
            } else {
                for (size_t k = before; k < prog.ops.size(); ++k)
                    if (w.kind != TimeWindow::Kind::Whole && (prog.ops[k].window.kind == TimeWindow::Kind::Whole || prog.ops[k].window.kind == TimeWindow::Kind::During))
                        prog.ops[k].window = w;
                for (int g : cl.windowToks) {
                    T& y = c.t[static_cast<size_t>(g)];
                    if (!y.used) {
                        y.role = y.action.empty() ? (c.V.fillers.count(y.lemma) || E.fillers.count(y.key) ? "filler" : "window") : "window";
                        y.detail = y.action.empty() ? "" : "during " + y.action;
                        y.used = true;
                    }
                }
            }
        } else if (prog.ops.size() == before && a.windowSet && ci + 1 < clauses.size()) {
            pendingWindow = a.window;  // "at the end, wave"
        } else if (prog.ops.size() == before && a.windowSet && ci > 0) {
            for (size_t k = lastOpsStart; k < prog.ops.size(); ++k)
                if (prog.ops[k].window.kind == TimeWindow::Kind::Whole) prog.ops[k].window = a.window;
        }
        if (prog.ops.size() > before) lastOpsStart = before;
    }

    prog.understood = !prog.ops.empty();
    finishWords(c, out);
    prog.notes = c.notes;
    return out;
}

// ---------------------------------------------------------------------------------------------
// [SECTION] output
// ---------------------------------------------------------------------------------------------

std::string printable(const std::string& s) {
    std::string out;
    for (char ch : s) {
        unsigned char u = static_cast<unsigned char>(ch);
        if (u >= 0x20 && u < 0x7F) out += ch;
        else if (u == '\t' || u == '\n' || u == '\r') out += ' ';
    }
    return out;
}

json partsJson(PartSet s) {
    json a = json::array();
    for (int i = 0; i < kNumParts; ++i)
        if (s & (1u << i)) a.push_back(partName(static_cast<Part>(i)));
    return a;
}

double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

// The ActionSpec as the prompt parser writes it (action, parts, params, words): reuse planToJson.
json actionJson(const ActionSpec& s) {
    ActionPlan p;
    p.steps = {{s}};
    try {
        json j = json::parse(planToJson(p));
        return j.at("steps").at(0).at(0);
    } catch (const std::exception&) {
        return json{{"action", s.action}};
    }
}

json programJson(const EditProgram& p) {
    json j;
    j["input"] = printable(p.input);
    j["understood"] = p.understood;
    json ops = json::array();
    for (const auto& o : p.ops) {
        json oj;
        oj["op"] = editOpName(o.op);
        oj["parts"] = partsJson(o.parts);
        json w;
        w["kind"] = windowKindName(o.window.kind);
        w["from"] = round3(o.window.from);
        w["to"] = round3(o.window.to);
        if (o.window.kind == TimeWindow::Kind::Occurrence) w["occurrence"] = o.window.occurrence;
        if (!o.window.during.empty()) w["during"] = o.window.during;
        if (!o.window.words.empty()) w["words"] = printable(o.window.words);
        oj["window"] = w;
        json m;
        m["factor"] = round3(o.magnitude.factor);
        if (o.magnitude.meters) m["meters"] = round3(*o.magnitude.meters);
        if (o.magnitude.degrees) m["degrees"] = round3(*o.magnitude.degrees);
        if (o.magnitude.count) m["count"] = *o.magnitude.count;
        oj["magnitude"] = m;
        oj["detail"] = detailName(o);
        if (o.action) oj["action"] = actionJson(*o.action);
        json words = json::array();
        for (const auto& s : o.words) words.push_back(printable(s));
        oj["words"] = words;
        ops.push_back(oj);
    }
    j["operators"] = ops;
    j["unused"] = p.unused;
    j["notes"] = p.notes;
    return j;
}

std::string describe(const EditOperator& o) {
    char buf[64];
    std::string s = editOpName(o.op);
    if (std::string d = detailName(o); !d.empty()) s += " " + d;
    if (o.action) s += " [" + o.action->action + "]";
    if (o.parts) s += " parts=" + partSetToString(o.parts);
    std::snprintf(buf, sizeof buf, " factor=%.3g", o.magnitude.factor);
    s += buf;
    if (o.magnitude.meters) {
        std::snprintf(buf, sizeof buf, " meters=%.3g", *o.magnitude.meters);
        s += buf;
    }
    if (o.magnitude.degrees) {
        std::snprintf(buf, sizeof buf, " degrees=%.3g", *o.magnitude.degrees);
        s += buf;
    }
    if (o.magnitude.count) s += " count=" + std::to_string(*o.magnitude.count);
    if (o.window.kind != TimeWindow::Kind::Whole) {
        s += std::string(" window=") + windowKindName(o.window.kind);
        if (o.window.kind == TimeWindow::Kind::Occurrence) s += "#" + std::to_string(o.window.occurrence);
        if (!o.window.during.empty()) s += "(" + o.window.during + ")";
    }
    return s;
}

}  // namespace edit

using namespace edit;

Status checkEditVocabulary(std::string_view json) { return parseEditVocab(json).status; }

EditAnalysis analyzeEdit(std::string_view text) {
    try {
        return analyze(text);
    } catch (const std::exception& e) {
        // No exception escapes core: an edit that cannot be read changes nothing.
        EditAnalysis a;
        a.program.input = std::string(text);
        a.program.notes.push_back(std::string("edit parser error: ") + e.what());
        return a;
    }
}

std::string editAnalysisToJson(const EditAnalysis& a) {
    json j = programJson(a.program);
    json words = json::array();
    for (const auto& w : a.words) {
        json x;
        x["word"] = printable(w.word);
        x["role"] = w.role;
        x["detail"] = w.detail;
        if (!w.corrected.empty()) x["corrected"] = w.corrected;
        words.push_back(x);
    }
    j["words"] = words;
    return dumpJson(j);
}

std::string formatEditAnalysis(const EditAnalysis& a) {
    std::vector<WordRow> rows;
    for (const auto& w : a.words) rows.push_back({w.word, w.role, w.detail, w.corrected});
    std::string out = formatWordRows(rows, printable);
    const EditProgram& p = a.program;
    out += p.understood ? "operators:\n" : "not understood: the edit changes nothing\n";
    for (size_t i = 0; i < p.ops.size(); ++i) {
        out += "  " + std::to_string(i + 1) + ". " + describe(p.ops[i]) + "  <-";
        for (const auto& w : p.ops[i].words) out += " '" + printable(w) + "'";
        out += "\n";
    }
    if (!p.unused.empty()) {
        out += "unused:";
        for (size_t i = 0; i < p.unused.size(); ++i) out += (i ? ", " : " ") + printable(p.unused[i]);
        out += "\n";
    }
    for (const auto& n : p.notes) out += "note: " + printable(n) + "\n";
    return out;
}

}  // namespace text

EditProgram parseEdit(std::string_view text) { return text::analyzeEdit(text).program; }

std::string editProgramToJson(const EditProgram& p) { return text::dumpJson(text::programJson(p)); }

}  // namespace mar
