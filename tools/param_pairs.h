/* Pairing two files' parameters by GROUP:NAME (c3dtool diff). */
#ifndef C3DTOOL_PARAM_PAIRS_H
#define C3DTOOL_PARAM_PAIRS_H

#include "c3d.h"

#include <stdint.h>

/* a_to_b[i]: the index in b of the partner of a's parameter i, -1 when b
 * has none; b_to_a the other way (arrays of c3d_param_count entries).  The
 * k-th parameter of a name in one file pairs with the k-th of that name in
 * the other (names compared without regard to case).  *comparisons (may be
 * NULL) grows by the name comparisons made.  0, or -1 when out of memory. */
int cli_pair_params(const c3d_file *a, const c3d_file *b, long *a_to_b, long *b_to_a,
                    uint64_t *comparisons);

#endif
