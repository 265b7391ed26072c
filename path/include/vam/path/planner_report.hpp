#pragma once
// What a planner reports of its own run beside the path it returns: figures the path
// layer gives no meaning to (a planner's memory estimate, the lattice's spacing, the
// duration objective's choice). The planner that fills them gives them their meaning
// and typed accessors (vam/planner/plan_report.hpp); plan.json writes them as they are
// (docs/conventions.md section 6).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vam {

class PlannerReport {
public:
    /// One named figure: a number, an integer, a text or a group of named figures.
    struct Entry {
        enum class Kind { Number, Integer, Text, Group };
        std::string key;
        Kind kind = Kind::Number;
        double number = 0.0;
        std::int64_t integer = 0;
        std::string text;
        std::vector<Entry> group;  ///< the members of a group, in the order they were set
        /// False for a figure kept for the caller only (a timing of the run), which
        /// plan.json leaves out.
        bool in_document = true;
    };

    /// Sets `key` (replacing a figure of that name, kept in place) and returns it.
    Entry& set_number(std::string_view key, double value, bool in_document = true);
    Entry& set_integer(std::string_view key, std::int64_t value, bool in_document = true);
    Entry& set_text(std::string_view key, std::string value, bool in_document = true);
    /// The members of the group `key` (none when there is no such group).
    PlannerReport group(std::string_view key) const;
    void set_group(std::string_view key, const PlannerReport& members, bool in_document = true);

    /// The figure `key` of this level, or nullptr.
    const Entry* find(std::string_view key) const;
    /// The value of `key` when it is there with that kind, else `fallback`.
    double number(std::string_view key, double fallback = 0.0) const;
    std::int64_t integer(std::string_view key, std::int64_t fallback = 0) const;
    std::string text(std::string_view key, std::string fallback = {}) const;
    bool has(std::string_view key) const { return find(key) != nullptr; }

    const std::vector<Entry>& entries() const { return entries_; }
    bool empty() const { return entries_.empty(); }

private:
    Entry& slot(std::string_view key);
    std::vector<Entry> entries_;
};

}  // namespace vam
