#include "core/model/motion_model.h"

#include <algorithm>

namespace mar::model {

void ModelSet::add(ModelPtr m) {
    if (!m) return;
    for (auto& existing : models_)
        if (existing->id() == m->id()) {
            existing = std::move(m);
            return;
        }
    models_.push_back(std::move(m));
}

ModelPtr ModelSet::get(const std::string& name) const {
    if (name.empty()) return models_.empty() ? nullptr : models_.front();
    for (const auto& m : models_)
        if (m->id() == name) return m;
    return nullptr;
}

const MotionModel* ModelSet::find(const std::string& name) const { return get(name).get(); }

std::vector<std::string> ModelSet::names() const {
    std::vector<std::string> out;
    for (const auto& m : models_) out.push_back(m->id());
    return out;
}

bool ModelSet::setDefault(const std::string& name) {
    for (size_t i = 0; i < models_.size(); ++i)
        if (models_[i]->id() == name) {
            std::rotate(models_.begin(), models_.begin() + static_cast<long>(i), models_.begin() + static_cast<long>(i) + 1);
            return true;
        }
    return false;
}

std::string ModelSet::namesText() const {
    std::string s;
    for (const auto& m : models_) s += (s.empty() ? "" : ", ") + m->id();
    return s;
}

FirstCovering::FirstCovering(std::string id, std::vector<ModelPtr> order) : id_(std::move(id)) {
    for (auto& m : order)
        if (m) order_.push_back(std::move(m));
}

std::string FirstCovering::description() const {
    std::string s = "each step from the first model that covers its action:";
    for (const auto& m : order_) s += " " + m->id();
    return s;
}

std::string FirstCovering::cacheKey() const {
    std::string s = id_ + "(";
    for (size_t i = 0; i < order_.size(); ++i) s += (i ? "," : "") + order_[i]->cacheKey();
    return s + ")";
}

const MotionModel* FirstCovering::pick(const ActionSpec& spec) const {
    for (const auto& m : order_)
        if (m->covers(spec)) return m.get();
    return nullptr;
}

bool FirstCovering::covers(const ActionSpec& spec) const { return pick(spec) != nullptr; }

float FirstCovering::naturalDuration(const ActionSpec& spec) const {
    const MotionModel* m = pick(spec);
    return m ? m->naturalDuration(spec) : 2.0f;
}

std::string FirstCovering::chooses(const ActionSpec& spec) const {
    const MotionModel* m = pick(spec);
    return m ? m->chooses(spec) : std::string();
}

Result<StepMotion> FirstCovering::generate(const StepRequest& req) const {
    const MotionModel* m = pick(req.spec);
    if (!m) return Result<StepMotion>::error("no model covers the action '" + req.spec.action + "'");
    return m->generate(req);
}

}  // namespace mar::model
