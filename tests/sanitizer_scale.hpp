#pragma once
// Heavy tests run smaller under the sanitizers: the asan preset defines STRAPDOWN_SANITIZED
// (CMakePresets.json), where a Monte Carlo seed costs tens of times its optimised time and the suite
// must still end inside ctest's timeout. The assertions stay; those that need the full size say so
// when skipped. The dev preset always runs the full size.

namespace sd::test {

#ifdef STRAPDOWN_SANITIZED
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

// `full` normally, `sanitized` under the asan preset.
inline constexpr int sanitizerScaled(int full, int sanitized) { return kSanitized ? sanitized : full; }

}  // namespace sd::test
