// The prepared roadmap file (docs/planner.md, "Prepared roadmaps: the file"): little
// endian, magic and version first, sizes in the header checked against the file's
// length before anything is allocated, an FNV-1a-64 checksum over everything before it.
// Nothing in it depends on the clock: a roadmap built from a sample count is the same
// file, byte for byte, for the same seed and settings.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "prepared_roadmap_data.hpp"
#include "vam/kinematics/error.hpp"
#include "vam/kinematics/input_file.hpp"
#include "vam/kinematics/number_text.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace vam::planner {
namespace {

constexpr char kMagic[8] = {'V', 'A', 'M', 'R', 'M', 'A', 'P', '\0'};
// magic, version, 4 sizes (u64), 6 f64, 4 u32 (index, seed, neighbours, flags: bit 0 the memory
// budget stopped the build, bits 8-31 the scene repairs since), samples (u64).
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 * 8 + 6 * 8 + 4 * 4 + 8;
constexpr std::size_t kPoseBytes = 3 * 8 + 1;
constexpr std::size_t kEdgeBytes = 2 * 4 + 1;
constexpr std::size_t kChecksumBytes = 8;

std::uint64_t fnv1a64(const char* data, std::size_t size) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (std::size_t i = 0; i < size; ++i) {
        h ^= static_cast<unsigned char>(data[i]);
        h *= 0x100000001b3ull;
    }
    return h;
}

struct Writer {
    std::string out;
    void u(std::uint64_t v, int bytes) {
        for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
    }
    void u8(std::uint8_t v) { u(v, 1); }
    void u32(std::uint32_t v) { u(v, 4); }
    void u64(std::uint64_t v) { u(v, 8); }
    void f64(double v) {
        std::uint64_t bits;
        std::memcpy(&bits, &v, 8);
        u64(bits);
    }
};

/// Reads in order; the caller has checked the whole size before the first read.
struct Reader {
    const std::string& in;
    std::size_t at = 0;
    std::uint64_t u(int bytes) {
        std::uint64_t v = 0;
        for (int i = 0; i < bytes; ++i) v |= std::uint64_t(static_cast<unsigned char>(in[at + i])) << (8 * i);
        at += static_cast<std::size_t>(bytes);
        return v;
    }
    std::uint8_t u8() { return static_cast<std::uint8_t>(u(1)); }
    std::uint32_t u32() { return static_cast<std::uint32_t>(u(4)); }
    std::uint64_t u64() { return u(8); }
    double f64() {
        const std::uint64_t bits = u64();
        double v;
        std::memcpy(&v, &bits, 8);
        return v;
    }
    std::string bytes(std::size_t n) {
        std::string s = in.substr(at, n);
        at += n;
        return s;
    }
};

std::string scene_json(const PlanningSettings& s) { return s.scene ? s.scene->to_json() : std::string(); }

/// The top-level keys of two JSON documents that differ, e.g. "proximal_lengths".
std::string differing_keys(const std::string& a, const std::string& b) {
    std::string keys;
    try {
        const nlohmann::json ja = nlohmann::json::parse(a), jb = nlohmann::json::parse(b);
        for (const auto& [key, value] : ja.items())
            if (!jb.contains(key) || jb[key] != value) keys += (keys.empty() ? "" : ", ") + key;
        for (const auto& [key, value] : jb.items())
            if (!ja.contains(key)) keys += (keys.empty() ? "" : ", ") + key;
    } catch (const nlohmann::json::exception&) {
    }
    return keys;
}

}  // namespace

std::string PreparedRoadmap::difference(const PlanningSettings& s) const {
    const PlanningSettings& r = data_->settings;
    const std::string g = s.mechanism.geometry().to_json(), rg = r.mechanism.geometry().to_json();
    if (g != rg) {
        const std::string keys = differing_keys(rg, g);
        return "geometry: the roadmap was built for another geometry" + (keys.empty() ? "" : " (differs in " + keys + ")");
    }
    const auto value = [](const char* name, double built, double given) {
        return built == given ? std::string()
                              : std::string(name) + ": the roadmap was built for " + number_text(built) + ", not " +
                                    number_text(given);
    };
    for (const std::string& d :
         {value("min_inv_kappa", r.thresholds.min_inv_kappa, s.thresholds.min_inv_kappa),
          value("max_psi_deg", r.thresholds.max_psi_deg, s.thresholds.max_psi_deg),
          value("inv_kappa_margin", r.inv_kappa_margin, s.inv_kappa_margin),
          value("psi_margin_deg", r.psi_margin_deg, s.psi_margin_deg),
          value("torque_margin", r.torque_margin, s.torque_margin), value("check_step", r.check_step, s.check_step),
          value("index length", r.index.normalizing_length, s.index.normalizing_length)})
        if (!d.empty()) return d;
    if (r.index.index != s.index.index)
        return "index: the roadmap was built for " + to_string(r.index.index) + ", not " + to_string(s.index.index);
    const std::string sc = scene_json(s), rsc = scene_json(r);
    if (sc != rsc) {
        if (rsc.empty()) return "scene: the roadmap was built without a scene";
        if (sc.empty()) return "scene: the roadmap was built for a scene; give it with --scene";
        return "scene: the roadmap was built for another scene";
    }
    return {};
}

std::string PreparedRoadmap::to_bytes() const {
    const Data& d = *data_;
    const std::string geometry = d.settings.mechanism.geometry().to_json(), scene = scene_json(d.settings);
    Writer w;
    w.out.append(kMagic, 8);
    w.u32(kRoadmapFormatVersion);
    w.u64(geometry.size());
    w.u64(scene.size());
    w.u64(d.poses.size());
    w.u64(d.edges.size());
    w.f64(d.settings.thresholds.min_inv_kappa);
    w.f64(d.settings.thresholds.max_psi_deg);
    w.f64(d.settings.inv_kappa_margin);
    w.f64(d.settings.psi_margin_deg);
    w.f64(d.settings.check_step);
    w.f64(d.settings.index.normalizing_length);
    w.u32(d.settings.index.index == ConditionIndex::J ? 0 : 1);
    w.u32(d.seed);
    w.u32(static_cast<std::uint32_t>(d.neighbours));
    w.u32((d.stats.memory_limited ? 1u : 0u) | std::min<std::uint32_t>(d.stats.repairs, 0xFFFFFFu) << 8);  // flags
    w.u64(d.stats.samples);
    w.out += geometry;
    w.out += scene;
    for (std::size_t i = 0; i < d.poses.size(); ++i) {
        w.f64(d.poses[i].x);
        w.f64(d.poses[i].y);
        w.f64(d.poses[i].phi);
        w.u8(d.modes[i]);
    }
    for (const StoredEdge& e : d.edges) {
        w.u32(e.a);
        w.u32(e.b);
        w.u8(e.modes);
    }
    w.u64(fnv1a64(w.out.data(), w.out.size()));
    return w.out;
}

PreparedRoadmap PreparedRoadmap::from_bytes(const std::string& in, const std::string& source) {
    const auto fail = [&source](const std::string& why) { throw_invalid(source, why); };
    const std::size_t size = in.size();
    if (size < 12) fail("truncated: " + std::to_string(size) + " bytes, not even a roadmap header");
    if (std::memcmp(in.data(), kMagic, 8) != 0) fail("not a roadmap file (no VAMRMAP magic at its start)");
    Reader r{in, 8};
    const std::uint32_t version = r.u32();
    if (version != kRoadmapFormatVersion)
        fail("format version " + std::to_string(version) + ", this program reads " + std::to_string(kRoadmapFormatVersion));
    if (size < kHeaderBytes + kChecksumBytes)
        fail("truncated: " + std::to_string(size) + " bytes, the header alone needs " +
             std::to_string(kHeaderBytes + kChecksumBytes));
    const std::uint64_t geometry_size = r.u64(), scene_size = r.u64(), pose_count = r.u64(), edge_count = r.u64();
    // Each count bounded by the file before any product, so nothing below can overflow.
    const std::uint64_t room = size - kHeaderBytes - kChecksumBytes;
    if (geometry_size > room || scene_size > room || pose_count > room / kPoseBytes || edge_count > room / kEdgeBytes ||
        geometry_size + scene_size + pose_count * kPoseBytes + edge_count * kEdgeBytes > room)
        fail("truncated: the header announces " + std::to_string(pose_count) + " poses and " +
             std::to_string(edge_count) + " edges, more than the file's " + std::to_string(size) + " bytes hold");
    const std::uint64_t expected = kHeaderBytes + geometry_size + scene_size + pose_count * kPoseBytes +
                                   edge_count * kEdgeBytes + kChecksumBytes;
    if (expected != size)
        fail(std::to_string(size - expected) + " bytes after the checksum (the header announces " +
             std::to_string(expected) + " bytes)");
    Reader tail{in, size - kChecksumBytes};
    const std::uint64_t stored = tail.u64(), actual = fnv1a64(in.data(), size - kChecksumBytes);
    if (stored != actual) fail("checksum mismatch: the file is corrupt");

    auto data = std::make_shared<Data>();
    PlanningSettings& s = data->settings;
    s.thresholds.min_inv_kappa = r.f64();
    s.thresholds.max_psi_deg = r.f64();
    s.inv_kappa_margin = r.f64();
    s.psi_margin_deg = r.f64();
    s.check_step = r.f64();
    s.index.normalizing_length = r.f64();
    const std::uint32_t index = r.u32();
    if (index > 1) fail("unknown condition index code " + std::to_string(index));
    s.index.index = index == 0 ? ConditionIndex::J : ConditionIndex::A;
    data->seed = r.u32();
    const std::uint32_t neighbours = r.u32();
    if (neighbours < 1 || neighbours > 1000) fail("neighbour count " + std::to_string(neighbours) + " out of range 1-1000");
    data->neighbours = static_cast<int>(neighbours);
    const std::uint32_t flags = r.u32();
    if ((flags & 0xFEu) != 0) fail("unknown flags " + std::to_string(flags & 0xFEu) + " in the header");
    data->stats.memory_limited = (flags & 1u) != 0;
    data->stats.repairs = flags >> 8;
    data->stats.samples = r.u64();
    try {
        s.mechanism = Mechanism(Geometry::from_json(r.bytes(geometry_size), source + " geometry"));
        const std::string scene = r.bytes(scene_size);
        if (!scene.empty()) s.scene = std::make_shared<const Scene>(Scene::from_json(scene, source + " scene"));
        s.validate();
    } catch (const Error& e) {
        fail(std::string("bad fingerprint: ") + e.what());
    }
    const Box2 box = s.mechanism.reachable_box();
    std::size_t switch_arc_count = 0, motion_arc_count = 0;
    data->poses.resize(pose_count);
    data->modes.resize(pose_count);
    for (std::size_t i = 0; i < pose_count; ++i) {
        Pose& p = data->poses[i];
        p.x = r.f64();
        p.y = r.f64();
        p.phi = r.f64();
        data->modes[i] = r.u8();
        // A roadmap's poses are drawn in the reachable box and phi in [-pi, pi]: anything
        // else (an infinite or far-away pose would make the metric overflow) is damage.
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.phi))
            fail("pose " + std::to_string(i) + " is not finite");
        if (p.x < box.lo.x() || p.x > box.hi.x() || p.y < box.lo.y() || p.y > box.hi.y() || std::abs(p.phi) > kPi)
            fail("pose " + std::to_string(i) + " lies outside the mechanism's reachable box or phi range");
        if (data->modes[i] == 0) fail("pose " + std::to_string(i) + " is valid in no mode");
        const std::size_t count = static_cast<std::size_t>(__builtin_popcount(data->modes[i]));
        switch_arc_count += count * (count - 1);
    }
    data->edges.resize(edge_count);
    for (std::size_t i = 0; i < edge_count; ++i) {
        StoredEdge& e = data->edges[i];
        e.a = r.u32();
        e.b = r.u32();
        e.modes = r.u8();
        if (e.a >= pose_count || e.b >= pose_count || e.a == e.b)
            fail("edge " + std::to_string(i) + " joins poses " + std::to_string(e.a) + " and " + std::to_string(e.b) +
                 " (" + std::to_string(pose_count) + " poses)");
        if (e.modes == 0 || (e.modes & ~(data->modes[e.a] & data->modes[e.b])) != 0)
            fail("edge " + std::to_string(i) + " has modes not valid at both its poses");
        motion_arc_count += 2 * static_cast<std::size_t>(__builtin_popcount(e.modes));
    }
    // The search graph's arc indices are 32 bits (a build stops before that).
    if (motion_arc_count + switch_arc_count > kMaxArcs)
        fail(std::to_string(motion_arc_count + switch_arc_count) + " search arcs, more than the " +
             std::to_string(kMaxArcs) + " a roadmap may hold");
    data->derive();
    return PreparedRoadmap(std::move(data));
}

PreparedRoadmap PreparedRoadmap::load(const std::string& path) { return from_bytes(read_input_file(path), path); }

}  // namespace vam::planner
