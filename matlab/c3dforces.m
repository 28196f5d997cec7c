%C3DFORCES  Force-plate outputs of a C3D file in the lab frame (libc3d).
%   F = C3DFORCES(PATH) or F = C3DFORCES(T), T a struct from C3DREAD
%   (edits of T.analog count), returns a 1 x plates struct array:
%
%     plate      1-based number
%     type       FORCE_PLATFORM:TYPE
%     channels   1-based analog channels of the plate
%     corners    4 x 3, corner k in row k, lab frame, POINT:UNITS
%     origin     1 x 3, FORCE_PLATFORM:ORIGIN after the sign repair
%     force      samples x 3 ground reaction force on the subject, N
%     moment     samples x 3 moment about the plate origin, lab axes,
%                N x POINT:UNITS
%     cop        samples x 3 centre of pressure, NaN while unloaded
%     tz         samples x 1 free moment about the surface normal
%     time       samples x 1 seconds (as T.time.analog)
%     zero       [first last] frames of the baseline removed, [] for none
%     error      '' or why the plate could not be computed (its arrays are
%                then empty and a libc3d:plate warning says so)
%
%   Options (name/value):
%     'zero', [A B]     baseline from frames A to B (the file's numbering)
%                       instead of FORCE_PLATFORM:ZERO; 'auto' finds the
%                       quietest unloaded window; 'none' removes none
%     'si', true        metres and N m
%     'point_rate', true  one row per frame (the frame's samples averaged)
%     'time', 'trial'   times from the first frame
%
%   Example:
%     f = c3dforces('walk.c3d');
%     plot(f(1).time, f(1).force(:, 3)); ylabel('Fz (N)');
%
%   See also C3DREAD, C3DWRITE.
