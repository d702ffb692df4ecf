// One static arena for the capture-timer tests' rigs (a wheel, its edge buffers, an estimator):
// tens of KiB each, too big for a Cortex-M0 stack. Each test builds its rig with freshRig<T>(...)
// into the same arena (one rig alive at a time: a new call replaces the previous rig).
#pragma once

#include <cstddef>
#include <new>
#include <utility>

namespace rwtacho::testing {

inline constexpr std::size_t kRigArenaBytes = 106U * 1024U;

inline unsigned char* rigArena() {
  alignas(std::max_align_t) static unsigned char arena[kRigArenaBytes];
  return arena;
}

// CppUTest's leak detector may define `new` as a macro; placement new needs the plain keyword.
#pragma push_macro("new")
#undef new
/// The previous rig in the arena ends here (rigs are trivially destructible test objects).
template <typename T, typename... Args>
T& freshRig(Args&&... args) {
  static_assert(sizeof(T) <= kRigArenaBytes, "rig larger than the static arena");
  static_assert(alignof(T) <= alignof(std::max_align_t), "rig alignment above the arena's");
  return *new (rigArena()) T(std::forward<Args>(args)...);
}
#pragma pop_macro("new")

}  // namespace rwtacho::testing
