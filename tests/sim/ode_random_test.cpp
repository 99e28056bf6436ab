// capstep's per-world ODE random streams (sim/ode_random.hpp) against ODE's own generator, and
// proof that libode's internal calls reach them.
#include "sim/ode_random.hpp"

#include <ode/ode.h>

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <utility>

namespace capstep::sim {
namespace {

// libode's own definitions, found past the test executable (which interposes its own).
struct OdeOriginal {
  unsigned long (*rand)() = nullptr;
  void (*set_seed)(unsigned long) = nullptr;
  unsigned long (*get_seed)() = nullptr;
  int (*rand_int)(int) = nullptr;
  dReal (*rand_real)() = nullptr;
};

OdeOriginal ode_original() {
  OdeOriginal o;
  o.rand = reinterpret_cast<unsigned long (*)()>(dlsym(RTLD_NEXT, "dRand"));
  o.set_seed = reinterpret_cast<void (*)(unsigned long)>(dlsym(RTLD_NEXT, "dRandSetSeed"));
  o.get_seed = reinterpret_cast<unsigned long (*)()>(dlsym(RTLD_NEXT, "dRandGetSeed"));
  o.rand_int = reinterpret_cast<int (*)(int)>(dlsym(RTLD_NEXT, "dRandInt"));
  o.rand_real = reinterpret_cast<dReal (*)()>(dlsym(RTLD_NEXT, "dRandReal"));
  return o;
}

TEST(OdeRandom, LibodeDrawsFromTheSelectedStream) {
  ASSERT_TRUE(ode_random_is_per_world());
  OdeRandomStream a, b;
  seed_ode_random(a, 5);
  seed_ode_random(b, 5);
  dReal va[8], vb[8];
  {
    const OdeRandomScope scope(a);
    dMakeRandomVector(va, 8, 1.0);  // libode code, calling dRandReal through its PLT
  }
  EXPECT_NE(a.state, 5u);
  EXPECT_EQ(b.state, 5u);  // untouched: not selected
  {
    const OdeRandomScope scope(b);
    dMakeRandomVector(vb, 8, 1.0);
  }
  EXPECT_EQ(a.state, b.state);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(va[i], vb[i]) << i;
}

TEST(OdeRandom, SameNumbersAsOdesOwnGenerator) {
  const OdeOriginal ode = ode_original();
  ASSERT_NE(ode.rand, nullptr);
  ASSERT_NE(ode.set_seed, nullptr);
  ASSERT_NE(ode.get_seed, nullptr);
  ASSERT_NE(ode.rand_int, nullptr);
  ASSERT_NE(ode.rand_real, nullptr);
  ASSERT_NE(reinterpret_cast<void*>(ode.rand_int), reinterpret_cast<void*>(&dRandInt));
  const unsigned long saved = ode.get_seed();
  // ODE's dRand runs on ODE's own process-wide seed. ODE's dRandInt and dRandReal call dRand
  // through libode's PLT, so they draw from a capstep stream too: `theirs` here, `ours` for
  // capstep's versions; both streams start from the same seed.
  OdeRandomStream ours, theirs;
  // Every branch of ODE's mapping to [0, n), the edges of each, and n far beyond.
  const int ns[] = {1, 2, 3, 4, 5, 15, 16, 17, 100, 255, 256, 257, 1000, 65535, 65536, 65537,
                    1 << 20, 2147483647};
  for (unsigned long seed : {0ul, 1ul, 7ul, 0xdeadbeeful}) {
    seed_ode_random(ours, seed);
    seed_ode_random(theirs, seed);
    ode.set_seed(seed);
    for (int k = 0; k < 2000; ++k) {
      for (int n : ns) {
        int a = 0, b = 0;
        {
          const OdeRandomScope scope(ours);
          a = dRandInt(n);
        }
        {
          const OdeRandomScope scope(theirs);
          b = ode.rand_int(n);
        }
        ASSERT_EQ(a, b) << "seed " << seed << " n " << n << " draw " << k;
      }
      dReal x = 0.0, y = 0.0;
      {
        const OdeRandomScope scope(ours);
        x = dRandReal();
      }
      {
        const OdeRandomScope scope(theirs);
        y = ode.rand_real();
      }
      ASSERT_EQ(x, y) << "seed " << seed << " draw " << k;
    }
    // dRand itself against ODE's, on ODE's own seed.
    OdeRandomStream plain;
    const OdeRandomScope scope(plain);
    dRandSetSeed(seed);
    ode.set_seed(seed);
    for (int k = 0; k < 1000; ++k) ASSERT_EQ(dRand(), ode.rand()) << "seed " << seed;
    EXPECT_EQ(dRandGetSeed(), ode.get_seed());
    EXPECT_EQ(ours.state, theirs.state);
  }
  ode.set_seed(saved);
}

TEST(OdeRandom, FixedOrderMakesQuickStepsShuffleTheIdentity) {
  // QuickStep's shuffle: for i = 1..m-1 swap(order[i], order[dRandInt(i + 1)]).
  OdeRandomStream s;
  s.fixed_order = true;
  seed_ode_random(s, 9);
  const OdeRandomScope scope(s);
  int order[50];
  for (int i = 0; i < 50; ++i) order[i] = i;
  for (int i = 1; i < 50; ++i) std::swap(order[i], order[dRandInt(i + 1)]);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(order[i], i);
  EXPECT_EQ(s.state, 9u);  // nothing drawn
  s.fixed_order = false;
  for (int i = 1; i < 50; ++i) std::swap(order[i], order[dRandInt(i + 1)]);
  int moved = 0;
  for (int i = 0; i < 50; ++i) moved += order[i] != i ? 1 : 0;
  EXPECT_GT(moved, 10);
}

TEST(OdeRandom, ScopesNestAndRestore) {
  OdeRandomStream outer{1}, inner{100};
  const OdeRandomScope a(outer);
  dRand();
  const std::uint32_t after_outer = outer.state;
  {
    const OdeRandomScope b(inner);
    dRand();
    EXPECT_EQ(outer.state, after_outer);
    EXPECT_NE(inner.state, 100u);
  }
  dRand();
  EXPECT_NE(outer.state, after_outer);
}

}  // namespace
}  // namespace capstep::sim
