#include "core/motion/motion_ref.h"

#include "core/util/hash.h"

namespace mar {

uint64_t contentHash(const Motion& m) {
    Fnv1a h;
    h.pod(m.fps);
    for (const vec3& o : m.skeleton.offsets) h.pod(o);
    h.pod(m.frames.size());
    for (const Pose& p : m.frames) {
        h.pod(p.root);
        for (const quat& q : p.rot) h.pod(q);
    }
    h.pod(m.contacts.size());
    for (const FootContact& c : m.contacts) h.pod(c);
    return h.h ? h.h : 1;
}

MotionRef::MotionRef(Motion m) {
    hash_ = contentHash(m);
    ptr_ = std::make_shared<const Motion>(std::move(m));
}

}  // namespace mar
