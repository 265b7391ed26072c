#pragma once
// A small XML reader for the SVG documents the render library writes: elements with
// their attributes, children and text. Enough to read a picture back (the tests check
// what it shows, not the text it is written as); throws std::runtime_error on anything
// that is not well formed (an unclosed or mismatched element, a bad attribute).

#include <cstdlib>
#include <memory>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace vam::test {

struct SvgNode {
    std::string name;
    std::map<std::string, std::string> attributes;
    std::vector<std::unique_ptr<SvgNode>> children;
    std::string text;  ///< the text directly inside it, entities decoded
    const SvgNode* parent = nullptr;

    bool has(const std::string& key) const { return attributes.count(key) > 0; }
    std::string attr(const std::string& key) const {
        const auto it = attributes.find(key);
        if (it == attributes.end()) throw std::runtime_error("<" + name + "> has no attribute " + key);
        return it->second;
    }
    double number(const std::string& key) const {
        const std::string v = attr(key);
        char* end = nullptr;
        const double d = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end != '\0') throw std::runtime_error(key + "=\"" + v + "\" is not a number");
        return d;
    }
    /// All the text inside it and its descendants, in document order.
    std::string all_text() const {
        std::string out = text;
        for (const auto& c : children) out += c->all_text();
        return out;
    }
    /// Every descendant (itself included) named `tag`, in document order.
    std::vector<const SvgNode*> find_all(const std::string& tag) const {
        std::vector<const SvgNode*> out;
        collect(tag, out);
        return out;
    }
    /// The classes of the "class" attribute contain `c`.
    bool has_class(const std::string& c) const {
        if (!has("class")) return false;
        const std::string v = " " + attr("class") + " ";
        return v.find(" " + c + " ") != std::string::npos;
    }

private:
    void collect(const std::string& tag, std::vector<const SvgNode*>& out) const {
        if (name == tag) out.push_back(this);
        for (const auto& c : children) c->collect(tag, out);
    }
};

namespace svg_detail {

inline std::string decode(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] != '&') {
            out += s[i];
            continue;
        }
        const std::size_t semi = s.find(';', i);
        if (semi == std::string::npos) throw std::runtime_error("an unterminated entity in \"" + s + "\"");
        const std::string e = s.substr(i + 1, semi - i - 1);
        if (e == "amp") out += '&';
        else if (e == "lt") out += '<';
        else if (e == "gt") out += '>';
        else if (e == "quot") out += '"';
        else if (e == "apos") out += '\'';
        else throw std::runtime_error("an unknown entity &" + e + ";");
        i = semi;
    }
    return out;
}

inline bool is_space(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r'; }

}  // namespace svg_detail

/// The document's root element (the <svg>), after an optional <?xml ...?> declaration.
inline std::unique_ptr<SvgNode> parse_svg(const std::string& doc) {
    using svg_detail::decode;
    using svg_detail::is_space;
    auto root = std::make_unique<SvgNode>();  // a holder for the top-level element
    root->name = "#document";
    SvgNode* current = root.get();
    std::size_t i = 0;
    const auto fail = [&](const std::string& why) {
        throw std::runtime_error(why + " at offset " + std::to_string(i));
    };
    while (i < doc.size()) {
        if (doc[i] != '<') {
            const std::size_t next = doc.find('<', i);
            const std::string text = doc.substr(i, next == std::string::npos ? std::string::npos : next - i);
            if (current == root.get()) {
                if (text.find_first_not_of(" \n\t\r") != std::string::npos) fail("text outside the root element");
            } else {
                current->text += decode(text);
            }
            if (next == std::string::npos) break;
            i = next;
            continue;
        }
        if (doc.compare(i, 5, "<?xml") == 0) {
            const std::size_t end = doc.find("?>", i);
            if (end == std::string::npos) fail("an unterminated declaration");
            i = end + 2;
            continue;
        }
        if (doc.compare(i, 4, "<!--") == 0) {
            const std::size_t end = doc.find("-->", i);
            if (end == std::string::npos) fail("an unterminated comment");
            i = end + 3;
            continue;
        }
        if (doc.compare(i, 2, "</") == 0) {
            const std::size_t end = doc.find('>', i);
            if (end == std::string::npos) fail("an unterminated closing tag");
            const std::string name = doc.substr(i + 2, end - i - 2);
            if (current == root.get() || name != current->name)
                fail("</" + name + "> closes <" + current->name + ">");
            current = const_cast<SvgNode*>(current->parent);
            i = end + 1;
            continue;
        }
        // An opening tag: its name, then attributes name="value", then > or />.
        ++i;
        auto node = std::make_unique<SvgNode>();
        while (i < doc.size() && !is_space(doc[i]) && doc[i] != '>' && doc[i] != '/') node->name += doc[i++];
        if (node->name.empty()) fail("an element with no name");
        bool closed = false;
        for (;;) {
            while (i < doc.size() && is_space(doc[i])) ++i;
            if (i >= doc.size()) fail("an unterminated tag <" + node->name);
            if (doc[i] == '>') {
                ++i;
                break;
            }
            if (doc.compare(i, 2, "/>") == 0) {
                i += 2;
                closed = true;
                break;
            }
            const std::size_t eq = doc.find('=', i);
            if (eq == std::string::npos || eq + 1 >= doc.size() || doc[eq + 1] != '"') fail("a bad attribute");
            const std::string key = doc.substr(i, eq - i);
            const std::size_t close = doc.find('"', eq + 2);
            if (close == std::string::npos) fail("an unterminated attribute " + key);
            if (node->attributes.count(key)) fail("attribute " + key + " twice");
            node->attributes[key] = decode(doc.substr(eq + 2, close - eq - 2));
            i = close + 1;
        }
        if (current == root.get() && !root->children.empty()) fail("a second root element");
        node->parent = current;
        SvgNode* raw = node.get();
        current->children.push_back(std::move(node));
        if (!closed) current = raw;
    }
    if (current != root.get()) throw std::runtime_error("<" + current->name + "> is never closed");
    if (root->children.size() != 1) throw std::runtime_error("no root element");
    std::unique_ptr<SvgNode> svg = std::move(root->children.front());
    svg->parent = nullptr;
    return svg;
}

/// "x1,y1 x2,y2 ..." (a polyline's or polygon's points) as pairs.
inline std::vector<std::pair<double, double>> svg_points(const std::string& list) {
    std::vector<std::pair<double, double>> out;
    const char* p = list.c_str();
    for (;;) {
        while (*p == ' ') ++p;
        if (*p == '\0') break;
        char* end = nullptr;
        const double x = std::strtod(p, &end);
        if (end == p || *end != ',') throw std::runtime_error("bad points \"" + list + "\"");
        p = end + 1;
        const double y = std::strtod(p, &end);
        if (end == p) throw std::runtime_error("bad points \"" + list + "\"");
        out.emplace_back(x, y);
        p = end;
    }
    return out;
}

/// "translate(x,y)" (the start of a transform) as (x, y).
inline std::pair<double, double> svg_translate(const std::string& transform) {
    if (transform.compare(0, 10, "translate(") != 0) throw std::runtime_error("not a translation: " + transform);
    const char* p = transform.c_str() + 10;
    char* end = nullptr;
    const double x = std::strtod(p, &end);
    if (end == p || (*end != ',' && *end != ' ')) throw std::runtime_error("bad translation: " + transform);
    p = end + 1;
    const double y = std::strtod(p, &end);
    if (end == p || *end != ')') throw std::runtime_error("bad translation: " + transform);
    return {x, y};
}

}  // namespace vam::test
