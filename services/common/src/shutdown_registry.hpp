#pragma once

namespace fdi::services {
class Waker;
namespace internal {
// The live Wakers, told of a shutdown request by the signal thread (runtime.cpp).
void RegisterWaker(Waker* w);
void UnregisterWaker(Waker* w);
}  // namespace internal
}  // namespace fdi::services
