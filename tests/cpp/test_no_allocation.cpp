// The activation path must not touch the heap (docs/design.md, "Activation").
// Every global operator new/delete is replaced with a counting version. Eigen
// allocates with std::malloc rather than operator new, so on glibc malloc and
// friends are counted too, by interposing them over glibc's own.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#include "random_trees.hpp"
#include "treevo/policy.hpp"
#include "treevo/tree.hpp"

// AddressSanitizer owns malloc and operator new; replacing them under it would
// hand ASan blocks it never allocated. So under ASan nothing is replaced and
// every test skips itself (the unsanitized presets run them).
#if defined(__SANITIZE_ADDRESS__)
#define TREEVO_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TREEVO_ASAN 1
#endif
#endif
#ifndef TREEVO_ASAN
#define TREEVO_ASAN 0
#endif

#if !TREEVO_ASAN
namespace {

// Plain counters: the tests are single-threaded, and a counter that itself
// allocated (or needed a lock) could not be used here.
std::size_t g_news = 0;
std::size_t g_mallocs = 0;

void* counted_new(std::size_t size) {
  ++g_news;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* counted_aligned_new(std::size_t size, std::align_val_t alignment) {
  ++g_news;
  const auto align = static_cast<std::size_t>(alignment);
  // aligned_alloc wants a size that is a multiple of the alignment.
  const std::size_t rounded = (size + align - 1) / align * align;
  if (void* p = std::aligned_alloc(align, rounded == 0 ? align : rounded)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t size) { return counted_new(size); }
void* operator new[](std::size_t size) { return counted_new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_new(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_new(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t alignment) { return counted_aligned_new(size, alignment); }
void* operator new[](std::size_t size, std::align_val_t alignment) { return counted_aligned_new(size, alignment); }
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  try {
    return counted_aligned_new(size, alignment);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  try {
    return counted_aligned_new(size, alignment);
  } catch (...) {
    return nullptr;
  }
}

void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

#if defined(__GLIBC__)
#define TREEVO_COUNTS_MALLOC 1
// glibc exports its allocator under these names, so an executable can define
// malloc itself and forward. aligned_alloc, posix_memalign and memalign all
// end up in __libc_memalign.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) noexcept {
  ++g_mallocs;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  ++g_mallocs;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  ++g_mallocs;
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  ++g_mallocs;
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  ++g_mallocs;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  ++g_mallocs;
  void* p = __libc_memalign(alignment, size);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) noexcept { __libc_free(p); }
}
#else
#define TREEVO_COUNTS_MALLOC 0
#endif
#else  // TREEVO_ASAN
namespace {
std::size_t g_news = 0;
std::size_t g_mallocs = 0;
}  // namespace
#define TREEVO_COUNTS_MALLOC 0
#endif

namespace treevo {
namespace {

struct Allocations {
  std::size_t news;
  std::size_t mallocs;
};

Allocations allocations_now() { return {g_news, g_mallocs}; }

// Heap allocations made while running `body`.
template <class Body>
Allocations allocations_during(Body&& body) {
  const Allocations before = allocations_now();
  body();
  const Allocations after = allocations_now();
  return {after.news - before.news, after.mallocs - before.mallocs};
}

// 17 nodes on 24 inputs with some fixed nodes and output ranges, warmed up once.
struct Fixture {
  Tree tree;
  testing::RowMajorMatrix obs;
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> obs_f;
};

Fixture make_fixture(FunctionKind leaf) {
  const auto seed = 11 + static_cast<std::uint64_t>(leaf);
  Tree tree = testing::with_random_flags(testing::grow_random_tree(24, 4, leaf, 17, seed), seed);
  Rng rng(3);
  testing::RowMajorMatrix obs = testing::random_observations(rng, 64, 24);
  Fixture f{std::move(tree), obs, obs.cast<float>()};
  for (Eigen::Index r = 0; r < f.obs.rows(); ++r) {
    f.tree.activate(f.obs.row(r).data());
    f.tree.activate(f.obs_f.row(r).data());
  }
  return f;
}

#define TREEVO_SKIP_UNDER_ASAN() \
  if (TREEVO_ASAN) GTEST_SKIP() << "AddressSanitizer replaces the allocator this test counts"

class NoAllocation : public ::testing::TestWithParam<FunctionKind> {
 protected:
  void SetUp() override { TREEVO_SKIP_UNDER_ASAN(); }
};

TEST(AllocationCounter, SeesOperatorNewAndEigen) {
  TREEVO_SKIP_UNDER_ASAN();
  // Without this, a broken counter would make every test below pass. The
  // volatile pointers keep the compiler from eliding the allocations.
  const Allocations vector = allocations_during([] {
    std::vector<double> v(100, 1.0);
    double* volatile data = v.data();
    (void)data;
  });
  EXPECT_GE(vector.news, 1u);
  const Allocations aligned = allocations_during([] {
    void* volatile p = ::operator new(24, std::align_val_t{64});
    ::operator delete(p, std::align_val_t{64});
  });
  EXPECT_EQ(aligned.news, 1u);
  if (TREEVO_COUNTS_MALLOC) {
    const Allocations eigen = allocations_during([] {
      Eigen::VectorXd v = Eigen::VectorXd::Ones(1000);
      double* volatile data = v.data();
      (void)data;
    });
    EXPECT_GE(eigen.mallocs, 1u);
  }
}

TEST_P(NoAllocation, ActivateWithDoubles) {
  Fixture f = make_fixture(GetParam());
  ASSERT_GE(f.tree.num_nodes(), 15);
  const Allocations during = allocations_during([&] {
    for (int pass = 0; pass < 20; ++pass)
      for (Eigen::Index r = 0; r < f.obs.rows(); ++r) f.tree.activate(f.obs.row(r).data());
  });
  EXPECT_EQ(during.news, 0u);
  EXPECT_EQ(during.mallocs, 0u);
}

TEST_P(NoAllocation, ActivateWithFloats) {
  Fixture f = make_fixture(GetParam());
  const Allocations during = allocations_during([&] {
    for (int pass = 0; pass < 20; ++pass)
      for (Eigen::Index r = 0; r < f.obs_f.rows(); ++r) f.tree.activate(f.obs_f.row(r).data());
  });
  EXPECT_EQ(during.news, 0u);
  EXPECT_EQ(during.mallocs, 0u);
}

TEST_P(NoAllocation, ActivateBatch) {
  Fixture f = make_fixture(GetParam());
  testing::RowMajorMatrix out(f.obs.rows(), f.tree.outputs());
  const Allocations during = allocations_during([&] {
    for (int pass = 0; pass < 20; ++pass) {
      f.tree.activate_batch(f.obs.data(), f.obs.rows(), out.data());
      f.tree.activate_batch(f.obs_f.data(), f.obs_f.rows(), out.data());
    }
  });
  EXPECT_EQ(during.news, 0u);
  EXPECT_EQ(during.mallocs, 0u);
}

TEST_P(NoAllocation, PolicyActs) {
  Fixture f = make_fixture(GetParam());
  auto tree = std::make_shared<Tree>(f.tree);
  Policy discrete(tree, ActionSpace::discrete(4, 1));
  Policy box(tree, ActionSpace::box({-1, -2, 0, 5}, {1, 2, 3, 6}));
  double action[4];
  std::int64_t sum = 0;
  const Allocations during = allocations_during([&] {
    for (int pass = 0; pass < 20; ++pass)
      for (Eigen::Index r = 0; r < f.obs.rows(); ++r) {
        sum += discrete.act_discrete(f.obs.row(r).data());
        sum += discrete.act_discrete(f.obs_f.row(r).data());
        box.act_box(f.obs.row(r).data(), action);
        box.act_box(f.obs_f.row(r).data(), action);
      }
  });
  EXPECT_EQ(during.news, 0u);
  EXPECT_EQ(during.mallocs, 0u);
  EXPECT_GT(sum, 0);  // the calls happened and were not optimised away
}

std::string kind_name(const ::testing::TestParamInfo<FunctionKind>& kind) { return std::string(to_string(kind.param)); }

INSTANTIATE_TEST_SUITE_P(EveryLeafKind, NoAllocation,
                         ::testing::Values(FunctionKind::constant, FunctionKind::linear, FunctionKind::perceptron),
                         kind_name);

}  // namespace
}  // namespace treevo
