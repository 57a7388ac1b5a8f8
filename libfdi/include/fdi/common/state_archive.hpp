#pragma once

#include <limits>

namespace fdi::state {

// What a class's `template <class Archive> void SerializeState(Archive& ar)` may pass to `ar`
// besides its members (pipeline::SavePipelineState, pipeline::RestorePipelineState; the archive
// and its rules are in libfdi/src/pipeline/pipeline_state.cpp, the only place that includes
// cereal). A restore loads into an object built from the same options, so by default every
// container and matrix keeps the length its constructor gave it and a state of another length
// is refused; the wrappers below say otherwise. A SerializeState that must do more on a restore
// tests `if constexpr (Archive::is_loading::value)` (cereal's archives define it).

/// A container whose length is part of the mutable state (it grows and shrinks as the object
/// runs): a restore gives it the saved length.
template <class Container>
struct Resizable {
  Container& container;
};
template <class Container>
Resizable<Container> ResizableLength(Container& c) {
  return {c};
}

/// An integer that indexes a ring or counts samples: a restore refuses a value outside
/// [min, max] (`what` names it in the message), so that a malformed state cannot index out of
/// bounds or overflow later.
template <class Int>
struct Bounded {
  Int& value;
  long long min, max;
  const char* what;
};
template <class Int>
Bounded<Int> InRange(Int& value, long long min, long long max, const char* what) {
  return {value, min, max, what};
}
/// A count that only grows by one at a time: [0, half the type's range].
template <class Int>
Bounded<Int> Count(Int& value, const char* what) {
  return {value, 0, static_cast<long long>(std::numeric_limits<Int>::max() / 2), what};
}

}  // namespace fdi::state
