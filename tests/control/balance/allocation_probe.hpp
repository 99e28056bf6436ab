#pragma once
// Per-thread allocation counting for the loop-function tests (rt/allocation_counter.hpp counts
// every operator new and malloc of the calling thread).
#include "rt/allocation_counter.hpp"

namespace capstep::test {
using AllocationScope = rt::AllocationScope;
}
