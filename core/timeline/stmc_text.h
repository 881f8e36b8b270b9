// STMC timeline text (DESIGN §4.5): the research format for multi-track timelines.
//
//   text # start_s # end_s # part # part ...    one interval: a clip from start to end (seconds)
//   text # duration_s                            a plain sequence: such lines follow one another
//
// Parts: "left arm", "right arm", "legs", "head", "spine" (STMC's five), with aliases torso/back/
// chest -> spine, neck -> head, hand/wrist/shoulder -> that side's arm ("left hand" -> left arm),
// arms/hands -> both arms, legs/feet -> root + both legs, and Marionette's own seven part names
// ("root", "left_leg", ... with '_' or ' '). An interval without parts gets no parts override
// (parts come from its text).
//
// Several timelines are separated by blank lines; importStmc reads the one at `index` (0 = the
// first) and reports the others as ignored. A line whose first non-blank characters are '#' or
// "//" is a comment: an interval line always starts with its text, so a comment can never be
// mistaken for a separator. Extra spaces are ignored, and so are '\r' line endings.
//
// Import issues carry 1-based line numbers. Rules: malformed-line, not-finite, negative-time,
// reversed-interval (end <= start), non-positive-duration (sequence line), unknown-part, gap (an
// instant from 0 to the end that no interval covers), mixed-timeline (interval and sequence lines
// in one timeline), ignored-timeline, too-many. Lines with errors are skipped; warnings
// (unknown-part, gap, mixed-timeline, ignored-timeline) keep the line.
//
// Lane assignment: intervals sorted by start go to the first lane (top to bottom) that is free at
// their start, else onto a new lane (greedy interval colouring): intervals overlapping in time
// never share a lane, and the number of lanes equals the largest number of simultaneous intervals.
//
// Export writes every clip (sorted by start, then lane order) as an interval line; a parts override
// becomes part names (the legs and root as "legs" when all three are set, else by their own names).
// Prompts lose '#' and line breaks; a blank prompt becomes "(untitled)". Round trip: export then
// import reproduces starts, ends, prompts and parts overrides.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/timeline/document.h"
#include "core/util/result.h"

namespace mar::timeline {

struct StmcIssue {
    int line = 0;         // 1-based; 0 = the file as a whole
    std::string rule;
    std::string message;  // starts with "line N: "
    bool error = true;
};

Result<Document> importStmc(std::string_view text, std::vector<StmcIssue>* issues = nullptr, int index = 0);
int countStmcTimelines(std::string_view text);
std::string exportStmc(const Document& doc);

// One STMC part name (or alias) -> parts; nullopt when unknown.
std::optional<PartSet> stmcParts(std::string_view name);
// Parts -> STMC names ("left arm", "legs", ...), see the export rule above.
std::vector<std::string> stmcPartNames(PartSet parts);

}  // namespace mar::timeline
