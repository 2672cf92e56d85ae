/* getrandom(2) answered from a fixed sequence, preloaded into the fuzz targets by .ci/fuzz.sh:
   every std hash table seeded by it gets the same keys on every run (CI fuzz gate only). */
#include <stddef.h>
#include <sys/types.h>
static unsigned long long state = 0x9E3779B97F4A7C15ULL;
ssize_t getrandom(void *buf, size_t len, unsigned int flags) {
    (void)flags;
    unsigned char *p = buf;
    for (size_t i = 0; i < len; i++) {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        p[i] = (unsigned char)(state >> 56);
    }
    return (ssize_t)len;
}
