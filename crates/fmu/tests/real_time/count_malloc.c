/* An interposed C heap for malloc_calls.rs, loaded with LD_PRELOAD: it forwards every call to
   glibc's own functions and counts, on the threads that asked, the calls that allocate. */
#include <errno.h>
#include <stddef.h>

extern void *__libc_malloc(size_t size);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t size);
extern void *__libc_memalign(size_t align, size_t size);
extern void __libc_free(void *p);

static __thread int counting;
static __thread unsigned long long calls;

static void note(void) {
    if (counting) calls++;
}

/* Starts counting on this thread from 0. */
void ewb_count_start(void) {
    calls = 0;
    counting = 1;
}

/* Stops counting on this thread; the calls since the start. */
unsigned long long ewb_count_stop(void) {
    counting = 0;
    return calls;
}

void *malloc(size_t size) {
    note();
    return __libc_malloc(size);
}

void *calloc(size_t n, size_t size) {
    note();
    return __libc_calloc(n, size);
}

void *realloc(void *p, size_t size) {
    note();
    return __libc_realloc(p, size);
}

void free(void *p) {
    __libc_free(p);
}

void *memalign(size_t align, size_t size) {
    note();
    return __libc_memalign(align, size);
}

void *aligned_alloc(size_t align, size_t size) {
    note();
    return __libc_memalign(align, size);
}

int posix_memalign(void **out, size_t align, size_t size) {
    note();
    if (align == 0 || (align & (align - 1)) != 0 || align % sizeof(void *) != 0) return EINVAL;
    void *p = __libc_memalign(align, size);
    if (!p) return ENOMEM;
    *out = p;
    return 0;
}
