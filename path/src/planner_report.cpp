#include "vam/path/planner_report.hpp"

#include <utility>

namespace vam {

PlannerReport::Entry& PlannerReport::slot(std::string_view key) {
    for (Entry& e : entries_)
        if (e.key == key) return e;
    entries_.emplace_back();
    entries_.back().key = std::string(key);
    return entries_.back();
}

PlannerReport::Entry& PlannerReport::set_number(std::string_view key, double value, bool in_document) {
    Entry& e = slot(key);
    e = Entry{e.key, Entry::Kind::Number, value, 0, {}, {}, in_document};
    return e;
}

PlannerReport::Entry& PlannerReport::set_integer(std::string_view key, std::int64_t value, bool in_document) {
    Entry& e = slot(key);
    e = Entry{e.key, Entry::Kind::Integer, 0.0, value, {}, {}, in_document};
    return e;
}

PlannerReport::Entry& PlannerReport::set_text(std::string_view key, std::string value, bool in_document) {
    Entry& e = slot(key);
    e = Entry{e.key, Entry::Kind::Text, 0.0, 0, std::move(value), {}, in_document};
    return e;
}

void PlannerReport::set_group(std::string_view key, const PlannerReport& members, bool in_document) {
    Entry& e = slot(key);
    e = Entry{e.key, Entry::Kind::Group, 0.0, 0, {}, members.entries_, in_document};
}

PlannerReport PlannerReport::group(std::string_view key) const {
    PlannerReport out;
    if (const Entry* e = find(key); e && e->kind == Entry::Kind::Group) out.entries_ = e->group;
    return out;
}

const PlannerReport::Entry* PlannerReport::find(std::string_view key) const {
    for (const Entry& e : entries_)
        if (e.key == key) return &e;
    return nullptr;
}

double PlannerReport::number(std::string_view key, double fallback) const {
    const Entry* e = find(key);
    if (!e) return fallback;
    if (e->kind == Entry::Kind::Number) return e->number;
    if (e->kind == Entry::Kind::Integer) return static_cast<double>(e->integer);
    return fallback;
}

std::int64_t PlannerReport::integer(std::string_view key, std::int64_t fallback) const {
    const Entry* e = find(key);
    return e && e->kind == Entry::Kind::Integer ? e->integer : fallback;
}

std::string PlannerReport::text(std::string_view key, std::string fallback) const {
    const Entry* e = find(key);
    return e && e->kind == Entry::Kind::Text ? e->text : std::move(fallback);
}

}  // namespace vam
