#pragma once
// The loop of a per-item Google Benchmark: each iteration takes the next item of a fixed
// workload (cycling) and its index, and the run reports items per second.

#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vam::bench {

/// body(item, i) once per iteration, item = items[i % items.size()].
template <class Item, class Body>
void each_item(benchmark::State& st, const std::vector<Item>& items, Body&& body) {
    std::size_t i = 0;
    for (auto _ : st) {
        body(items[i % items.size()], i);
        ++i;
    }
    st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()));
}

}  // namespace vam::bench
