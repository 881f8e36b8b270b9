// MotionRef: an immutable motion shared by handle, with a content hash computed once when it is
// made. Copying a document copies handles, not frames; caches and comparisons use the hash, so
// two different motions never share a cache entry and a copied one is still recognised.
#pragma once
#include <cstdint>
#include <memory>

#include "core/motion/motion.h"

namespace mar {

class MotionRef {
public:
    MotionRef() = default;
    MotionRef(Motion m);  // NOLINT: implicit, so `version.source = motion` reads naturally
    explicit operator bool() const { return ptr_ != nullptr; }
    const Motion& operator*() const { return *ptr_; }
    const Motion* operator->() const { return ptr_.get(); }
    const Motion* get() const { return ptr_.get(); }
    uint64_t hash() const { return hash_; }  // 0 when empty
    bool operator==(const MotionRef& o) const {
        return ptr_ == o.ptr_ || (ptr_ && o.ptr_ && hash_ == o.hash_ && ptr_->numFrames() == o.ptr_->numFrames());
    }

private:
    std::shared_ptr<const Motion> ptr_;
    uint64_t hash_ = 0;
};

// Hash of everything that defines a motion: fps, skeleton rest offsets and parents, frames
// (root and rotations), contacts. Never 0.
uint64_t contentHash(const Motion& m);

}  // namespace mar
