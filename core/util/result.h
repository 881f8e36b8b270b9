// Status / Result<T>: how core reports recoverable errors. No exception escapes core;
// a failed call carries one human-readable line that the CLI and UI show as is, and a
// code that callers (and tests) branch on instead of the wording.
#pragma once
#include <optional>
#include <string>
#include <utility>

namespace mar {

// Kinds of failure. Kept small: a code says what the caller can do about it, the message
// says the details.
enum class Code {
    Ok,
    Failed,           // not classified (Status::error without a code)
    InvalidArgument,  // a request or option that makes no sense
    OutOfRange,       // a number outside its allowed range
    NotFound,         // an unknown name: action, model, joint, file entry
    Unsupported,      // a known but unhandled format, version or feature
    Parse,            // text that does not follow its grammar (BVH, JSON, ...)
    Corrupt,          // binary data that is truncated or inconsistent (npz, glb, ...)
    Io,               // the file system refused: open, read, write, rename
    Internal,         // a broken invariant inside core
};

// Stable lower-case name of a code, e.g. "out_of_range".
constexpr const char* codeName(Code c) {
    switch (c) {
        case Code::Ok: return "ok";
        case Code::Failed: return "failed";
        case Code::InvalidArgument: return "invalid_argument";
        case Code::OutOfRange: return "out_of_range";
        case Code::NotFound: return "not_found";
        case Code::Unsupported: return "unsupported";
        case Code::Parse: return "parse";
        case Code::Corrupt: return "corrupt";
        case Code::Io: return "io";
        case Code::Internal: return "internal";
    }
    return "failed";
}

class Status {
public:
    Status() = default;
    static Status ok() { return {}; }
    // An error must not carry Code::Ok; it is mapped to Code::Failed.
    static Status error(Code code, std::string msg) {
        Status s;
        s.code_ = code == Code::Ok ? Code::Failed : code;
        s.msg_ = std::move(msg);
        return s;
    }
    static Status error(std::string msg) { return error(Code::Failed, std::move(msg)); }
    bool isOk() const { return code_ == Code::Ok; }
    explicit operator bool() const { return isOk(); }
    Code code() const { return code_; }
    const std::string& message() const { return msg_; }

private:
    Code code_ = Code::Ok;
    std::string msg_;
};

template <class T>
class Result {
public:
    Result(T v) : value_(std::move(v)) {}                      // NOLINT: implicit success
    Result(Status s) : status_(std::move(s)) {}                // NOLINT: implicit failure
    static Result error(std::string msg) { return Result(Status::error(std::move(msg))); }
    static Result error(Code code, std::string msg) {
        return Result(Status::error(code, std::move(msg)));
    }

    bool isOk() const { return value_.has_value(); }
    explicit operator bool() const { return isOk(); }
    // Ok with a value; the status's code otherwise (Failed if built from an ok Status).
    Code code() const {
        if (isOk()) return Code::Ok;
        return status_.isOk() ? Code::Failed : status_.code();
    }
    const std::string& message() const { return status_.message(); }
    const Status& status() const { return status_; }

    T& value() & { return *value_; }
    const T& value() const& { return *value_; }
    T&& value() && { return std::move(*value_); }
    T* operator->() { return &*value_; }
    const T* operator->() const { return &*value_; }
    T& operator*() { return *value_; }
    const T& operator*() const { return *value_; }

private:
    std::optional<T> value_;
    Status status_;
};

}  // namespace mar
