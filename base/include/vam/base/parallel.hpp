#pragma once
// The one parallel loop of the project: the workspace maps, the batch evaluator, the
// design search's RDW evaluation and the Python bindings split their work with it.

#include <cstddef>
#include <functional>

namespace vam {

/// How `parallel_for` splits its work.
struct ParallelOptions {
    /// Threads to use, the caller's own included; at most 256. Fewer are started when
    /// there are fewer items than threads.
    int threads = 1;
    /// Called on the caller's thread with the fraction of items done, in (0, 1], after
    /// each item the caller's thread finishes and once with 1 at the end; may be empty.
    std::function<void(double)> progress;
};

/// Runs body(item, worker) for every item in [0, count), items handed out one at a time
/// (dynamic scheduling) to min(threads, count) workers numbered 0 .. threads - 1; worker 0
/// is the calling thread, so a worker's scratch can be indexed by `worker`. The first
/// exception a body throws stops the hand-out and is rethrown once every worker has
/// returned. Throws vam::Error (invalid argument) when `threads` is outside [1, 256].
void parallel_for(std::size_t count, const ParallelOptions& options,
                  const std::function<void(std::size_t item, int worker)>& body);

/// Runs body(begin, end, worker) over [0, count) cut into min(threads, count /
/// min_per_thread) contiguous ranges of near-equal size (at least one), one per thread,
/// so a thread is started only where it has about `min_per_thread` items to pay for it. The same threads, worker numbering and exception rule as
/// `parallel_for`; `min_per_thread` must be at least 1.
void parallel_for_ranges(std::size_t count, int threads, std::size_t min_per_thread,
                         const std::function<void(std::size_t begin, std::size_t end, int worker)>& body);

}  // namespace vam
