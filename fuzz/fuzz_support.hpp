#pragma once
// Helpers shared by the fuzz targets: reading typed values from the fuzzer's bytes, and
// a failure that libFuzzer records as a crash with its input.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace vam::fuzz {

/// Reads values from the input in order; past its end every value is zero, so any
/// input decodes to something.
class ByteReader {
public:
    ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

    std::uint8_t byte() {
        return pos_ < size_ ? data_[pos_++] : 0;
    }
    /// Any double, NaN and infinities included: the raw bit pattern.
    double raw_double() {
        std::uint64_t bits = 0;
        for (int i = 0; i < 8; ++i) bits = (bits << 8) | byte();
        double v;
        std::memcpy(&v, &bits, sizeof v);
        return v;
    }
    /// A value in [lo, hi]: where the interesting behaviour of the mechanism lies.
    double in_range(double lo, double hi) {
        const unsigned hi_byte = byte();  // two statements: the order of the reads is fixed
        const unsigned u = hi_byte << 8 | byte();
        return lo + (hi - lo) * (u / 65535.0);
    }
    /// One byte chooses: a raw double (1 in 8), else a value in [lo, hi].
    double mixed(double lo, double hi) { return byte() % 8 == 0 ? raw_double() : in_range(lo, hi); }
    bool empty() const { return pos_ >= size_; }

private:
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t pos_ = 0;
};

/// An invariant the code under test must keep: report it and abort, so libFuzzer
/// saves the input.
#define VAM_FUZZ_REQUIRE(cond)                                                               \
    do {                                                                                     \
        if (!(cond)) {                                                                       \
            std::fprintf(stderr, "fuzz invariant failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
            std::abort();                                                                    \
        }                                                                                    \
    } while (0)

}  // namespace vam::fuzz
