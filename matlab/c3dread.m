%C3DREAD  Read a C3D motion-capture file (libc3d).
%   T = C3DREAD(PATH) reads the file and returns a struct:
%
%     file                 PATH as given (C3DWRITE reopens it as its base)
%     info                 processor, storage, analog_format, frames,
%                          frames_declared, first_frame, last_frame,
%                          point_rate, analog_rate, points, analog_channels,
%                          samples_per_frame, events, force_plates,
%                          point_scale, gen_scale, point_units, diagnostics,
%                          file_size (as `c3dtool info`)
%     points               frames x points x 3 double, NaN where invalid
%     residuals            frames x points double, -1 where invalid
%     cameras              frames x points uint8 camera masks
%     point_labels         points x 1 cellstr; point_descriptions,
%                          point_kinds ('marker', 'angle', 'force', ...)
%                          and point_units alike
%     analog               samples x channels double, physical values
%                          (raw - OFFSET) * SCALE * GEN_SCALE
%     analog_raw           samples x channels single, the stored samples
%     analog_labels        channels x 1 cellstr; analog_descriptions and
%                          analog_units alike
%     events               struct array: source ('header' or 'event'),
%                          label, context, description, subject, time (s),
%                          frame, icon_id, status
%     parameters           parameters.GROUP.PARAM, typed as stored: char as
%                          a string or a cell of strings, bytes uint8,
%                          int16 int16, floats single
%     diagnostics          struct array: code, name, offset, message; what
%                          the library repaired to read the file
%     time                 time.points (frames x 1) and time.analog
%                          (samples x 1) seconds, time.base
%
%   T = C3DREAD(PATH, 'strict', true) refuses a file the library had to
%   repair (error libc3d:strict).  C3DREAD(PATH, 'time', 'trial') counts
%   times from the first frame instead of capture time (frame n at
%   (n - 1) / point_rate, the base of EVENT:TIMES and of c3dtool).
%
%   C3DREAD(PATH, 'threads', N) decodes the data on N threads (same values).
%   C3DREAD(PATH, 'stream', true) reads through a stream a block of frames
%   at a time: the same arrays, faster and with less memory for large
%   files, but DIAGNOSTICS then lists only the header's and parameters'
%   repairs (not those of the data values, e.g. non-finite coordinates).
%
%   Errors carry identifiers: libc3d:open (the system cannot open the
%   path), libc3d:format (not a C3D file, or one that cannot be read),
%   libc3d:strict, libc3d:args, libc3d:nomem.
%
%   Example:
%     t = c3dread('walk.c3d');
%     plot(t.time.points, t.points(:, 1, 3));
%
%   See also C3DFORCES, C3DWRITE.
