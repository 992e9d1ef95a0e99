#pragma once
// What a machine declares it reads (its In<> and Uses<> ports, port.hpp):
//   static constexpr auto kInputs = rt::inputs(&M::pose, &M::field);
// The scheduler's slot table records the count of each machine it runs, and a
// node's channel table must feed every one of them (node.hpp).
#include <cstddef>
#include <type_traits>

namespace ugv::rt {

// A machine's declared inputs: member pointers to its In<> and Uses<> ports.
template <class... P>
struct InputList {
  static constexpr size_t kCount = sizeof...(P);
};

template <class... P>
constexpr InputList<P...> inputs(P...) {
  return {};
}

namespace detail {
template <class M>
constexpr size_t input_count(...) {
  return 0;
}
template <class M>
constexpr size_t input_count(std::remove_cv_t<decltype(M::kInputs)>*) {
  return std::remove_cv_t<decltype(M::kInputs)>::kCount;
}
}  // namespace detail

// The number of inputs machine type M declares (0 without kInputs).
template <class M>
inline constexpr size_t kInputCount = detail::input_count<M>(nullptr);

}  // namespace ugv::rt
