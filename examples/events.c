/* events.c: header and EVENT-group events behind one list; adding, changing
 * and removing events.  Usage: events FILE (the example file of mkexample). */
#include <c3d.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "events: FAILED: %s\n", what);
        exit(1);
    }
}

static void print_events(const c3d_file *f)
{
    for (size_t i = 0; i < c3d_event_count(f); i++) {
        c3d_event e;
        c3d_event_at(f, i, &e);
        printf("%-6s %-12s %-6s %.3f s frame %lld\n",
               e.source == C3D_EVENT_HEADER ? "header" : "EVENT", e.label, e.context, e.time,
               (long long)e.frame);
    }
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: events FILE\n");
        return 2;
    }
    c3d_file *f;
    c3d_error err;
    if (c3d_open_path(&f, argv[1], NULL, &err) != C3D_OK) {
        fprintf(stderr, "%s: %s\n", argv[1], err.message);
        return 1;
    }
    print_events(f);
    /* Header event times count from the first stored frame (frame 1 +
     * round(0.03 * 100) = 4); EVENT:TIMES are capture-absolute
     * (round(0.02 * 100) + 1 = 3, round(0.07 * 100) + 1 = 8). */
    const char *labels[3] = {"RHS1", "Foot Strike", "Foot Off"};
    const int64_t frames[3] = {4, 3, 8};
    require(c3d_event_count(f) == 3, "three events");
    for (size_t i = 0; i < 3; i++) {
        c3d_event e;
        require(c3d_event_at(f, i, &e) == C3D_OK && strcmp(e.label, labels[i]) == 0 &&
                    e.frame == frames[i],
                "event");
    }
    c3d_event e;
    c3d_event_at(f, 2, &e);
    require(strcmp(e.context, "Left") == 0 && strcmp(e.subject, "Ex") == 0 && e.icon_id == 2 &&
                e.source == C3D_EVENT_PARAMETER,
            "Foot Off fields");

    /* A new EVENT-group event at 0.05 s (frame round(5) + 1 = 6). */
    c3d_event add = {0};
    add.source = C3D_EVENT_PARAMETER;
    add.label = "Foot Strike";
    add.context = "Left";
    add.description = "heel contact";
    add.subject = "Ex";
    add.time = 0.05;
    size_t index;
    require(c3d_add_event(f, &add, &index) == C3D_OK && c3d_event_count(f) == 4, "add");
    require(c3d_event_at(f, index, &e) == C3D_OK && e.frame == 6, "added event's frame");
    uint32_t used;
    require(c3d_param_uint(c3d_find_param(f, "EVENT:USED"), 0, &used) == C3D_OK && used == 3,
            "EVENT:USED follows");
    add.time = 0.06; /* move it one frame later */
    require(c3d_set_event(f, index, &add) == C3D_OK && c3d_event_at(f, index, &e) == C3D_OK &&
                e.frame == 7,
            "set");
    require(c3d_remove_event(f, 0) == C3D_OK && c3d_event_count(f) == 3, "remove RHS1");
    require(c3d_event_at(f, 0, &e) == C3D_OK && e.source == C3D_EVENT_PARAMETER, "RHS1 gone");
    /* A header event label holds at most four characters. */
    c3d_event header = {0};
    header.source = C3D_EVENT_HEADER;
    header.label = "TOO LONG";
    require(c3d_add_event(f, &header, NULL) != C3D_OK, "long header label refused");
    print_events(f);
    c3d_close(f);
    puts("events: ok");
    return 0;
}
