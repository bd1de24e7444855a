#include "test/support/alloc_counter.hpp"

#include <atomic>
#include <cstdlib>

namespace {
std::atomic<std::size_t> g_allocations{0};
std::atomic<int> g_open_scopes{0};

void note() {
  if (g_open_scopes.load(std::memory_order_relaxed) > 0) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
namespace pronk::test {
bool allocationCountingAvailable() {
  return false;
}
}  // namespace pronk::test
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  note();
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  note();
  return __libc_memalign(a, n);
}
void* memalign(std::size_t a, std::size_t n) {
  note();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  note();
  *out = __libc_memalign(a, n);
  return *out == nullptr ? 12 /* ENOMEM */ : 0;
}
}
namespace pronk::test {
bool allocationCountingAvailable() {
  return true;
}
}  // namespace pronk::test
#endif

namespace pronk::test {

AllocationScope::AllocationScope() : start_(g_allocations.load()) {
  g_open_scopes.fetch_add(1);
}
AllocationScope::~AllocationScope() {
  g_open_scopes.fetch_sub(1);
}
std::size_t AllocationScope::count() const {
  return g_allocations.load() - start_;
}

}  // namespace pronk::test
