#include "core/text/vocabulary.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/plan/catalog.h"
#include "core/text/edit_distance.h"
#include "core/util/embedded_assets.h"

namespace mar::text {
namespace {

using json = nlohmann::json;

bool isVowel(char c) { return c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u'; }

std::vector<std::string> splitWords(const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : s) {
        if (c == ' ') {
            if (!cur.empty()) out.push_back(cur);
            cur.clear();
        } else {
            cur += c;
        }
    }
    if (!cur.empty()) out.push_back(cur);
    return out;
}

bool isPlainWord(const std::string& w) {
    return !w.empty() && std::all_of(w.begin(), w.end(), [](char c) { return c >= 'a' && c <= 'z'; });
}

// Short verbs ending consonant-vowel-consonant with one vowel group double the consonant:
// step -> stepping, stepped; sit -> sitting.
bool doublesConsonant(const std::string& v) {
    size_t n = v.size();
    if (n < 3) return false;
    char a = v[n - 3], b = v[n - 2], c = v[n - 1];
    if (isVowel(c) || c == 'w' || c == 'x' || c == 'y' || !isVowel(b) || isVowel(a)) return false;
    int groups = 0;
    for (size_t i = 0; i < n; ++i)
        if (isVowel(v[i]) && (i == 0 || !isVowel(v[i - 1]))) ++groups;
    return groups == 1;
}

std::string sForm(const std::string& v) {
    size_t n = v.size();
    auto ends = [&](const char* s) { size_t k = std::char_traits<char>::length(s); return n >= k && v.compare(n - k, k, s) == 0; };
    if (ends("s") || ends("x") || ends("z") || ends("ch") || ends("sh") || ends("o")) return v + "es";
    if (n >= 2 && v[n - 1] == 'y' && !isVowel(v[n - 2])) return v.substr(0, n - 1) + "ies";
    return v + "s";
}

std::vector<std::pair<std::string, std::string>> verbForms(const std::string& v) {
    std::vector<std::pair<std::string, std::string>> f;
    size_t n = v.size();
    if (n < 2) return f;
    f.push_back({sForm(v), "s"});
    bool endsE = v[n - 1] == 'e';
    if (n >= 2 && v.compare(n - 2, 2, "ie") == 0) {
        f.push_back({v.substr(0, n - 2) + "ying", "ing"});
    } else if (endsE && !(n >= 2 && (v[n - 2] == 'e' || v[n - 2] == 'y' || v[n - 2] == 'o'))) {
        f.push_back({v.substr(0, n - 1) + "ing", "ing"});
    } else if (doublesConsonant(v)) {
        f.push_back({v + v.back() + "ing", "ing"});
    } else {
        f.push_back({v + "ing", "ing"});
    }
    if (endsE) {
        f.push_back({v + "d", "ed"});
    } else if (v[n - 1] == 'y' && !isVowel(v[n - 2])) {
        f.push_back({v.substr(0, n - 1) + "ied", "ed"});
    } else if (doublesConsonant(v)) {
        f.push_back({v + v.back() + "ed", "ed"});
    } else {
        f.push_back({v + "ed", "ed"});
    }
    return f;
}

std::optional<Side> sideFromName(const std::string& s) {
    if (s == "left") return Side::Left;
    if (s == "right") return Side::Right;
    if (s == "both") return Side::Both;
    return std::nullopt;
}

struct Loader {
    Vocabulary v;
    std::string error;
    std::unordered_set<std::string> verbKeys;  // keys that get verb inflections
    std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> rawPhrases;

    bool fail(std::string m) {
        if (error.empty()) error = std::move(m);
        return false;
    }

    // Registers a key; multi-word keys also become phrases that produce them.
    void addKey(const std::string& k, bool verb) {
        if (k.find(' ') != std::string::npos) {
            rawPhrases.push_back({splitWords(k), {k}});
        }
        v.keys.insert(k);
        if (verb) verbKeys.insert(k);
    }

    bool checkAction(const std::string& id, const std::string& where) {
        if (!actionCatalog().find(id)) return fail("vocabulary " + where + " names unknown action '" + id + "'");
        return true;
    }

    template <class F>
    bool eachString(const json& j, const char* section, F f) {
        if (!j.contains(section)) return true;
        const json& s = j.at(section);
        if (!s.is_array()) return fail(std::string("vocabulary section '") + section + "' must be a list");
        for (const auto& e : s) f(e.get<std::string>());
        return true;
    }

    template <class F>
    bool eachPair(const json& j, const char* section, F f) {
        if (!j.contains(section)) return true;
        const json& s = j.at(section);
        if (!s.is_object()) return fail(std::string("vocabulary section '") + section + "' must be an object");
        for (auto it = s.begin(); it != s.end(); ++it)
            if (!f(it.key(), it.value())) return false;
        return true;
    }

    bool load(const json& j) {
        if (!j.is_object() || j.value("format", std::string()) != "marionette-vocabulary")
            return fail("vocabulary is not a marionette-vocabulary JSON object");
        if (j.contains("fillers")) {
            for (auto it = j["fillers"].begin(); it != j["fillers"].end(); ++it) {
                bool verb = it.key() == "light_verb";
                for (const auto& w : it.value()) {
                    std::string k = w.get<std::string>();
                    v.fillers.emplace(k, it.key());
                    addKey(k, verb);
                }
            }
        }
        eachString(j, "gap_words", [&](const std::string& w) { v.gapWords.insert(w); });
        eachPair(j, "lemmas", [&](const std::string& k, const json& val) { v.lemmas[k] = val.get<std::string>(); return true; });
        eachPair(j, "corrections", [&](const std::string& k, const json& val) { v.corrections[k] = val.get<std::string>(); return true; });
        eachString(j, "no_correct", [&](const std::string& w) { v.noCorrect.insert(w); });
        eachPair(j, "connectives", [&](const std::string& k, const json& val) {
            std::string t = val.get<std::string>();
            ConnectiveKind c;
            if (t == "sequence") c = ConnectiveKind::Sequence;
            else if (t == "and") c = ConnectiveKind::And;
            else if (t == "or") c = ConnectiveKind::Or;
            else if (t == "simultaneous") c = ConnectiveKind::Simultaneous;
            else if (t == "before") c = ConnectiveKind::Before;
            else if (t == "after") c = ConnectiveKind::After;
            else if (t == "as") c = ConnectiveKind::As;
            else return fail("connective '" + k + "' has unknown kind '" + t + "'");
            v.connectives[k] = c;
            addKey(k, false);
            return true;
        });
        eachPair(j, "actions", [&](const std::string& k, const json& a) {
            ActionWord w;
            w.action = a.at("action").get<std::string>();
            if (!checkAction(w.action, "word '" + k + "'")) return false;
            w.weak = a.value("weak", false);
            w.verbOnly = a.value("verb_only", false);
            w.nounOnly = a.value("noun_only", false);
            if (a.contains("speed")) w.defaults.speed = a["speed"].get<float>();
            if (a.contains("amplitude")) w.defaults.amplitude = a["amplitude"].get<float>();
            if (a.contains("angle")) w.defaults.angleDeg = a["angle"].get<float>();
            if (a.contains("style")) w.defaults.style = a["style"].get<std::string>();
            if (a.contains("object")) w.defaults.object = a["object"].get<std::string>();
            if (a.contains("direction")) {
                auto d = directionFromName(a["direction"].get<std::string>());
                if (!d) return fail("action word '" + k + "' has an unknown direction");
                w.defaults.direction = d;
            }
            if (a.contains("side")) {
                auto s = sideFromName(a["side"].get<std::string>());
                if (!s) return fail("action word '" + k + "' has an unknown side");
                w.defaults.side = s;
            }
            v.actions[k] = w;
            addKey(k, true);
            return true;
        });
        eachPair(j, "passive", [&](const std::string& k, const json& a) {
            v.passive[k] = a.get<std::string>();
            addKey(k, true);
            return checkAction(v.passive[k], "passive '" + k + "'");
        });
        eachPair(j, "absorbs", [&](const std::string& k, const json& a) {
            if (!checkAction(k, "absorbs")) return false;
            for (const auto& x : a) {
                if (!checkAction(x.get<std::string>(), "absorbs of '" + k + "'")) return false;
                v.absorbs[k].push_back(x.get<std::string>());
            }
            return true;
        });
        if (j.contains("combos")) {
            for (const auto& c : j["combos"]) {
                Combo combo;
                combo.action = c.at("action").get<std::string>();
                if (!checkAction(combo.action, "combo")) return false;
                combo.oppositeSide = c.value("opposite_side", false);
                for (const auto& g : c.at("all")) {
                    std::vector<std::string> group;
                    for (const auto& w : g) {
                        std::string k = w.get<std::string>();
                        group.push_back(k);
                        if (!v.keys.count(k)) addKey(k, true);  // existing keys keep their own inflections
                    }
                    combo.groups.push_back(group);
                }
                if (combo.groups.size() < 2) return fail("combo for '" + combo.action + "' needs at least two word groups");
                v.combos.push_back(combo);
            }
            std::stable_sort(v.combos.begin(), v.combos.end(), [](const Combo& a, const Combo& b) { return a.groups.size() > b.groups.size(); });
        }
        eachPair(j, "parts", [&](const std::string& k, const json& a) {
            std::string p = a.get<std::string>();
            if (p != "arm" && p != "leg" && p != "head" && p != "spine" && p != "root") return fail("part word '" + k + "' maps to unknown '" + p + "'");
            v.parts[k] = p;
            addKey(k, false);
            return true;
        });
        eachPair(j, "directions", [&](const std::string& k, const json& a) {
            auto d = directionFromName(a.get<std::string>());
            if (!d) return fail("direction word '" + k + "' has an unknown direction");
            v.directions[k] = *d;
            addKey(k, false);
            return true;
        });
        eachString(j, "weak_directions", [&](const std::string& w) { v.weakDirections.insert(w); });
        auto floats = [&](const char* sec, std::unordered_map<std::string, float>& m, bool verb) {
            return eachPair(j, sec, [&](const std::string& k, const json& a) {
                m[k] = a.get<float>();
                addKey(k, verb);
                return true;
            });
        };
        floats("speeds", v.speeds, false);
        floats("amplitudes", v.amplitudes, false);
        floats("intensifiers", v.intensifiers, false);
        floats("path_shapes", v.pathShapes, true);
        eachPair(j, "heights", [&](const std::string& k, const json& a) {
            auto h = heightFromName(a.get<std::string>());
            if (!h) return fail("height word '" + k + "' has an unknown height");
            v.heights[k] = *h;
            addKey(k, false);
            return true;
        });
        eachString(j, "height_markers", [&](const std::string& w) { v.heightMarkers.insert(w); addKey(w, false); });
        eachString(j, "height_prepositions", [&](const std::string& w) { v.heightPrepositions.insert(w); });
        auto strings = [&](const char* sec, std::unordered_map<std::string, std::string>& m) {
            return eachPair(j, sec, [&](const std::string& k, const json& a) {
                m[k] = a.get<std::string>();
                addKey(k, false);
                return true;
            });
        };
        strings("styles", v.styles);
        strings("objects", v.objects);
        strings("units", v.units);
        strings("markers", v.markers);
        auto doubles = [&](const char* sec, std::unordered_map<std::string, double>& m) {
            return eachPair(j, sec, [&](const std::string& k, const json& a) {
                m[k] = a.get<double>();
                addKey(k, false);
                return true;
            });
        };
        doubles("numbers", v.numbers);
        doubles("quantities", v.quantities);
        doubles("fractions", v.fractions);
        eachString(j, "count_words", [&](const std::string& w) { v.countWords.insert(w); });
        eachString(j, "leg_sided", [&](const std::string& w) { v.legSided.insert(w); });
        eachString(j, "directional", [&](const std::string& w) { v.directional.insert(w); });
        eachString(j, "one_arm_ok", [&](const std::string& w) { v.oneArmOk.insert(w); });
        for (const auto& id : v.oneArmOk)
            if (!checkAction(id, "one_arm_ok")) return false;
        for (const auto& id : v.legSided)
            if (!checkAction(id, "leg_sided")) return false;
        for (const auto& id : v.directional)
            if (!checkAction(id, "directional")) return false;
        if (!error.empty()) return false;

        // Inflections: every key gets its plural; verbs also -ing and -ed. Keys and irregular
        // lemmas win over generated forms; between two generated forms, the first key (sorted) wins.
        std::vector<std::string> sorted(v.keys.begin(), v.keys.end());
        std::sort(sorted.begin(), sorted.end());
        for (const auto& k : sorted) {
            if (!isPlainWord(k)) continue;
            // Function words have no inflections ("to" must not make "toes").
            if (auto f = v.fillers.find(k); f != v.fillers.end() && f->second != "subject" && f->second != "generic" && f->second != "light_verb")
                continue;
            std::vector<std::pair<std::string, std::string>> fs;
            if (verbKeys.count(k)) fs = verbForms(k);
            else if (k.size() >= 2) fs.push_back({sForm(k), "s"});
            for (auto& [form, suffix] : fs)
                if (!v.keys.count(form) && !v.lemmas.count(form)) v.forms.emplace(form, Vocabulary::Form{k, suffix});
        }

        // Phrases: words are written as base forms or inflected forms; store lemmas. Words that
        // occur only in phrases ("t" in "t pose") become known words.
        if (j.contains("phrases")) {
            for (const auto& p : j["phrases"]) {
                if (!p.is_array() || p.size() != 2) return fail("each phrase must be [\"words\", \"keys\"]");
                rawPhrases.push_back({splitWords(p[0].get<std::string>()), splitWords(p[1].get<std::string>())});
            }
        }
        for (auto& [words, keys] : rawPhrases) {
            if (words.size() < 1 || keys.empty()) return fail("empty phrase");
            Phrase ph;
            for (const auto& w : words) {
                auto l = v.lookup(w);
                if (!l.known) {
                    // A word known only from phrases ("pick" in "pick up"): give it forms too.
                    v.keys.insert(w);
                    v.phraseWords.push_back(w);
                    l.key = w;
                    if (isPlainWord(w) && w.size() >= 3)
                        for (auto& [form, suffix] : verbForms(w))
                            if (!v.keys.count(form) && !v.lemmas.count(form)) v.forms.emplace(form, Vocabulary::Form{w, suffix});
                }
                ph.words.push_back(l.key);
                ph.exact.push_back(l.key == w ? std::string() : w);
            }
            ph.keys = keys;
            for (const auto& k : keys)
                if (!v.keys.count(k) && !v.lookup(k).known) return fail("phrase '" + words[0] + " ...' produces unknown word '" + k + "'");
            v.phrasesByFirst[ph.words[0]].push_back(ph);
        }
        for (auto& [first, list] : v.phrasesByFirst)
            std::stable_sort(list.begin(), list.end(), [](const Phrase& a, const Phrase& b) { return a.words.size() > b.words.size(); });
        for (const auto& [bad, good] : v.corrections)
            if (!v.lookup(good).known && !v.keys.count(good)) return fail("correction '" + bad + "' -> '" + good + "' is not a known word");

        // Typo targets: real words only (no synthetic keys with '_').
        std::unordered_set<std::string> seen;
        auto target = [&](const std::string& w, int rank) {
            if (w.size() < 3 || !isPlainWord(w) || !seen.insert(w).second) return;
            v.typoTargets.push_back({w, rank});
        };
        for (const auto& k : sorted) target(k, v.fillers.count(k) ? 1 : 0);
        for (const auto& [form, f] : v.forms) target(form, v.fillers.count(f.lemma) ? 1 : 0);
        for (const auto& [form, lemma] : v.lemmas) target(form, v.fillers.count(lemma) ? 1 : 0);
        std::sort(v.typoTargets.begin(), v.typoTargets.end());
        for (const auto& [t, rank] : v.typoTargets) v.typoMasks.push_back(charMask(t));
        v.actionWordList = v.actionWords();
        return error.empty();
    }
};

// QWERTY neighbours: a substituted letter is a plausible typo only next to the intended one
// ("rigjt"), otherwise it is more likely a different word ("flat" is not "flap").
bool keyboardNeighbours(char a, char b) {
    static const char* rows[3] = {"qwertyuiop", "asdfghjkl", "zxcvbnm"};
    static const float offset[3] = {0.0f, 0.25f, 0.75f};
    auto pos = [&](char ch, float& x, int& y) {
        for (int r = 0; r < 3; ++r)
            for (int i = 0; rows[r][i]; ++i)
                if (rows[r][i] == ch) {
                    x = static_cast<float>(i) + offset[r];
                    y = r;
                    return true;
                }
        return false;
    };
    float xa = 0, xb = 0;
    int ya = 0, yb = 0;
    if (!pos(a, xa, ya) || !pos(b, xb, yb)) return false;
    return std::abs(ya - yb) <= 1 && std::fabs(xa - xb) <= 1.0f;
}

// For a distance-1 pair of equal length: a transposition, or a substitution by a neighbour key.
bool plausibleSameLength(const std::string& w, const std::string& t) {
    std::vector<size_t> diff;
    for (size_t i = 0; i < w.size(); ++i)
        if (w[i] != t[i]) diff.push_back(i);
    if (diff.size() == 2) return diff[1] == diff[0] + 1;  // transposition
    if (diff.size() == 1) return keyboardNeighbours(w[diff[0]], t[diff[0]]);
    return false;
}

}  // namespace

std::optional<Direction> directionFromName(const std::string& s) {
    static const std::pair<const char*, Direction> k[] = {
        {"forward", Direction::Forward},   {"backward", Direction::Backward}, {"left", Direction::Left},
        {"right", Direction::Right},       {"up", Direction::Up},             {"down", Direction::Down},
        {"clockwise", Direction::Clockwise}, {"counterclockwise", Direction::CounterClockwise},
        {"around", Direction::Around},     {"in", Direction::In},             {"out", Direction::Out}};
    for (const auto& [n, d] : k)
        if (s == n) return d;
    return std::nullopt;
}

std::optional<TargetHeight> heightFromName(const std::string& s) {
    static const std::pair<const char*, TargetHeight> k[] = {
        {"floor", TargetHeight::Floor}, {"knee", TargetHeight::Knee},         {"waist", TargetHeight::Waist},
        {"chest", TargetHeight::Chest}, {"shoulder", TargetHeight::Shoulder}, {"head", TargetHeight::Head},
        {"overhead", TargetHeight::Overhead}};
    for (const auto& [n, h] : k)
        if (s == n) return h;
    return std::nullopt;
}

Result<Vocabulary> Vocabulary::fromJson(const std::string& text) {
    try {
        json j = json::parse(text);
        Loader l;
        if (!l.load(j)) return Result<Vocabulary>::error(l.error.empty() ? "vocabulary is invalid" : l.error);
        return std::move(l.v);
    } catch (const std::exception& e) {
        return Result<Vocabulary>::error(std::string("vocabulary JSON is invalid: ") + e.what());
    }
}

Vocabulary::Lookup Vocabulary::lookup(const std::string& word) const {
    Lookup r;
    std::string w = word;
    if (auto c = corrections.find(w); c != corrections.end()) {
        r.corrected = c->second;
        w = c->second;
    }
    if (keys.count(w)) {
        r.key = w;
        r.known = true;
        return r;
    }
    if (auto l = lemmas.find(w); l != lemmas.end()) {
        r.key = l->second;
        r.known = true;
        r.suffix = w.size() > 2 && w.compare(w.size() - 2, 2, "ed") == 0 ? "ed" : "";
        return r;
    }
    if (auto f = forms.find(w); f != forms.end()) {
        r.key = f->second.lemma;
        r.suffix = f->second.suffix;
        r.known = true;
        return r;
    }
    r.key = w;
    return r;
}

bool Vocabulary::isKnown(const std::string& word) const { return lookup(word).known; }

std::string Vocabulary::correctTypo(const std::string& w) const {
    const size_t n = w.size();
    if (n < 3 || noCorrect.count(w) || !isPlainWord(w)) return "";
    int limit = n <= 8 ? 1 : 2;
    struct Cand {
        int dist, firstMismatch, lenDiff, rank;
        std::string word, lemma;
    };
    std::optional<Cand> best;
    bool ambiguous = false;
    const uint64_t mask = charMask(w);
    for (size_t ti = 0; ti < typoTargets.size(); ++ti) {
        const auto& [t, rank] = typoTargets[ti];
        if (t.size() + static_cast<size_t>(limit) < n || t.size() > n + static_cast<size_t>(limit)) continue;
        if (!maybeWithin(mask, typoMasks[ti], limit)) continue;
        int d = editDistance(w, t, limit);
        if (d > limit || d == 0) continue;
        bool firstSame = t[0] == w[0];
        if (d == 1 && t.size() == n && n <= 8 && !plausibleSameLength(w, t)) continue;
        if (n == 3) {
            // Only a dropped letter ("lef" -> left), never into an action word ("ist" is not "sit").
            if (t.size() != 4 || d != 1) continue;
            auto l = lookup(t);
            if (actions.count(l.key) || passive.count(l.key)) continue;
        } else if (n <= 5) {
            if (!firstSame) continue;
        } else if (d == 2 && (!firstSame || n < 9)) {
            continue;
        }
        Cand c{d, firstSame ? 0 : 1, std::abs(static_cast<int>(t.size()) - static_cast<int>(n)), rank, t, lookup(t).key};
        auto key = [](const Cand& x) { return std::make_tuple(x.dist, x.firstMismatch, x.lenDiff, x.rank); };
        if (!best || key(c) < key(*best)) {
            best = c;
            ambiguous = false;
        } else if (key(c) == key(*best) && c.lemma != best->lemma) {
            ambiguous = true;
        }
    }
    if (!best || ambiguous) return "";
    return best->word;
}

std::map<std::string, std::vector<std::string>> Vocabulary::actionWords() const {
    std::map<std::string, std::vector<std::string>> out;
    for (const auto& [k, a] : actions) {
        std::string w = k;
        std::replace(w.begin(), w.end(), '_', ' ');
        out[a.action].push_back(w);
    }
    for (const auto& [first, list] : phrasesByFirst)
        for (const auto& p : list)
            if (p.keys.size() == 1)
                if (auto a = actions.find(p.keys[0]); a != actions.end()) {
                    std::string s;
                    for (const auto& w : p.words) s += (s.empty() ? "" : " ") + w;
                    out[a->second.action].push_back(s);
                }
    for (auto& [id, words] : out) std::sort(words.begin(), words.end());
    return out;
}

namespace {
struct Embedded {
    Vocabulary vocab;
    Status status;
};
const Embedded& embedded() {
    static const Embedded e = [] {
        Embedded r;
        const char* text = embeddedAsset("text/vocabulary.json");
        if (!text) {
            r.status = Status::error("the vocabulary asset text/vocabulary.json is not embedded");
            return r;
        }
        auto v = Vocabulary::fromJson(text);
        if (!v) {
            r.status = v.status();
            return r;
        }
        r.vocab = std::move(v).value();
        return r;
    }();
    return e;
}
}  // namespace

const Vocabulary& vocabulary() { return embedded().vocab; }
const Status& vocabularyStatus() { return embedded().status; }

}  // namespace mar::text
