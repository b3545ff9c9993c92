// TBB's run-time entry points for the `deconflict` program, loading libtbb
// at the first call. TBB's templates (parallel_for, task_arena) compile to
// calls of these twenty functions of libtbb's binary interface; defined
// here, they leave the program without a link to libtbb, so a run that
// never works in parallel (a small solve, `list`, `--help`) neither loads
// nor initialises it: its loading, relocation and static tables cost about
// a tenth of such a run (docs/benchmarks/pipeline.md, "Process start").
// Each forwards to libtbb's own definition, found by its mangled name; the
// names are TBB's stable interface ("r1"), all are looked up at the first
// call, and a missing one stops the program with its name. Modules that
// link libtbb share the one loaded here. Hidden visibility
// (apps/CMakeLists.txt) keeps them out of the program's exported symbols,
// so libtbb and modules bind to libtbb itself.
#include <tbb/cache_aligned_allocator.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>
#include <tbb/tbb_allocator.h>

#include <dlfcn.h>

#include <array>
#include <cstdio>
#include <cstdlib>

namespace {

// Every entry point, in the order of kNames.
enum Entry : int {
  kAllocate,
  kAllocateIn,
  kDeallocateIn,
  kAllocateMemory,
  kDeallocateMemory,
  kCacheAlignedAllocate,
  kCacheAlignedDeallocate,
  kInitializeArena,
  kTerminateArena,
  kExecute,
  kMaxConcurrency,
  kInitializeContext,
  kDestroyContext,
  kIsCancelled,
  kSpawn,
  kExecuteAndWait,
  kExecutionSlot,
  kNotifyWaiters,
  kThrowException,
  kNumaDefaultConcurrency,
  kEntries
};

constexpr std::array<const char*, kEntries> kNames = {
    "_ZN3tbb6detail2r18allocateERPNS0_2d117small_object_poolEm",
    "_ZN3tbb6detail2r18allocateERPNS0_2d117small_object_poolEmRKNS2_14execution_dataE",
    "_ZN3tbb6detail2r110deallocateERNS0_2d117small_object_poolEPvmRKNS2_14execution_dataE",
    "_ZN3tbb6detail2r115allocate_memoryEm",
    "_ZN3tbb6detail2r117deallocate_memoryEPv",
    "_ZN3tbb6detail2r122cache_aligned_allocateEm",
    "_ZN3tbb6detail2r124cache_aligned_deallocateEPv",
    "_ZN3tbb6detail2r110initializeERNS0_2d115task_arena_baseE",
    "_ZN3tbb6detail2r19terminateERNS0_2d115task_arena_baseE",
    "_ZN3tbb6detail2r17executeERNS0_2d115task_arena_baseERNS2_13delegate_baseE",
    "_ZN3tbb6detail2r115max_concurrencyEPKNS0_2d115task_arena_baseE",
    "_ZN3tbb6detail2r110initializeERNS0_2d118task_group_contextE",
    "_ZN3tbb6detail2r17destroyERNS0_2d118task_group_contextE",
    "_ZN3tbb6detail2r128is_group_execution_cancelledERNS0_2d118task_group_contextE",
    "_ZN3tbb6detail2r15spawnERNS0_2d14taskERNS2_18task_group_contextE",
    "_ZN3tbb6detail2r116execute_and_waitERNS0_2d14taskERNS2_18task_group_contextERNS2_12wait_contextES6_",
    "_ZN3tbb6detail2r114execution_slotEPKNS0_2d114execution_dataE",
    "_ZN3tbb6detail2r114notify_waitersEm",
    "_ZN3tbb6detail2r115throw_exceptionENS0_2d012exception_idE",
    "_ZN3tbb6detail2r124numa_default_concurrencyEi",
};

[[noreturn]] void fail(const char* what, const char* detail) {
  std::fprintf(stderr, "deconflict: internal error: %s: %s\n", what, detail);
  std::abort();
}

std::array<void*, kEntries> load_entries() {
  void* const library = dlopen(DECONFLICT_TBB_LIBRARY, RTLD_NOW);
  if (library == nullptr) fail("cannot load TBB", dlerror());
  std::array<void*, kEntries> entries{};
  for (int e = 0; e < kEntries; ++e) {
    entries[e] = dlsym(library, kNames[e]);
    if (entries[e] == nullptr) fail(DECONFLICT_TBB_LIBRARY " lacks", kNames[e]);
  }
  return entries;
}

template <class Function>
Function* entry(Entry e) {
  static const std::array<void*, kEntries> entries = load_entries();
  return reinterpret_cast<Function*>(entries[e]);
}

}  // namespace

namespace tbb::detail::r1 {

void* allocate(d1::small_object_pool*& pool, std::size_t bytes) {
  return entry<void*(d1::small_object_pool*&, std::size_t)>(kAllocate)(pool, bytes);
}
void* allocate(d1::small_object_pool*& pool, std::size_t bytes, const d1::execution_data& ed) {
  return entry<void*(d1::small_object_pool*&, std::size_t, const d1::execution_data&)>(kAllocateIn)(pool, bytes, ed);
}
void deallocate(d1::small_object_pool& pool, void* p, std::size_t bytes, const d1::execution_data& ed) {
  entry<void(d1::small_object_pool&, void*, std::size_t, const d1::execution_data&)>(kDeallocateIn)(pool, p, bytes,
                                                                                                    ed);
}
void* allocate_memory(std::size_t bytes) { return entry<void*(std::size_t)>(kAllocateMemory)(bytes); }
void deallocate_memory(void* p) { entry<void(void*)>(kDeallocateMemory)(p); }
void* cache_aligned_allocate(std::size_t bytes) { return entry<void*(std::size_t)>(kCacheAlignedAllocate)(bytes); }
void cache_aligned_deallocate(void* p) { entry<void(void*)>(kCacheAlignedDeallocate)(p); }

void initialize(d1::task_arena_base& arena) { entry<void(d1::task_arena_base&)>(kInitializeArena)(arena); }
void terminate(d1::task_arena_base& arena) { entry<void(d1::task_arena_base&)>(kTerminateArena)(arena); }
void execute(d1::task_arena_base& arena, d1::delegate_base& work) {
  entry<void(d1::task_arena_base&, d1::delegate_base&)>(kExecute)(arena, work);
}
int max_concurrency(const d1::task_arena_base* arena) {
  return entry<int(const d1::task_arena_base*)>(kMaxConcurrency)(arena);
}

void initialize(d1::task_group_context& context) {
  entry<void(d1::task_group_context&)>(kInitializeContext)(context);
}
void destroy(d1::task_group_context& context) { entry<void(d1::task_group_context&)>(kDestroyContext)(context); }
bool is_group_execution_cancelled(d1::task_group_context& context) {
  return entry<bool(d1::task_group_context&)>(kIsCancelled)(context);
}

void spawn(d1::task& t, d1::task_group_context& context) {
  entry<void(d1::task&, d1::task_group_context&)>(kSpawn)(t, context);
}
void execute_and_wait(d1::task& t, d1::task_group_context& t_context, d1::wait_context& wait,
                      d1::task_group_context& w_context) {
  entry<void(d1::task&, d1::task_group_context&, d1::wait_context&, d1::task_group_context&)>(kExecuteAndWait)(
      t, t_context, wait, w_context);
}
d1::slot_id execution_slot(const d1::execution_data* ed) {
  return entry<d1::slot_id(const d1::execution_data*)>(kExecutionSlot)(ed);
}
void notify_waiters(std::uintptr_t wait_context) { entry<void(std::uintptr_t)>(kNotifyWaiters)(wait_context); }

void throw_exception(d0::exception_id id) { entry<void(d0::exception_id)>(kThrowException)(id); }
int numa_default_concurrency(int numa_id) { return entry<int(int)>(kNumaDefaultConcurrency)(numa_id); }

}  // namespace tbb::detail::r1
