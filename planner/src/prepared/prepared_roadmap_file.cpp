// The prepared roadmap file (docs/planner.md, "Prepared roadmaps: the file"): little
// endian, magic and version first, sizes in the header checked against the file's
// length before anything is allocated, an XXH3-64 checksum over everything before it
// (version 1 had FNV-1a-64, which one byte at a time took a third of a load).
// Nothing in it depends on the clock: a roadmap built from a sample count is the same
// file, byte for byte, for the same seed and settings.
//
// A load reads the file in blocks, once (the edges twice, see below), checking and
// hashing each block as it arrives and filling the roadmap's final arrays in place: no
// copy of the file is held, and nothing is built from the poses' geometry but the k-d
// tree (docs/planner.md, "Loading").

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <functional>
#include <new>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

// xxHash compiled into this file (Debian: libxxhash-dev), so that nothing links it.
#define XXH_INLINE_ALL
#include <xxhash.h>

#include "prepared_roadmap_data.hpp"
#include "vam/base/error.hpp"
#include "vam/base/input_file.hpp"
#include "vam/base/number_text.hpp"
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

/// The file's checksum, fed in pieces (XXH3-64 with seed 0).
class Checksum {
public:
    Checksum() : state_(XXH3_createState()) {
        if (state_ == nullptr || XXH3_64bits_reset(state_) != XXH_OK) throw std::bad_alloc();
    }
    ~Checksum() { XXH3_freeState(state_); }
    Checksum(const Checksum&) = delete;
    Checksum& operator=(const Checksum&) = delete;
    void add(const char* data, std::size_t size) { XXH3_64bits_update(state_, data, size); }
    std::uint64_t value() const { return XXH3_64bits_digest(state_); }

private:
    XXH3_state_t* state_;
};

/// Sizes `v` to `n` elements, first asking the kernel for huge pages where its buffer
/// spans them (a hint; ignored where transparent huge pages are off). A fresh process
/// otherwise takes a page fault per 4 KiB of the roadmap's arrays, which on the default
/// file cost about a fifth of a load (docs/planner.md, "Loading").
template <class T>
void resize_on_huge_pages(std::vector<T>& v, std::size_t n) {
    constexpr std::size_t kHuge = std::size_t{2} << 20;
    v.reserve(n);
#ifdef MADV_HUGEPAGE
    const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
    const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1), last = (begin + n * sizeof(T)) & ~(kHuge - 1);
    if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#endif
    v.resize(n);
}

/// A quick hash of a block (8 bytes a step), to tell that a file's edges read the same
/// twice; not the file's checksum.
std::uint64_t reread_hash(const char* data, std::size_t size, std::uint64_t h) {
    std::size_t i = 0;
    for (; i + 8 <= size; i += 8) {
        std::uint64_t w;
        std::memcpy(&w, data + i, 8);
        h = (h ^ w) * 0x9E3779B97F4A7C15ull;
        h ^= h >> 29;
    }
    for (; i < size; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 0x100000001b3ull;
    return h;
}

std::uint64_t read_le(const char* p, int bytes) {
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= std::uint64_t(static_cast<unsigned char>(p[i])) << (8 * i);
    return v;
}
double read_le_f64(const char* p) {
    const std::uint64_t bits = read_le(p, 8);
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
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

/// Random access to a roadmap's bytes (a string's, or an open file's): n bytes at `at`.
using RoadmapFetch = std::function<void(char* out, std::size_t n, std::uint64_t at)>;

constexpr std::size_t kBlockRecords = 4096;  ///< poses or edges read, checked and hashed at a time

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

std::uint64_t roadmap_checksum(const char* data, std::size_t size) { return XXH3_64bits(data, size); }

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
    if (r.index.index != s.index.index)
        return "index: the roadmap was built for " + to_string(r.index.index) + ", not " + to_string(s.index.index);
    for (const std::string& d :
         {value("min_inv_kappa", r.thresholds.min_inv_kappa, s.thresholds.min_inv_kappa),
          value("max_psi_deg", r.thresholds.max_psi_deg, s.thresholds.max_psi_deg),
          value("inv_kappa_margin", r.inv_kappa_margin, s.inv_kappa_margin),
          value("psi_margin_deg", r.psi_margin_deg, s.psi_margin_deg),
          value("torque_margin", r.torque_margin, s.torque_margin), value("check_step", r.check_step, s.check_step),
          // The length in use: 0 means the index's default (rho for J), so 0 and rho agree.
          value("index length", r.index.length(r.mechanism), s.index.length(s.mechanism))})
        if (!d.empty()) return d;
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
    w.u64(d.edge_count());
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
    d.for_each_edge([&w](const StoredEdge& e) {
        w.u32(e.a);
        w.u32(e.b);
        w.u8(e.modes);
    });
    w.u64(roadmap_checksum(w.out.data(), w.out.size()));
    return w.out;
}

namespace {

/// The roadmap in `size` bytes read through `fetch` (PreparedRoadmap::from_bytes's contract).
std::shared_ptr<PreparedRoadmap::Data> read_roadmap(std::uint64_t size, const RoadmapFetch& fetch,
                                                    const std::string& source) {
    const auto fail = [&source](const std::string& why) { throw_invalid(source, why); };
    if (size < 12) fail("truncated: " + std::to_string(size) + " bytes, not even a roadmap header");
    char head[kHeaderBytes];
    fetch(head, static_cast<std::size_t>(std::min<std::uint64_t>(size, kHeaderBytes)), 0);
    if (std::memcmp(head, kMagic, 8) != 0) fail("not a roadmap file (no VAMRMAP magic at its start)");
    const std::uint32_t version = static_cast<std::uint32_t>(read_le(head + 8, 4));
    if (version != kRoadmapFormatVersion)
        fail("format version " + std::to_string(version) + ", this program reads " + std::to_string(kRoadmapFormatVersion));
    if (size < kHeaderBytes + kChecksumBytes)
        fail("truncated: " + std::to_string(size) + " bytes, the header alone needs " +
             std::to_string(kHeaderBytes + kChecksumBytes));
    const std::uint64_t geometry_size = read_le(head + 12, 8), scene_size = read_le(head + 20, 8), pose_count = read_le(head + 28, 8),
                        edge_count = read_le(head + 36, 8);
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
    char tail[kChecksumBytes];
    fetch(tail, kChecksumBytes, size - kChecksumBytes);
    const std::uint64_t stored = read_le(tail, 8);

    // Every check below records the first defect and reads on: the checksum is known only
    // at the end, and a damaged file is reported as such, a forged one (its checksum
    // right) by its first defect. After a defect the bytes are only hashed.
    std::string defect;
    const auto defer = [&defect](const std::string& why) {
        if (defect.empty()) defect = why;
    };
    Checksum hash;
    hash.add(head, kHeaderBytes);
    auto data = std::make_shared<PreparedRoadmap::Data>();
    PlanningSettings& s = data->settings;
    s.thresholds.min_inv_kappa = read_le_f64(head + 44);
    s.thresholds.max_psi_deg = read_le_f64(head + 52);
    s.inv_kappa_margin = read_le_f64(head + 60);
    s.psi_margin_deg = read_le_f64(head + 68);
    s.check_step = read_le_f64(head + 76);
    s.index.normalizing_length = read_le_f64(head + 84);
    const std::uint32_t index = static_cast<std::uint32_t>(read_le(head + 92, 4));
    if (index > 1) defer("unknown condition index code " + std::to_string(index));
    s.index.index = index == 0 ? ConditionIndex::J : ConditionIndex::A;
    data->seed = static_cast<std::uint32_t>(read_le(head + 96, 4));
    const std::uint32_t neighbours = static_cast<std::uint32_t>(read_le(head + 100, 4));
    if (neighbours < 1 || neighbours > 1000)
        defer("neighbour count " + std::to_string(neighbours) + " out of range 1-1000");
    data->neighbours = static_cast<int>(std::min<std::uint32_t>(neighbours, 1000));
    const std::uint32_t flags = static_cast<std::uint32_t>(read_le(head + 104, 4));
    if ((flags & 0xFEu) != 0) defer("unknown flags " + std::to_string(flags & 0xFEu) + " in the header");
    data->stats.memory_limited = (flags & 1u) != 0;
    data->stats.repairs = flags >> 8;
    data->stats.samples = read_le(head + 108, 8);

    std::string fingerprint(static_cast<std::size_t>(geometry_size + scene_size), '\0');
    fetch(fingerprint.data(), fingerprint.size(), kHeaderBytes);
    hash.add(fingerprint.data(), fingerprint.size());
    if (defect.empty()) {
        try {
            s.mechanism = Mechanism(Geometry::from_json(fingerprint.substr(0, geometry_size), source + " geometry"));
            const std::string scene = fingerprint.substr(geometry_size);
            if (!scene.empty()) s.scene = std::make_shared<const Scene>(Scene::from_json(scene, source + " scene"));
            s.validate();
        } catch (const Error& e) {
            defer(std::string("bad fingerprint: ") + e.what());
        }
    }
    fingerprint = {};

    const std::uint64_t pose_at = kHeaderBytes + geometry_size + scene_size;
    const std::uint64_t edge_at = pose_at + pose_count * kPoseBytes;
    std::vector<char> block(kBlockRecords * std::max(kPoseBytes, kEdgeBytes));
    const Box2 box = defect.empty() ? s.mechanism.reachable_box() : Box2{};
    std::size_t switch_arc_count = 0, motion_arc_count = 0;
    resize_on_huge_pages(data->poses, pose_count);  // both bounded by the file's size (checked above)
    data->modes.resize(pose_count);
    for (std::uint64_t first = 0; first < pose_count; first += kBlockRecords) {
        const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kBlockRecords, pose_count - first));
        fetch(block.data(), n * kPoseBytes, pose_at + first * kPoseBytes);
        hash.add(block.data(), n * kPoseBytes);
        for (std::size_t k = 0; k < n && defect.empty(); ++k) {
            const char* r = block.data() + k * kPoseBytes;
            const std::size_t i = static_cast<std::size_t>(first) + k;
            Pose& p = data->poses[i];
            p = Pose{read_le_f64(r), read_le_f64(r + 8), read_le_f64(r + 16)};
            const std::uint8_t modes = static_cast<std::uint8_t>(r[24]);
            data->modes[i] = modes;
            // A roadmap's poses are drawn in the reachable box and phi in [-pi, pi]:
            // anything else (an infinite or far-away pose would make the metric overflow)
            // is damage.
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.phi))
                defer("pose " + std::to_string(i) + " is not finite");
            else if (p.x < box.lo.x() || p.x > box.hi.x() || p.y < box.lo.y() || p.y > box.hi.y() ||
                     std::abs(p.phi) > kPi)
                defer("pose " + std::to_string(i) + " lies outside the mechanism's reachable box or phi range");
            else if (modes == 0)
                defer("pose " + std::to_string(i) + " is valid in no mode");
            const std::size_t count = static_cast<std::size_t>(mode_count(modes));
            switch_arc_count += count * (count - (count > 0 ? 1 : 0));
        }
    }

    // The edges twice: once to check and count each pose's edge ends, once to place them
    // (the adjacency's arrays are allocated once, at their final size). The second pass
    // checks that it read what the first did.
    std::vector<std::uint32_t>& adjacency = data->adjacency;
    adjacency.assign(static_cast<std::size_t>(pose_count) + 1, 0);
    std::uint64_t first_read = 0, previous_b = 0;
    for (std::uint64_t first = 0; first < edge_count; first += kBlockRecords) {
        const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kBlockRecords, edge_count - first));
        fetch(block.data(), n * kEdgeBytes, edge_at + first * kEdgeBytes);
        hash.add(block.data(), n * kEdgeBytes);
        first_read = reread_hash(block.data(), n * kEdgeBytes, first_read);
        for (std::size_t k = 0; k < n && defect.empty(); ++k) {
            const char* r = block.data() + k * kEdgeBytes;
            const std::uint64_t i = first + k;
            const std::uint32_t a = static_cast<std::uint32_t>(read_le(r, 4)), b = static_cast<std::uint32_t>(read_le(r + 4, 4));
            const std::uint8_t modes = static_cast<std::uint8_t>(r[8]);
            if (a >= pose_count || b >= pose_count || a == b) {
                defer("edge " + std::to_string(i) + " joins poses " + std::to_string(a) + " and " + std::to_string(b) +
                      " (" + std::to_string(pose_count) + " poses)");
            } else if (modes == 0 || (modes & ~(data->modes[a] & data->modes[b])) != 0) {
                defer("edge " + std::to_string(i) + " has modes not valid at both its poses");
            } else if (a > b || b < previous_b) {
                defer("edge " + std::to_string(i) + " (poses " + std::to_string(a) + " and " + std::to_string(b) +
                      ") is out of order: each edge joins a pose to an earlier one, the edges in order of the later");
            } else {
                previous_b = b;
                ++adjacency[a + 1];
                ++adjacency[b + 1];
                motion_arc_count += 2 * static_cast<std::size_t>(mode_count(modes));
            }
        }
    }
    if (hash.value() != stored) fail("checksum mismatch: the file is corrupt");
    if (!defect.empty()) fail(defect);
    // The search's arc and vertex indices are 32 bits (a build stops before that).
    if (motion_arc_count + switch_arc_count > kMaxArcs)
        fail(std::to_string(motion_arc_count + switch_arc_count) + " search arcs, more than the " +
             std::to_string(kMaxArcs) + " a roadmap may hold");

    for (std::size_t p = 0; p < pose_count; ++p) adjacency[p + 1] += adjacency[p];
    const std::size_t ends = static_cast<std::size_t>(2 * edge_count);
    resize_on_huge_pages(data->neighbour, ends);
    resize_on_huge_pages(data->neighbour_modes, ends);
    std::uint64_t second_read = 0;
    for (std::uint64_t first = 0; first < edge_count; first += kBlockRecords) {
        const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kBlockRecords, edge_count - first));
        fetch(block.data(), n * kEdgeBytes, edge_at + first * kEdgeBytes);
        second_read = reread_hash(block.data(), n * kEdgeBytes, second_read);
        for (std::size_t k = 0; k < n; ++k) {
            const char* r = block.data() + k * kEdgeBytes;
            const std::uint32_t a = static_cast<std::uint32_t>(read_le(r, 4)), b = static_cast<std::uint32_t>(read_le(r + 4, 4));
            if (a >= pose_count || b >= pose_count) continue;  // a file changed under the reader: refused below
            const std::uint32_t i = adjacency[a]++, j = adjacency[b]++;
            if (i >= ends || j >= ends) continue;
            data->neighbour[i] = b;
            data->neighbour[j] = a;
            data->neighbour_modes[i] = data->neighbour_modes[j] = static_cast<std::uint8_t>(r[8]);
        }
    }
    if (second_read != first_read) fail("changed while it was read (its edges read differently twice)");
    for (std::size_t p = static_cast<std::size_t>(pose_count); p > 0; --p) adjacency[p] = adjacency[p - 1];
    adjacency[0] = 0;
    data->derive();
    return data;
}

}  // namespace

PreparedRoadmap PreparedRoadmap::from_bytes(const std::string& in, const std::string& source) {
    return PreparedRoadmap(read_roadmap(
        in.size(), [&in](char* out, std::size_t n, std::uint64_t at) { std::memcpy(out, in.data() + at, n); }, source));
}

PreparedRoadmap PreparedRoadmap::load(const std::string& path) {
    // A regular file is read in blocks where it lies; a stream (stdin, a FIFO) whole.
    struct stat st {};
    const int fd = path == "-" ? -1 : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        if (fd >= 0) ::close(fd);
        return from_bytes(read_input_file(path), path);
    }
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    const std::uint64_t size = static_cast<std::uint64_t>(st.st_size);
    if (size > kMaxInputBytes)
        throw Error(Error::Kind::InvalidInput, path,
                    "is larger than " + std::to_string(kMaxInputBytes >> 20) + " MiB, the input size limit");
    const RoadmapFetch fetch = [&](char* out, std::size_t n, std::uint64_t at) {
        while (n > 0) {
            const ssize_t got = ::pread(fd, out, n, static_cast<off_t>(at));
            if (got < 0 && errno == EINTR) continue;
            if (got < 0) throw Error(Error::Kind::Io, path, std::string("read failed: ") + std::strerror(errno));
            if (got == 0) throw_invalid(path, "changed while it was read (it became shorter)");
            out += got;
            n -= static_cast<std::size_t>(got);
            at += static_cast<std::uint64_t>(got);
        }
    };
    return PreparedRoadmap(read_roadmap(size, fetch, path));
}

}  // namespace vam::planner
