/* SHA-256 (FIPS 180-4) of a byte stream: the catalogue's content hash. */
#ifndef C3DTOOL_SHA256_H
#define C3DTOOL_SHA256_H

#include <stddef.h>
#include <stdint.h>

typedef struct sha256_ctx {
    uint32_t state[8];
    uint64_t length; /* bytes hashed so far */
    uint8_t block[64];
    size_t used; /* bytes waiting in block */
    int wide;    /* the CPU's SHA instructions are used */
} sha256_ctx;

void sha256_init(sha256_ctx *c);
void sha256_update(sha256_ctx *c, const void *data, size_t n);
/* The digest as 64 lower-case hex digits and a NUL. */
void sha256_hex(sha256_ctx *c, char out[65]);

#endif
