#include "core/util/file_io.h"

#include <chrono>
#include <fstream>
#include <random>

namespace mar {


Status writeFileAtomic(const std::filesystem::path& path, std::string_view data) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path dir = path.parent_path();
    if (!dir.empty() && !fs::is_directory(dir, ec))
        return Status::error(Code::Io, "cannot write " + path.string() + ": folder does not exist");
    unsigned long long tag =
        static_cast<unsigned long long>(std::chrono::steady_clock::now().time_since_epoch().count()) ^
        (static_cast<unsigned long long>(std::random_device{}()) << 32);
    fs::path tmp = path;
    tmp += ".tmp-" + std::to_string(tag);
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) return Status::error(Code::Io, "cannot write " + path.string() + ": cannot create a temporary file there");
        out.write(data.data(), static_cast<std::streamsize>(data.size()));
        out.close();
        if (!out) {
            fs::remove(tmp, ec);
            return Status::error(Code::Io, "cannot write " + path.string() + ": write failed (disk full?)");
        }
    }
    fs::rename(tmp, path, ec);
    if (ec) {
        std::error_code ec2;
        fs::remove(tmp, ec2);
        return Status::error(Code::Io, "cannot write " + path.string() + ": " + ec.message());
    }
    return Status::ok();
}

Result<std::string> readFileText(const std::filesystem::path& path, uintmax_t maxBytes) {
    using R = Result<std::string>;
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) return R::error(Code::Io, "cannot read " + path.string() + ": is a folder");
    auto size = std::filesystem::file_size(path, ec);
    if (ec) return R::error(Code::Io, "cannot read " + path.string() + ": " + ec.message());
    if (size > maxBytes) return R::error(Code::Io, "cannot read " + path.string() + ": file is too large");
    std::ifstream in(path, std::ios::binary);
    if (!in) return R::error(Code::Io, "cannot open " + path.string());
    std::string text(static_cast<size_t>(size), '\0');
    in.read(text.data(), static_cast<std::streamsize>(size));
    if (in.gcount() != static_cast<std::streamsize>(size)) return R::error(Code::Io, "cannot read " + path.string() + ": short read");
    return text;
}

Status checkJsonDepth(std::string_view text, int maxDepth, const std::string& what) {
    int depth = 0;
    bool inString = false;
    for (size_t i = 0; i < text.size(); ++i) {
        char c = text[i];
        if (inString) {
            if (c == '\\') ++i;
            else if (c == '"') inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > maxDepth)
                return Status::error(Code::Parse, what + " nests deeper than " + std::to_string(maxDepth) + " levels (at byte " +
                                     std::to_string(i) + ")");
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return Status::ok();
}

}  // namespace mar
