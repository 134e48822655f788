#pragma once
// Loops over index ranges whose bounds are either compile-time constants (Fixed<I>) or Eigen::Index.
// With constant bounds, for_range calls its body with each index as an std::integral_constant: small
// fixed-size kernels (the 6 x 6 Cholesky factor) become straight-line code with constant indices on
// every compiler, without unroll pragmas, which some compilers ignore with a warning (fatal for users of
// a header-only library who build with -Werror). With Eigen::Index bounds the same body runs in a loop,
// so a kernel is written once for fixed and dynamic sizes.
#include <Eigen/Core>
#include <type_traits>
#include <utility>

namespace vamm::detail {

template <int I>
using Fixed = std::integral_constant<int, I>;

template <int I>
constexpr Fixed<I + 1> successor(Fixed<I>) noexcept {
  return {};
}
constexpr Eigen::Index successor(Eigen::Index i) noexcept { return i + 1; }

template <int Begin, typename Body, int... Offsets>
inline void for_each_fixed(Body& body, std::integer_sequence<int, Offsets...>) noexcept {
  (body(Fixed<Begin + Offsets>{}), ...);
}

template <int Begin, typename Body, int... Offsets>
inline bool all_of_fixed(Body& body, std::integer_sequence<int, Offsets...>) noexcept {
  return (body(Fixed<Begin + Offsets>{}) && ...);  // stops at the first false
}

// body(i) for i in [begin, end).
template <int Begin, int End, typename Body>
inline void for_range(Fixed<Begin>, Fixed<End>, Body&& body) noexcept {
  if constexpr (Begin < End) for_each_fixed<Begin>(body, std::make_integer_sequence<int, End - Begin>{});
}

template <typename Body>
inline void for_range(Eigen::Index begin, Eigen::Index end, Body&& body) noexcept {
  for (Eigen::Index i = begin; i < end; ++i) body(i);
}

// body(i) for i in [begin, end) while it returns true; true if it never returned false.
template <int Begin, int End, typename Body>
inline bool all_of_range(Fixed<Begin>, Fixed<End>, Body&& body) noexcept {
  if constexpr (Begin < End) {
    return all_of_fixed<Begin>(body, std::make_integer_sequence<int, End - Begin>{});
  } else {
    return true;
  }
}

template <typename Body>
inline bool all_of_range(Eigen::Index begin, Eigen::Index end, Body&& body) noexcept {
  for (Eigen::Index i = begin; i < end; ++i)
    if (!body(i)) return false;
  return true;
}

}  // namespace vamm::detail
