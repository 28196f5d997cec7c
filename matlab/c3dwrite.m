%C3DWRITE  Write a C3D file from a C3DREAD struct (libc3d).
%   C3DWRITE(T, PATH) writes what T holds.  The file T.file, when it still
%   reads, is the base: what T does not hold (header fields, rotations)
%   comes from it and only what T changed is edited, so an unedited
%   C3DWRITE(C3DREAD(P), Q) writes P's bytes.  Without it a new file is
%   made from T.info (rates, processor, storage, point units).
%
%   Edits taken from T:
%     points, residuals, cameras  frames x points (x 3); NaN marks a point
%                    invalid; the number of rows sets the frame count
%     point_labels   with the count unchanged and only new names, renames
%                    in place; otherwise points are matched by label: those
%                    whose label is gone are removed, new labels added at
%                    the end (the others keep the file's order)
%     analog         physical values, stored as raw samples
%                    OFFSET + value / (SCALE * GEN_SCALE) (rounded in
%                    integer storage); samples still equal to what
%                    analog_raw gives are stored as analog_raw
%     analog_labels, analog_units, analog_descriptions  as point_labels
%     events         the struct array (time in T.time.base)
%     parameters     changed, added or removed parameters (labels,
%                    descriptions, units and the EVENT group follow the
%                    fields above; layout parameters follow the arrays)
%     info.first_frame, info.point_rate
%
%   Options (name/value): 'processor', 'intel' | 'dec' | 'mips';
%   'storage', 'float' | 'integer'; 'point_scale', S.
%
%   The save is atomic: a temporary file in the target's folder renamed
%   over PATH, which is untouched on any error.  Errors: libc3d:write,
%   libc3d:encode (a value the encoding cannot hold), libc3d:args.
%
%   Example, a cut copy of frames 101 to 300:
%     t = c3dread('walk.c3d');  k = 101:300;  n = t.info.samples_per_frame;
%     t.points = t.points(k, :, :);  t.residuals = t.residuals(k, :);
%     t.cameras = t.cameras(k, :);  s = (k(1) - 1) * n + 1 : k(end) * n;
%     t.analog = t.analog(s, :);  t.analog_raw = t.analog_raw(s, :);
%     t.info.first_frame = t.info.first_frame + k(1) - 1;
%     c3dwrite(t, 'walk_cut.c3d');
%
%   See also C3DREAD, C3DFORCES.
