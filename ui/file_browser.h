// The editor's own file browser (Dear ImGui, no extra dependencies) for Open / Save As /
// Import / Export: a folder listing (folders first), the parent folder, a filter by extension
// (or all files), recent folders, a typed path (a folder navigates, a file chooses) and an
// overwrite confirmation when saving onto an existing file.
//
// The listing and path logic (open, refresh, navigate, choose) has no ImGui and is tested
// directly; draw() is the ImGui face of it, called inside the "File" modal. A folder that cannot
// be read keeps the previous listing and sets `error` (the caller also shows it in the status bar).
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace mar::ui {

struct FileBrowser {
    enum class Mode { Open, Save, Folder };  // Folder: the chosen path is a folder (PNG sequences)
    struct Entry {
        std::string name;
        bool isDir = false;
        uintmax_t size = 0;
    };

    std::filesystem::path dir;             // the folder shown (absolute)
    std::vector<std::string> extensions;   // lower case with the dot (".json"); empty = every file
    bool showAll = false;                  // ignore `extensions`
    Mode mode = Mode::Open;
    std::string name;                      // the typed path: a name in `dir`, a relative or absolute path
    std::vector<Entry> entries;
    std::string error;                     // the last problem (unreadable folder, no name, ...)
    bool confirmOverwrite = false;         // waiting for "Overwrite" / "Cancel"
    std::vector<std::filesystem::path> recentFolders;  // newest first, at most kMaxRecentFolders
    static constexpr size_t kMaxRecentFolders = 6;

    // Starts browsing for `initial` (a file or folder path, relative to the working directory;
    // empty = the working directory): its folder is listed, its file name is the typed name.
    void open(const std::filesystem::path& initial, std::vector<std::string> exts, Mode m);
    // Re-reads `dir`. False (and `error` set, the old listing kept) when it cannot be read.
    bool refresh();
    bool navigate(const std::filesystem::path& folder);  // lists `folder` (relative to dir)
    bool up() { return navigate(dir.parent_path()); }
    bool passes(const Entry& e) const;      // folders always; files by extension unless showAll
    std::filesystem::path target() const;   // the typed path resolved against `dir`
    // Enter / OK on the typed path. Chosen: `target()` is the answer; Navigated: it was a folder
    // (not in Folder mode); Confirm: saving over an existing file asks first; Invalid: `error` says why.
    enum class Choice { Chosen, Navigated, Confirm, Invalid };
    Choice choose();
    void rememberFolder(const std::filesystem::path& folder);

    enum class Result { None, Chosen, Cancelled };
    // Draws the browser into the current window. Widget rectangles go into `widgets` under
    // "browser.up", "browser.all", "browser.name", "browser.ok", "browser.cancel",
    // "browser.overwrite", "browser.entry.<name>".
    Result draw(float scale, float listHeight, std::map<std::string, std::array<float, 4>>& widgets);
};

}  // namespace mar::ui
