/* Point kinds kept consistent by the point edits (edit.c calls these;
 * kinds.c implements them).  Not installed. */
#ifndef C3D_KINDS_H
#define C3D_KINDS_H

#include "c3d_internal.h"

/* Before point `point` is renamed to new_label: every kind-list entry that
 * names the point gets the new name inserted right after it (the old entry
 * stays until c3d__kinds_drop_renamed), so a failure half-way never changes
 * a point's kind. */
c3d_status c3d__kinds_add_alias(c3d_file *f, size_t point, const char *new_label);
/* While point `point` is renamed from `label` to `now`, or removed (now
 * NULL), before the model knows: the kind-list entries naming `label` that
 * no other point answers to are removed. */
c3d_status c3d__kinds_drop_renamed(c3d_file *f, const char *label, size_t point, const char *now);

#endif
