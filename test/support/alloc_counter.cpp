#include "test/support/alloc_counter.hpp"

#include <cstdlib>

namespace {
// Per thread: a scope counts what its own thread allocates, not a planner thread beside it.
// Plain integers in the executable's static TLS: reading them allocates nothing.
thread_local std::size_t t_allocations = 0;
thread_local int t_open_scopes = 0;

}  // namespace

#if defined(__SANITIZE_ADDRESS__)
namespace pronk::test {
bool allocationCountingAvailable() {
  return false;
}
}  // namespace pronk::test
#else
namespace {
void note() {
  if (t_open_scopes > 0) ++t_allocations;
}
}  // namespace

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

AllocationScope::AllocationScope() : start_(t_allocations) {
  ++t_open_scopes;
}
AllocationScope::~AllocationScope() {
  --t_open_scopes;
}
std::size_t AllocationScope::count() const {
  return t_allocations - start_;
}

}  // namespace pronk::test
