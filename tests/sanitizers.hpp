#pragma once
// Whether the tests run under AddressSanitizer (the sanitizer tree of scripts/extra-checks.sh),
// where the code runs several times slower: inputs shrink and time bounds scale.

namespace vam::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

}  // namespace vam::test
