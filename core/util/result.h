// Status / Result<T>: how core reports recoverable errors. No exception escapes core;
// a failed call carries one human-readable line that the CLI and UI show as is.
#pragma once
#include <optional>
#include <string>
#include <utility>

namespace mar {

class Status {
public:
    Status() = default;
    static Status ok() { return {}; }
    static Status error(std::string msg) {
        Status s;
        s.ok_ = false;
        s.msg_ = std::move(msg);
        return s;
    }
    bool isOk() const { return ok_; }
    explicit operator bool() const { return ok_; }
    const std::string& message() const { return msg_; }

private:
    bool ok_ = true;
    std::string msg_;
};

template <class T>
class Result {
public:
    Result(T v) : value_(std::move(v)) {}                      // NOLINT: implicit success
    Result(Status s) : status_(std::move(s)) {}                // NOLINT: implicit failure
    static Result error(std::string msg) { return Result(Status::error(std::move(msg))); }

    bool isOk() const { return value_.has_value(); }
    explicit operator bool() const { return isOk(); }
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
