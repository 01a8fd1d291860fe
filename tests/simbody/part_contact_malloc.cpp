// Every heap call of part-to-part contact, libccd's included (simbody/part_contact.hpp): libccd
// is C and allocates with malloc, which test_simbody's operator new count cannot see. This
// program replaces glibc's malloc, calloc and realloc by counting wrappers around glibc's own
// (__libc_malloc and kin, exported for this purpose; free stays glibc's, which takes their
// blocks), so it is built only on Linux without the sanitizers (which replace malloc
// themselves; tests/simbody/CMakeLists.txt). Its own program: the replacement is program-wide.

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <vector>

#include <deltaarray/geometry/benchmark_shapes.hpp>
#include <deltaarray/simbody/part_contact.hpp>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* block, std::size_t size);
}

namespace {
std::atomic<long> gHeapCalls{0};
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  gHeapCalls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  gHeapCalls.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* block, std::size_t size) {
  gHeapCalls.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(block, size);
}
}

namespace {

using namespace deltaarray;

template <typename F>
long heapCallsDuring(F&& f) {
  const long before = gHeapCalls.load();
  f();
  return gHeapCalls.load() - before;
}

TEST(PartContactHeap, TheCountSeesTheHeap) {
  // Not vacuous: operator new reaches malloc through the replacement (called as a function,
  // which the compiler may not elide as it may a new-expression's).
  const long n = heapCallsDuring([] {
    void* volatile block = ::operator new(64);
    ::operator delete(block);
  });
  EXPECT_GE(n, 1);
}

TEST(PartContactHeap, EvaluateMakesNoHeapCallLibccdIncluded) {
  const simbody::PartContacts contacts(
      {ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1), ObjectSpec::shaped(benchmarkShape("cross")),
       ObjectSpec::disk(0.04, 0.01, 0.1), ObjectSpec::shaped(benchmarkShape("star"))},
      ContactModel{});
  std::vector<simbody::PartPose> poses(4);
  poses[1].origin = Vec3(0.118, 0.01, 0.0);
  poses[2].origin = Vec3(0.0, -0.088, 0.0);
  poses[3].origin = Vec3(-0.143, 0.0, 0.0);
  std::vector<simbody::PartVelocity> velocities(4);
  velocities[1].linear = Vec3(-0.05, 0.02, 0.0);
  for (const simbody::ContactPoint point :
       {simbody::ContactPoint::kPressureCentre, simbody::ContactPoint::kMprPoint}) {
    const simbody::PartContacts each(contacts.parts(), contacts.model(), point);
    simbody::PartContactResult out = each.makeResult();
    std::size_t seen = 0;
    const long n = heapCallsDuring([&] {
      for (int k = 0; k < 20; ++k) {
        poses[1].origin.x() = 0.118 - 0.0001 * k;
        each.evaluate(poses, velocities, out);
        seen += out.contacts.size();
      }
    });
    EXPECT_EQ(n, 0);
    EXPECT_GE(seen, 20u * 3u);
  }
}

// A box for libccd directly: centre and half sides.
struct Box {
  double centre[3];
  double half[3];
};
void boxSupport(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const Box& b = *static_cast<const Box*>(obj);
  for (int i = 0; i < 3; ++i)
    out->v[i] = b.centre[i] + (dir->v[i] >= 0.0 ? b.half[i] : -b.half[i]);
}
void boxCentre(const void* obj, ccd_vec3_t* out) {
  const Box& b = *static_cast<const Box*>(obj);
  for (int i = 0; i < 3; ++i)
    out->v[i] = b.centre[i];
}

TEST(PartContactHeap, LibccdMprMakesNoHeapCallWhereEpaDoes) {
  // Why part_contact.hpp calls ccdMPRPenetration and not ccdGJKPenetration (GJK + EPA).
  const Box a{{0.0, 0.0, 0.0}, {0.05, 0.05, 0.005}};
  const Box b{{0.099, 0.02, 0.0}, {0.05, 0.05, 0.005}};
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = ccd.support2 = &boxSupport;
  ccd.center1 = ccd.center2 = &boxCentre;
  ccd_real_t depth = 0.0;
  ccd_vec3_t dir, pos;
  int mpr = -1, epa = -1;
  const long mprCalls =
      heapCallsDuring([&] { mpr = ccdMPRPenetration(&a, &b, &ccd, &depth, &dir, &pos); });
  const long epaCalls =
      heapCallsDuring([&] { epa = ccdGJKPenetration(&a, &b, &ccd, &depth, &dir, &pos); });
  EXPECT_EQ(mpr, 0);
  EXPECT_EQ(epa, 0);
  EXPECT_EQ(mprCalls, 0);
  std::printf("[ info ] heap calls per penetration query of two boxes: MPR %ld, GJK + EPA %ld\n",
              mprCalls, epaCalls);
}

}  // namespace
