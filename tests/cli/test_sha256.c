/* tools/sha256.c against the FIPS 180-4 example digests, fed whole and in
 * odd pieces, with the CPU's SHA instructions (where it has them) and with
 * the portable rounds. */
#include "sha256.h"

#include <stdio.h>
#include <string.h>

static int failures;

static void check(const char *what, const char *data, size_t n, size_t repeat, size_t piece,
                  int portable, const char *want)
{
    sha256_ctx c;
    char hex[65];
    size_t r, i;
    sha256_init(&c);
    if (portable) c.wide = 0;
    for (r = 0; r < repeat; r++)
        for (i = 0; i < n; i += piece) sha256_update(&c, data + i, n - i < piece ? n - i : piece);
    sha256_hex(&c, hex);
    if (strcmp(hex, want) != 0) {
        printf("FAIL: %s (piece %zu, %s): %s, expected %s\n", what, piece,
               portable ? "portable" : "default", hex, want);
        failures++;
    }
}

int main(void)
{
    static const char two_blocks[] = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    static const char a64[] = "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa";
    size_t pieces[] = {1, 3, 63, 64, 65, 1000};
    int portable;
    size_t k;
    sha256_ctx probe;
    sha256_init(&probe);
    printf("SHA instructions: %s\n", probe.wide ? "used" : "not on this CPU");
    for (portable = 0; portable < 2; portable++) {
        for (k = 0; k < sizeof pieces / sizeof pieces[0]; k++) {
            check("empty", "", 0, 1, pieces[k], portable,
                  "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
            check("abc", "abc", 3, 1, pieces[k], portable,
                  "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
            check("448 bits", two_blocks, strlen(two_blocks), 1, pieces[k], portable,
                  "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
        }
        check("a million a", a64, 64, 1000000 / 64, 64, portable,
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    }
    printf("%d failure(s)\n", failures);
    return failures ? 1 : 0;
}
