// The prepared roadmap loader (PreparedRoadmap::from_bytes; the file of docs/planner.md,
// "Prepared roadmaps") on arbitrary bytes. The mutator forges checksums: each mutation
// (libFuzzer's own, LLVMFuzzerMutate) is followed by writing the right checksum into the
// last 8 bytes, so that the corpus holds files that pass the checksum and the fuzzer
// works on the header, fingerprint, pose and edge checks behind it. Each input is also
// loaded twice: as it is, and with its checksum made right (inputs from elsewhere). A load may only throw
// vam::Error(InvalidInput) whose field is the source; an accepted roadmap's counts agree
// with what it holds, what it writes reads back to the same bytes, and a query on it either ends
// solved with a path that passes the exact re-check, or throws vam::Error (a forged
// file whose checksum is right may claim motions that are not valid: the query's
// re-check then refuses them), never a crash.

#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "vam/base/error.hpp"
#include "vam/path/verify.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace {

void load(const std::string& bytes) {
    try {
        const vam::planner::PreparedRoadmap r = vam::planner::PreparedRoadmap::from_bytes(bytes, "roadmap");
        // The fingerprint's JSON is written in canonical form, so the bytes written back
        // may differ from the input's; written again they must not.
        const std::string again = r.to_bytes();
        VAM_FUZZ_REQUIRE(vam::planner::PreparedRoadmap::from_bytes(again, "roadmap").to_bytes() == again);
        const vam::planner::RoadmapStats& s = r.stats();
        VAM_FUZZ_REQUIRE(s.nodes >= s.poses);
        VAM_FUZZ_REQUIRE(r.difference(r.settings()).empty());
        if (s.poses > 200) return;  // queries on small roadmaps only: each costs motion checks
        vam::planner::PlanQuery q;
        q.start = {4.2, 0.25, vam::deg_to_rad(10.0)};
        q.goal = {7.65, 3.6, vam::deg_to_rad(10.0)};
        try {
            const vam::PlanResult p = r.plan(q);
            if (p.status == vam::PlanStatus::Solved) {
                const vam::ModeEvaluator exact = r.settings().exact_evaluator();
                VAM_FUZZ_REQUIRE(vam::verify_path(exact, p.path, 0.0, q.start, q.goal).ok);
            }
        } catch (const vam::Error&) {
        }
    } catch (const vam::Error& e) {
        VAM_FUZZ_REQUIRE(e.kind() == vam::Error::Kind::InvalidInput);
        VAM_FUZZ_REQUIRE(e.field().rfind("roadmap", 0) == 0);
    }
}

/// Writes the checksum of the bytes before the last 8 into them.
void forge_checksum(std::uint8_t* data, std::size_t size) {
    if (size < 8) return;
    const std::uint64_t sum = vam::planner::roadmap_checksum(reinterpret_cast<const char*>(data), size - 8);
    for (int i = 0; i < 8; ++i) data[size - 8 + i] = static_cast<std::uint8_t>((sum >> (8 * i)) & 0xFF);
}

}  // namespace

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int /*seed*/) {
    size = LLVMFuzzerMutate(data, size, max_size);
    forge_checksum(data, size);
    return size;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    load(bytes);
    if (size >= 8) {
        const std::string as_given = bytes;
        forge_checksum(reinterpret_cast<std::uint8_t*>(bytes.data()), size);
        if (bytes != as_given) load(bytes);
    }
    return 0;
}
