#include "vam/base/json_document.hpp"

#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "vam/base/error.hpp"

namespace vam {

namespace {

/// Thrown from the parser callback to stop at the first offence; carries the reason.
struct Refusal {
    std::string reason;
};

}  // namespace

nlohmann::json parse_json_document(const std::string& text, const std::string& source) {
    using json = nlohmann::json;
    if (text.size() > kMaxJsonBytes) {
        throw_invalid(source, "is larger than " + std::to_string(kMaxJsonBytes >> 20) + " MiB, the size limit of a JSON document");
    }
    // The parser calls back at every event: the depth is checked before a nested value
    // is built, and each open object keeps the keys seen so far.
    std::vector<std::set<std::string>> keys;
    const json::parser_callback_t check = [&keys](int depth, json::parse_event_t event, json& parsed) {
        switch (event) {
            case json::parse_event_t::object_start:
            case json::parse_event_t::array_start:
                if (depth >= kMaxJsonDepth) {
                    throw Refusal{"nests deeper than " + std::to_string(kMaxJsonDepth) + " levels, the depth limit"};
                }
                if (event == json::parse_event_t::object_start) keys.emplace_back();
                break;
            case json::parse_event_t::object_end:
                if (!keys.empty()) keys.pop_back();
                break;
            case json::parse_event_t::key: {
                const std::string& key = parsed.get_ref<const std::string&>();
                if (!keys.empty() && !keys.back().insert(key).second) throw Refusal{"repeats the key \"" + key + "\""};
                break;
            }
            default:
                break;
        }
        return true;
    };
    try {
        return json::parse(text, check);
    } catch (const Refusal& r) {
        throw_invalid(source, r.reason);
    } catch (const json::exception& e) {
        throw_invalid(source, std::string("malformed JSON: ") + e.what());
    }
}

nlohmann::json parse_json_object(const std::string& text, const std::string& source) {
    nlohmann::json j = parse_json_document(text, source);
    if (!j.is_object()) throw_invalid(source, "must be a JSON object");
    return j;
}

}  // namespace vam
