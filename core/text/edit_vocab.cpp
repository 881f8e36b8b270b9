// Edit vocabulary (assets/text/edit_vocabulary.json): loading and checking its values against the rules.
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

#include <nlohmann/json.hpp>

#include "core/util/embedded_assets.h"

namespace mar::text::edit {

using json = nlohmann::json;

// ---------------------------------------------------------------------------------------------
// [SECTION] edit vocabulary
// ---------------------------------------------------------------------------------------------


std::vector<std::string> splitSpaces(const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    for (char ch : s) {
        if (ch == ' ') {
            if (!cur.empty()) out.push_back(cur);
            cur.clear();
        } else {
            cur += ch;
        }
    }
    if (!cur.empty()) out.push_back(cur);
    return out;
}

// The values the rules dispatch on. A vocabulary value outside them (a typo: "travle") would
// silently never match, so loading rejects it.
const std::set<std::string, std::less<>> kVerbClasses = {"add", "bend", "end", "extend", "jump", "keep", "knees", "lean", "look", "lower", "mirror",
                                                         "move", "raise", "repeat", "start", "stop", "straighten", "switch", "travel", "turn", "use", "wait"};
const std::map<std::string, EditOp, std::less<>> kCueOps = {{"speed", EditOp::Speed}, {"height", EditOp::Height}, {"amplitude", EditOp::Amplitude},
                                                            {"timing", EditOp::Timing}, {"mirror", EditOp::Mirror}, {"direction", EditOp::Direction}};
const std::set<std::string, std::less<>> kGenericCues = {"more", "less", "further", "deeper", "fewer", "longer", "shorter"};
const std::set<std::string, std::less<>> kWindowNames = {"start", "end", "middle", "whole"};
const std::set<std::string, std::less<>> kWindowIntros = {"during", "before", "after"};
const std::set<std::string, std::less<>> kSideNames = {"left", "right"};
const std::set<std::string, std::less<>> kDirectionNames = {"forward", "backward", "left", "right", "up", "down", "clockwise", "counterclockwise", "sideways", "out"};

bool isDetailOf(EditOp op, std::string_view name) {
    EditOperator o;
    o.op = op;
    return setDetail(o, name);
}

// Throws naming the section, the word and the bad value.
void checkValues(const char* section, const std::unordered_map<std::string, std::string>& m, const std::function<bool(const std::string&)>& ok,
                 const char* what) {
    std::vector<std::string> bad;
    for (const auto& [k, v] : m)
        if (!ok(v)) bad.push_back("'" + k + "': '" + v + "'");
    if (bad.empty()) return;
    std::sort(bad.begin(), bad.end());  // deterministic message
    throw std::runtime_error(std::string(section) + " " + bad.front() + " is not " + what);
}

void checkEditVocab(const EditVocab& v) {
    auto in = [](const std::set<std::string, std::less<>>& s) { return [&s](const std::string& x) { return s.count(x) > 0; }; };
    checkValues("verbs", v.verbs, in(kVerbClasses), "a verb class");
    checkValues("action_classes", v.actionClasses, in(kVerbClasses), "a verb class");
    checkValues("styles", v.styles, [](const std::string& x) { return isDetailOf(EditOp::Style, x); }, "a style (core/plan/edit_program.h StyleKind)");
    checkValues("windows", v.windows, in(kWindowNames), "start, end, middle or whole");
    checkValues("window_intro", v.windowIntro, in(kWindowIntros), "during, before or after");
    checkValues("side_words", v.sideWords, in(kSideNames), "left or right");
    checkValues("directions", v.directions, in(kDirectionNames), "a direction");
    std::unordered_map<std::string, std::string> cues;  // "op:detail", as written
    for (const auto& [k, c] : v.cues) cues[k] = c.first + ":" + c.second;
    checkValues("cues", cues, [](const std::string& s) {
        std::string op = s.substr(0, s.find(':')), detail = s.substr(s.find(':') + 1);
        if (op == "generic") return kGenericCues.count(detail) > 0;  // more/less/...: the verb decides
        auto o = kCueOps.find(op);
        if (o == kCueOps.end()) return false;
        return detail.empty() ? o->second == EditOp::Mirror : isDetailOf(o->second, detail);
    }, "an operator with one of its details (speed:faster, generic:more, mirror:, ...)");
}

EditVocab parseEditVocab(std::string_view src) {
    EditVocab v;
    try {
        json j = json::parse(src);
        auto set = [&](const char* name, std::unordered_set<std::string>& into) {
            for (const auto& w : j.at(name)) into.insert(w.get<std::string>());
        };
        auto map = [&](const char* name, std::unordered_map<std::string, std::string>& into) {
            for (auto it = j.at(name).begin(); it != j.at(name).end(); ++it) into[it.key()] = it->get<std::string>();
        };
        set("fillers", v.fillers);
        set("negations", v.negations);
        set("instead", v.instead);
        set("limiters", v.limiters);
        set("still", v.still);
        set("straight", v.straight);
        set("other", v.other);
        set("repeat_units", v.repeatUnits);
        set("stride_nouns", v.strideNouns);
        set("speed_nouns", v.speedNouns);
        map("styles", v.styles);
        map("verbs", v.verbs);
        map("action_classes", v.actionClasses);
        map("windows", v.windows);
        map("window_intro", v.windowIntro);
        map("side_words", v.sideWords);
        map("directions", v.directions);
        for (auto it = j.at("magnitudes").begin(); it != j.at("magnitudes").end(); ++it) v.magnitudes[it.key()] = it->get<float>();
        for (auto it = j.at("ordinals").begin(); it != j.at("ordinals").end(); ++it) v.ordinals[it.key()] = it->get<int>();
        for (auto it = j.at("cues").begin(); it != j.at("cues").end(); ++it) {
            std::string s = it->get<std::string>();
            size_t c = s.find(':');
            if (c == std::string::npos) throw std::runtime_error("cue '" + it.key() + "' needs 'op:detail'");
            v.cues[it.key()] = {s.substr(0, c), s.substr(c + 1)};
        }
        for (const auto& p : j.at("phrases")) {
            EditVocab::Phrase ph;
            ph.words = splitSpaces(p.at(0).get<std::string>());
            ph.key = p.at(1).get<std::string>();
            if (ph.words.empty()) continue;
            v.phrasesByFirst[ph.words[0]].push_back(ph);
            v.keys.insert(ph.key);
        }
        for (auto& [k, list] : v.phrasesByFirst)
            std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.words.size() > b.words.size(); });
        for (const auto* s : {&v.fillers, &v.negations, &v.instead, &v.limiters, &v.still, &v.straight, &v.other, &v.repeatUnits, &v.strideNouns, &v.speedNouns})
            v.keys.insert(s->begin(), s->end());
        for (const auto* m : {&v.styles, &v.verbs, &v.windows, &v.windowIntro, &v.sideWords, &v.directions})
            for (const auto& [k, x] : *m) v.keys.insert(k);
        for (const auto& [k, x] : v.magnitudes) v.keys.insert(k);
        for (const auto& [k, x] : v.ordinals) v.keys.insert(k);
        for (const auto& [k, x] : v.cues) v.keys.insert(k);
        for (const auto& k : v.keys)
            if (k.size() >= 4 && k.find('_') == std::string::npos) v.typoTargets.push_back(k);
        std::sort(v.typoTargets.begin(), v.typoTargets.end());
        for (const auto& t : v.typoTargets) v.typoMasks.push_back(charMask(t));
        checkEditVocab(v);
    } catch (const std::exception& e) {
        EditVocab bad;
        bad.status = Status::error(std::string("edit vocabulary is broken: ") + e.what());
        return bad;
    }
    return v;
}

EditVocab loadEditVocab() {
    const char* src = embeddedAsset("text/edit_vocabulary.json");
    if (!src) {
        EditVocab v;
        v.status = Status::error("edit vocabulary 'text/edit_vocabulary.json' is not embedded");
        return v;
    }
    EditVocab v = parseEditVocab(src);
    // The prompt vocabulary's styles become Style operators too.
    for (const auto& [word, style] : vocabulary().styles)
        if (v.status && !isDetailOf(EditOp::Style, style)) {
            EditVocab bad;
            bad.status = Status::error("edit vocabulary is broken: prompt style '" + word + "': '" + style + "' is not an edit style");
            return bad;
        }
    return v;
}

// The rules below name details as the vocabulary does ("faster", "to_" + level); every name they
// build is one of the contract's (edit_program.h), the vocabulary's are checked when it loads.
void named(EditOperator& o, const std::string& name) {
    [[maybe_unused]] bool ok = setDetail(o, name);
    assert(ok && "the edit parser built a detail name outside the contract");
}

// Parsed once (function-local static: thread-safe initialisation, immutable afterwards).
const EditVocab& editVocab() {
    static const EditVocab v = loadEditVocab();
    return v;
}

}  // namespace mar::text::edit
