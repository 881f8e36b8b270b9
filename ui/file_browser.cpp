#include "ui/file_browser.h"

#include <imgui.h>
#include <imgui_internal.h>  // ClearActiveID: the name field shows a name changed under it

#include <algorithm>
#include <cctype>
#include <cstdio>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes only

#include "ui/editor_timeline.h"  // inputString

namespace mar::ui {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

fs::path absoluteOf(const fs::path& p) {
    std::error_code ec;
    fs::path a = fs::absolute(p.empty() ? fs::path(".") : p, ec);
    return (ec ? p : a).lexically_normal();
}

// "dir/" normalises to "dir/." -> "dir/": drop the trailing separator so parent_path() is the parent.
fs::path withoutTrailingSlash(fs::path p) {
    std::string s = p.string();
    while (s.size() > 1 && s.back() == '/') s.pop_back();
    return s;
}

std::string sizeText(uintmax_t b) {
    char buf[32];
    if (b < 1024) std::snprintf(buf, sizeof buf, "%ju B", b);
    else if (b < 1024 * 1024) std::snprintf(buf, sizeof buf, "%.1f KB", static_cast<double>(b) / 1024.0);
    else std::snprintf(buf, sizeof buf, "%.1f MB", static_cast<double>(b) / (1024.0 * 1024.0));
    return buf;
}

void note(std::map<std::string, std::array<float, 4>>& widgets, const std::string& name) {
    ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    widgets[name] = {a.x, a.y, b.x - a.x, b.y - a.y};
}

}  // namespace

void FileBrowser::open(const fs::path& initial, std::vector<std::string> exts, Mode m) {
    extensions.clear();
    for (auto& e : exts) extensions.push_back(lower(e));
    mode = m;
    showAll = false;
    confirmOverwrite = false;
    error.clear();
    std::error_code ec;
    fs::path a = absoluteOf(initial);
    if (!initial.empty() && fs::is_directory(a, ec) && m != Mode::Folder) {
        dir = withoutTrailingSlash(a);
        name.clear();
    } else {
        fs::path parent = withoutTrailingSlash(a.parent_path());
        dir = fs::is_directory(parent, ec) ? parent : absoluteOf(fs::current_path(ec));
        name = initial.empty() ? std::string() : a.filename().string();
    }
    if (!refresh()) {  // an unreadable folder: fall back to the working directory
        dir = absoluteOf(fs::current_path(ec));
        refresh();
    }
}

bool FileBrowser::refresh() {
    std::error_code ec;
    fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
    if (ec) {
        error = "Cannot read the folder " + dir.string() + ": " + ec.message();
        return false;
    }
    std::vector<Entry> list;
    for (; it != fs::directory_iterator(); it.increment(ec)) {
        if (ec) break;
        Entry e;
        e.name = it->path().filename().string();
        std::error_code ec2;
        e.isDir = it->is_directory(ec2);
        if (!e.isDir) e.size = it->file_size(ec2);
        if (ec2) e.size = 0;
        if (!e.name.empty() && e.name[0] == '.') continue;  // hidden files, as file managers do
        list.push_back(std::move(e));
        if (list.size() >= 20000) break;  // a huge folder stays responsive
    }
    std::sort(list.begin(), list.end(), [](const Entry& a, const Entry& b) {
        if (a.isDir != b.isDir) return a.isDir;
        return lower(a.name) < lower(b.name);
    });
    entries = std::move(list);
    error.clear();
    return true;
}

bool FileBrowser::navigate(const fs::path& folder) {
    fs::path target = withoutTrailingSlash(folder.is_absolute() ? folder.lexically_normal() : (dir / folder).lexically_normal());
    std::error_code ec;
    if (!fs::is_directory(target, ec)) {
        error = "Not a folder: " + target.string();
        return false;
    }
    const fs::path keep = dir;
    dir = target;
    if (!refresh()) {
        dir = keep;
        return false;
    }
    confirmOverwrite = false;
    return true;
}

bool FileBrowser::passes(const Entry& e) const {
    if (e.isDir || showAll || extensions.empty()) return true;
    const std::string ext = lower(fs::path(e.name).extension().string());
    return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

fs::path FileBrowser::target() const {
    fs::path typed = name;
    return (typed.is_absolute() ? typed : dir / typed).lexically_normal();
}

FileBrowser::Choice FileBrowser::choose() {
    std::string trimmed = name;
    while (!trimmed.empty() && (trimmed.back() == ' ' || trimmed.back() == '\t')) trimmed.pop_back();
    while (!trimmed.empty() && (trimmed.front() == ' ' || trimmed.front() == '\t')) trimmed.erase(trimmed.begin());
    name = trimmed;
    std::error_code ec;
    if (name.empty()) {
        if (mode == Mode::Folder) {
            rememberFolder(dir);
            return Choice::Chosen;  // the folder shown
        }
        error = mode == Mode::Save ? "Type a file name to save to" : "Choose a file";
        return Choice::Invalid;
    }
    const fs::path t = target();
    if (fs::is_directory(t, ec) && mode != Mode::Folder) {
        name.clear();
        return navigate(t) ? Choice::Navigated : Choice::Invalid;
    }
    if (mode == Mode::Open && !fs::exists(t, ec)) {
        error = "No such file: " + t.string();
        return Choice::Invalid;
    }
    if (mode != Mode::Open && !fs::is_directory(withoutTrailingSlash(t.parent_path()), ec)) {
        error = "The folder " + t.parent_path().string() + " does not exist";
        return Choice::Invalid;
    }
    if (mode == Mode::Save && fs::exists(t, ec) && !confirmOverwrite) {
        confirmOverwrite = true;
        return Choice::Confirm;
    }
    confirmOverwrite = false;
    error.clear();
    rememberFolder(withoutTrailingSlash(mode == Mode::Folder ? t.parent_path() : t.parent_path()));
    return Choice::Chosen;
}

void FileBrowser::rememberFolder(const fs::path& folder) {
    recentFolders.erase(std::remove(recentFolders.begin(), recentFolders.end(), folder), recentFolders.end());
    recentFolders.insert(recentFolders.begin(), folder);
    if (recentFolders.size() > kMaxRecentFolders) recentFolders.resize(kMaxRecentFolders);
}

FileBrowser::Result FileBrowser::draw(float scale, float listHeight, std::map<std::string, std::array<float, 4>>& widgets) {
    const ImVec4 dim(0.65f, 0.65f, 0.68f, 1.0f), red(1.0f, 0.42f, 0.38f, 1.0f), amber(1.0f, 0.78f, 0.3f, 1.0f);
    Result result = Result::None;
    if (ImGui::Button("Up")) up();
    note(widgets, "browser.up");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Parent folder");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(std::max(80.0f * scale, ImGui::GetContentRegionAvail().x - 90.0f * scale));
    std::string dirText = dir.string();
    if (ImGui::BeginCombo("##recent", dirText.c_str())) {
        for (const auto& f : recentFolders)
            if (ImGui::Selectable(f.string().c_str(), f == dir)) navigate(f);
        if (recentFolders.empty()) ImGui::TextDisabled("(no recent folders yet)");
        ImGui::EndCombo();
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Recent folders");
    ImGui::SameLine();
    std::string filter = extensions.empty() ? std::string("all files") : std::string();
    for (const auto& e : extensions) filter += (filter.empty() ? "*" : " *") + e;
    ImGui::Checkbox("All", &showAll);
    note(widgets, "browser.all");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Show every file, not only %s", filter.c_str());

    // The listing: folders first; a click on a folder opens it, on a file takes its name, a
    // double-click on a file chooses it.
    std::string navigateTo;
    bool chooseNow = false;
    ImGui::BeginChild("##entries", ImVec2(0, std::max(40.0f, listHeight)), true);
    size_t shown = 0;
    for (const auto& e : entries) {
        if (!passes(e)) continue;
        if (++shown > 4000) {
            ImGui::TextDisabled("... more (type a name)");
            break;
        }
        std::string label = e.isDir ? "[+] " + e.name + "/" : "    " + e.name;
        if (ImGui::Selectable(label.c_str(), !e.isDir && e.name == name, ImGuiSelectableFlags_AllowDoubleClick)) {
            if (e.isDir) navigateTo = e.name;
            else {
                name = e.name;
                confirmOverwrite = false;
                if (ImGui::IsMouseDoubleClicked(0)) chooseNow = true;
            }
        }
        note(widgets, "browser.entry." + e.name);
        if (!e.isDir) {
            ImGui::SameLine(std::max(ImGui::GetWindowWidth() - 90.0f * scale, ImGui::GetCursorPosX()));
            ImGui::TextColored(dim, "%s", sizeText(e.size).c_str());
        }
    }
    if (shown == 0) ImGui::TextColored(dim, "(no %s here)", filter.c_str());
    ImGui::EndChild();
    if (!navigateTo.empty()) navigate(navigateTo);

    ImGui::TextColored(dim, mode == Mode::Folder ? "Folder (typed or the one shown):" : "Name or path (a folder path opens it):");
    ImGui::SetNextItemWidth(-1);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    bool enter = inputString("##name", &name, ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll);
    note(widgets, "browser.name");
    if (ImGui::IsItemEdited()) confirmOverwrite = false;
    if (!error.empty()) ImGui::TextColored(red, "%s", error.c_str());

    if (confirmOverwrite) {
        ImGui::TextColored(amber, "%s already exists. Replace it?", target().filename().string().c_str());
        if (ImGui::Button("Overwrite")) chooseNow = true;
        note(widgets, "browser.overwrite");
        ImGui::SameLine();
        if (ImGui::Button("Keep it") || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) confirmOverwrite = false;
        note(widgets, "browser.keep");
    } else {
        if (ImGui::Button(mode == Mode::Save ? "Save" : mode == Mode::Folder ? "Use folder" : "Open", ImVec2(90 * scale, 0))) enter = true;
        note(widgets, "browser.ok");
        ImGui::SameLine();
        if (ImGui::Button("Cancel", ImVec2(90 * scale, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) result = Result::Cancelled;
        note(widgets, "browser.cancel");
        ImGui::SameLine();
        ImGui::TextColored(dim, "%s", filter.c_str());
    }
    if ((enter || chooseNow) && result == Result::None) {
        if (chooseNow && confirmOverwrite) {
            confirmOverwrite = false;
            rememberFolder(withoutTrailingSlash(target().parent_path()));
            result = Result::Chosen;
        } else {
            // Navigated: the field was cleared under ImGui's copy of it; Confirm: a double-click
            // on an existing file while saving asks first.
            const Choice c = choose();
            if (c == Choice::Chosen) result = Result::Chosen;
            else if (c == Choice::Navigated) ImGui::ClearActiveID();
        }
    }
    return result;
}

}  // namespace mar::ui
