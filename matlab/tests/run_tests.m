% The Octave binding's tests, run by ctest (matlab/CMakeLists.txt):
%   octave-cli matlab/tests/run_tests.m
% Environment: C3D_MEX_DIR (build/matlab), C3DTOOL (the c3dtool binary),
% C3D_SAMPLES or C3D_SAMPLES_DEFAULT (the sample files), C3D_TEST_WORK (a
% scratch folder).  Values are compared with c3dtool's output, which
% prints the shortest decimal of each float32: read back and rounded to
% single, ours must be the same number.  Exit status 0 passed, 1 failed,
% 77 skipped (no sample files; the checks on a synthetic file ran).
1;

function check(cond, varargin)
  global failures
  if ~cond
    failures{end + 1} = sprintf(varargin{:});
    fprintf(2, 'FAIL: %s\n', failures{end});
  end
end

function out = run_tool(varargin)
  global tool
  cmd = tool;
  for k = 1:numel(varargin)
    cmd = [cmd ' ' shell_quote(varargin{k})];
  end
  [status, out] = system([cmd ' 2>/dev/null']);
  if status ~= 0
    error('test:tool', '%s failed with status %d', cmd, status);
  end
end

function s = shell_quote(a)
  s = ['''' strrep(a, '''', '''\''''') ''''];
end

% The fields of one CSV line (RFC 4180 quotes).
function cells = csv_fields(line)
  cells = {};
  field = ''; quoted = false; k = 1;
  while k <= numel(line)
    c = line(k);
    if quoted
      if c == '"' && k < numel(line) && line(k + 1) == '"'
        field(end + 1) = '"'; k = k + 1;
      elseif c == '"'
        quoted = false;
      else
        field(end + 1) = c;
      end
    elseif c == '"'
      quoted = true;
    elseif c == ','
      cells{end + 1} = field; field = '';
    else
      field(end + 1) = c;
    end
    k = k + 1;
  end
  cells{end + 1} = field;
end

% The numbers of a c3dtool CSV (header row skipped), empty cells NaN, as
% many columns as the header names (dlmread drops empty trailing ones).
function m = csv_numbers(text)
  global work
  f = fullfile(work, 'table.csv');
  fid = fopen(f, 'w'); fwrite(fid, text); fclose(fid);
  lines = strsplit(strtrim(text), "\n");
  width = numel(csv_fields(lines{1}));
  if numel(lines) < 2
    m = zeros(0, width);
  else
    m = dlmread(f, ',', 1, 0, 'emptyvalue', NaN);
    m(:, end + 1:width) = NaN;
  end
end

function ok = same_single(a, b)
  ok = isequal(size(a), size(b)) && isequaln(single(a), single(b));
end

function describe_mismatch(what, a, b)
  if ~isequal(size(a), size(b))
    fprintf(2, '  %s: size %s vs %s\n', what, mat2str(size(a)), mat2str(size(b)));
    return;
  end
  d = find(~(single(a(:)) == single(b(:)) | (isnan(a(:)) & isnan(b(:)))), 1);
  if ~isempty(d)
    fprintf(2, '  %s: element %d: %.9g vs %.9g\n', what, d, a(d), b(d));
  end
end

function check_points(path, t)
  m = csv_numbers(run_tool('points', path));
  [nf, np, ~] = size(t.points);
  check(size(m, 1) == nf, '%s: points: %d rows vs %d frames', path, size(m, 1), nf);
  if size(m, 1) ~= nf || nf == 0, return; end
  check(isequal(m(:, 1), (t.info.first_frame:t.info.last_frame)'), '%s: frame numbers', path);
  check(max(abs(m(:, 2) - t.time.points)) < 1e-6 * max(1, max(abs(m(:, 2)))), '%s: frame times', path);
  ours = reshape(permute(t.points, [1 3 2]), nf, 3 * np);
  ok = same_single(m(:, 3:end), ours);
  if ~ok, describe_mismatch('points', m(:, 3:end), ours); end
  check(ok, '%s: points differ from c3dtool points', path);
  if np > 0
    long = csv_numbers(run_tool('points', path, '--layout', 'long', '--frames', ...
                                sprintf('%d:%d', t.info.first_frame, t.info.first_frame + 4)));
    rows = min(5, nf) * np;
    res = t.residuals(1:min(5, nf), :)'; cam = double(t.cameras(1:min(5, nf), :))';
    check(same_single(long(1:rows, 7), res(:)), '%s: residuals differ (long layout)', path);
    check(isequal(long(1:rows, 8), cam(:)), '%s: camera masks differ (long layout)', path);
  end
end

function check_analog(path, t)
  if t.info.analog_channels == 0 || isempty(t.analog), return; end
  m = csv_numbers(run_tool('analog', path));
  check(isequal(m(:, 1), (0:size(t.analog, 1) - 1)'), '%s: sample numbers', path);
  check(max(abs(m(:, 2) - t.time.analog)) < 1e-6 * max(1, max(abs(m(:, 2)))), '%s: sample times', path);
  ok = same_single(m(:, 3:end), t.analog);
  if ~ok, describe_mismatch('analog', m(:, 3:end), t.analog); end
  check(ok, '%s: analog differs from c3dtool analog', path);
  raw = csv_numbers(run_tool('analog', path, '--raw'));
  check(same_single(raw(:, 3:end), t.analog_raw), '%s: analog_raw differs from c3dtool analog --raw', path);
end

% c3dtool events: source,label,context,time,frame,description (quoted
% when a field holds a comma; the sample files' fields do not).
function check_events(path, t)
  text = run_tool('events', path);
  lines = strsplit(strtrim(text), "\n");
  n = numel(lines) - 1;
  check(n == numel(t.events), '%s: %d events vs c3dtool''s %d', path, numel(t.events), n);
  for k = 1:min(n, numel(t.events))
    cells = csv_fields(lines{k + 1});
    e = t.events(k);
    check(strcmp(cells{1}, e.source), '%s: event %d source %s vs %s', path, k, e.source, cells{1});
    check(strcmp(cells{2}, e.label), '%s: event %d label', path, k);
    check(strcmp(cells{3}, e.context), '%s: event %d context', path, k);
    check(single(str2double(cells{4})) == single(e.time), '%s: event %d time %.9g vs %s', ...
          path, k, e.time, cells{4});
    check(str2double(cells{5}) == e.frame, '%s: event %d frame', path, k);
  end
end

function check_forces(path, t)
  if t.info.force_plates == 0, return; end
  warning('off', 'libc3d:plate');
  f = c3dforces(path);
  g = c3dforces(t);   % from the struct: the same numbers
  warning('on', 'libc3d:plate');
  usable = find(cellfun(@isempty, {f.error}));
  check(numel(f) == t.info.force_plates, '%s: %d plates', path, numel(f));
  if isempty(usable), return; end
  m = csv_numbers(run_tool('forces', path));
  check(size(m, 2) == 2 + 10 * numel(usable), '%s: forces columns', path);
  for k = 1:numel(usable)
    p = f(usable(k));
    c = 2 + 10 * (k - 1);
    ours = [p.force p.moment p.cop p.tz];
    ok = same_single(m(:, c + 1:c + 10), ours);
    if ~ok, describe_mismatch(sprintf('plate %d', p.plate), m(:, c + 1:c + 10), ours); end
    check(ok, '%s: plate %d differs from c3dtool forces', path, p.plate);
    check(isequaln(p.force, g(usable(k)).force) && isequaln(p.cop, g(usable(k)).cop), ...
          '%s: plate %d: c3dforces(t) differs from c3dforces(path)', path, p.plate);
  end
  % one row per frame, metres and N m
  % (POINT:UNITS not a length SI knows: no usable plate for either)
  warning('off', 'libc3d:plate');
  r = c3dforces(path, 'point_rate', true, 'si', true);
  warning('on', 'libc3d:plate');
  si = find(cellfun(@isempty, {r.error}));
  if ~isempty(si)
    m = csv_numbers(run_tool('forces', path, '--point-rate', '--si'));
    p = r(si(1));
    check(same_single(m(:, 3:12), [p.force p.moment p.cop p.tz]), '%s: forces --point-rate --si', path);
    check(max(abs(m(:, 2) - p.time)) < 1e-6 * max(1, max(abs(m(:, 2)))), '%s: forces frame times', path);
  end
  % the baseline window of c3dtool forces --zero A:B
  a = t.info.first_frame; b = min(t.info.last_frame, a + 9);
  z = c3dforces(path, 'zero', [a b]);
  m = csv_numbers(run_tool('forces', path, '--zero', sprintf('%d:%d', a, b)));
  p = z(usable(1));
  check(same_single(m(:, 3:12), [p.force p.moment p.cop p.tz]), '%s: forces --zero %d:%d', path, a, b);
  check(isequal(p.zero, [a b]), '%s: zero window reported', path);
end

function check_info(path, t)
  text = run_tool('info', path);
  keys = {'frames', 'first_frame', 'last_frame', 'point_rate', 'analog_rate', 'points', ...
          'analog_channels', 'samples_per_frame', 'events', 'force_plates', 'point_scale', ...
          'gen_scale', 'diagnostics'};
  for k = 1:numel(keys)
    v = regexp(text, ['(?m)^' keys{k} ': (\S+)'], 'tokens', 'once');
    check(~isempty(v) && single(str2double(v{1})) == single(t.info.(keys{k})), ...
          '%s: info.%s', path, keys{k});
  end
  for key = {'processor', 'storage', 'analog_format', 'point_units'}
    v = regexp(text, ['(?m)^' key{1} ': ?([^\n]*)'], 'tokens', 'once');
    check(~isempty(v) && strcmp(strtrim(v{1}), t.info.(key{1})), '%s: info.%s', path, key{1});
  end
  % the stored labels, but for duplicates the library renames (LANK_2)
  labels = t.parameters.POINT.LABELS;
  n = min(numel(labels), numel(t.point_labels));
  same = strcmp(labels(1:n), t.point_labels(1:n)) | ...
         strcmp(labels(1:n), regexprep(t.point_labels(1:n), '_\d+$', ''));
  check(iscellstr(labels) && all(same), '%s: POINT:LABELS vs point_labels', path);
  check(isa(t.parameters.POINT.USED, 'int16') && double(t.parameters.POINT.USED) == t.info.points, ...
        '%s: POINT:USED typed as stored', path);
end

function check_roundtrip(path, t)
  global work
  out = fullfile(work, 'roundtrip.c3d');
  c3dwrite(t, out);
  [status, msg] = system([tool_cmd() ' diff ' shell_quote(path) ' ' shell_quote(out) ' 2>&1']);
  check(status == 0, '%s: c3dwrite(c3dread(p)) differs: %s', path, msg);
  % an edit shows: one coordinate moved, one event added, a parameter set
  u = t;
  k = find(all(isfinite(u.points(:, :, 1)), 1), 1);
  if ~isempty(k)
    u.points(1, k, 1) = u.points(1, k, 1) + 25;
  end
  u.events(end + 1) = struct('source', 'event', 'label', 'Test', 'context', 'Left', ...
      'description', 'added by run_tests.m', 'subject', '', 'time', u.time.points(end), ...
      'frame', 0, 'icon_id', 0, 'status', 1);
  u.parameters.SUBJECTS.MATLAB_NOTE = 'edited';
  if isfield(u.parameters, 'FORCE_PLATFORM') && isfield(u.parameters.FORCE_PLATFORM, 'ORIGIN')
    origin = u.parameters.FORCE_PLATFORM.ORIGIN;
    u.parameters.FORCE_PLATFORM.ORIGIN = origin + single(0.5);  % keeps its shape
  end
  c3dwrite(u, out, 'processor', 'intel', 'storage', 'float');
  v = c3dread(out);
  check(strcmp(v.info.processor, 'intel') && strcmp(v.info.storage, 'float'), '%s: encoding options', path);
  if ~isempty(k)
    check(single(v.points(1, k, 1)) == single(u.points(1, k, 1)), '%s: edited point not written', path);
    ok = isequaln(single(v.points), single(u.points));
    check(ok, '%s: points after an edit', path);
  end
  check(numel(v.events) == numel(u.events) && strcmp(v.events(end).label, 'Test') && ...
        strcmp(v.events(end).context, 'Left') && single(v.events(end).time) == single(u.time.points(end)), ...
        '%s: added event', path);
  check(strcmp(v.parameters.SUBJECTS.MATLAB_NOTE, 'edited'), '%s: added parameter', path);
  if isfield(u.parameters, 'FORCE_PLATFORM') && isfield(u.parameters.FORCE_PLATFORM, 'ORIGIN')
    check(isequal(v.parameters.FORCE_PLATFORM.ORIGIN, u.parameters.FORCE_PLATFORM.ORIGIN), ...
          '%s: edited FORCE_PLATFORM:ORIGIN (shape and values)', path);
  end
  if ~isempty(u.analog)
    check(max(abs(v.analog(:) - u.analog(:))) <= 1e-5 * max(1, max(abs(u.analog(:)))), ...
          '%s: analog after conversion to float', path);
  end
  [status, ~] = system([tool_cmd() ' diff ' shell_quote(path) ' ' shell_quote(out) ' >/dev/null 2>&1']);
  check(status == 1, '%s: c3dtool diff does not see the edit (status %d)', path, status);
end

function check_cut(path, t)
  global work
  if t.info.frames < 20, return; end
  a = t.info.first_frame + 5; b = t.info.first_frame + 14; k = (a:b) - t.info.first_frame + 1;
  u = t;
  n = t.info.samples_per_frame;
  u.points = u.points(k, :, :); u.residuals = u.residuals(k, :); u.cameras = u.cameras(k, :);
  s = (k(1) - 1) * n + 1 : k(end) * n;
  if ~isempty(u.analog)
    u.analog = u.analog(s, :); u.analog_raw = u.analog_raw(s, :);
  end
  u.info.first_frame = a;
  ours = fullfile(work, 'cut_octave.c3d');
  theirs = fullfile(work, 'cut_c3dtool.c3d');
  c3dwrite(u, ours);
  run_tool('cut', path, theirs, '--frames', sprintf('%d:%d', a, b));
  % header event times are stored from the first frame: c3dtool cut and
  % c3dwrite shift them by the same amount, each rounding to float32
  [status, msg] = system([tool_cmd() ' diff --tolerance 1e-6 ' shell_quote(theirs) ' ' ...
                          shell_quote(ours) ' 2>&1']);
  check(status == 0, '%s: cut copy differs from c3dtool cut: %s', path, msg);
end

function s = ifelse_text(ok)
  if ok, s = 'ok'; else, s = 'FAILED'; end
end

% Points and channels removed and added by label: the file's values are
% the struct's, in c3dtool's output too.
function check_layout_edit(path, t)
  global work
  if size(t.points, 2) < 3 || t.info.frames == 0, return; end
  u = t;
  gone = u.point_labels{2};
  per_point = {'residuals', 'cameras'};
  u.points(:, 2, :) = [];
  for k = 1:numel(per_point), u.(per_point{k})(:, 2) = []; end
  for name = {'point_labels', 'point_descriptions', 'point_kinds', 'point_units'}
    u.(name{1})(2) = [];
  end
  nf = size(u.points, 1);
  u.points(:, end + 1, :) = reshape([1:nf; 2 * (1:nf); 3 * (1:nf)]', nf, 1, 3);
  u.residuals(:, end + 1) = 0.5; u.cameras(:, end + 1) = uint8(3);
  u.point_labels{end + 1} = 'MATLAB_NEW'; u.point_descriptions{end + 1} = 'added';
  if ~isempty(u.analog)
    u.analog(:, end + 1) = sin((1:size(u.analog, 1))' / 10) * 100;
    u.analog_raw(:, end + 1) = 0;
    u.analog_labels{end + 1} = 'MATLAB_CH'; u.analog_units{end + 1} = 'N';
    u.analog_descriptions{end + 1} = 'added channel';
  end
  out = fullfile(work, 'layout.c3d');
  c3dwrite(u, out);
  v = c3dread(out);
  check(isequal(v.point_labels, u.point_labels), '%s: labels after removing %s and adding one', path, gone);
  % integer storage holds coordinates in steps of POINT:SCALE, and every
  % file the residual as a byte times |POINT:SCALE|
  step = abs(v.info.point_scale);
  if strcmp(v.info.storage, 'float'), tol = 0; else, tol = step / 2; end
  check(isequaln(single(v.points(:, 1:end - 1, :)), single(u.points(:, 1:end - 1, :))), ...
        '%s: kept points after a layout edit', path);
  d = abs(v.points(:, end, :) - u.points(:, end, :));
  check(all(d(:) <= tol * (1 + 1e-6)), '%s: the new point (max error %g, step %g)', path, max(d(:)), step);
  check(isequal(v.cameras(:, end), u.cameras(:, end)) && all(abs(v.residuals(:, end) - 0.5) <= step), ...
        '%s: new point residuals and cameras', path);
  m = csv_numbers(run_tool('points', out, '--points', 'MATLAB_NEW'));
  check(same_single(m(:, 3:5), squeeze(v.points(:, end, :))), '%s: c3dtool reads the new point', path);
  if ~isempty(u.analog)
    check(strcmp(v.analog_labels{end}, 'MATLAB_CH') && strcmp(v.analog_units{end}, 'N'), ...
          '%s: new channel label and unit', path);
    scale = double(v.parameters.ANALOG.SCALE(end)) * v.info.gen_scale;
    check(max(abs(v.analog(:, end) - u.analog(:, end))) <= abs(scale) / 2 + 1e-9, ...
          '%s: new channel values (scale %g)', path, scale);
    check(isequal(v.analog(:, 1:end - 1), t.analog), '%s: the other channels unchanged', path);
  end
end

function s = tool_cmd()
  global tool
  s = tool;
end

function check_error(id, fn, varargin)
  try
    fn(varargin{:});
    check(false, 'no error, expected %s', id);
  catch err
    check(strcmp(err.identifier, id), 'error %s (%s), expected %s', err.identifier, err.message, id);
  end
end

function check_errors(sample)
  global work
  check_error('libc3d:open', @c3dread, fullfile(work, 'no such file.c3d'));
  check_error('libc3d:open', @c3dread, work);  % a folder
  fid = fopen(sample, 'r'); bytes = fread(fid, Inf, 'uint8=>uint8'); fclose(fid);
  bad = fullfile(work, 'damaged.c3d');
  damaged = bytes; damaged(2) = 0;  % header key byte, 0x50 in a C3D file
  fid = fopen(bad, 'w'); fwrite(fid, damaged); fclose(fid);
  check_error('libc3d:format', @c3dread, bad);
  fid = fopen(bad, 'w'); fwrite(fid, bytes(1:300)); fclose(fid);  % cut inside the header
  check_error('libc3d:format', @c3dread, bad);
  try
    c3dread(bad);
  catch err
    check(~isempty(strfind(err.message, bad)), 'the message names the file: %s', err.message);
  end
  % cut inside the parameters: read with repairs, refused by 'strict'
  short = fullfile(work, 'short.c3d');
  fid = fopen(short, 'w'); fwrite(fid, bytes(1:700)); fclose(fid);
  t = c3dread(short);
  check(t.info.diagnostics > 0 && numel(t.diagnostics) == t.info.diagnostics && t.info.frames == 0, ...
        'a file cut in its parameters reads with repairs');
  check_error('libc3d:strict', @c3dread, short, 'strict', true);
  check_error('libc3d:args', @c3dread, 42);
  check_error('libc3d:args', @c3dread, sample, 'colour', 'red');
  check_error('libc3d:args', @c3dwrite, struct('points', 'x'), fullfile(work, 'x.c3d'));
  check_error('libc3d:write', @c3dwrite, c3dread(sample), fullfile(work, 'no', 'such', 'dir.c3d'));
end

function check_help()
  for fn = {'c3dread', 'c3dforces', 'c3dwrite'}
    text = evalc(['help ' fn{1}]);
    check(~isempty(strfind(text, upper(fn{1}))) && ~isempty(strfind(text, 'libc3d')), ...
          'help %s shows no help text', fn{1});
  end
end

function check_file(path)
  t = c3dread(path);
  % read through a stream: the same struct, but for the diagnostics the
  % data values give (DATA_VALUE), which only the full open decodes
  s = c3dread(path, 'stream', true);
  a = rmfield(t, 'diagnostics'); b = rmfield(s, 'diagnostics');
  a.info = rmfield(a.info, 'diagnostics'); b.info = rmfield(b.info, 'diagnostics');
  check(isequaln(a, b), '%s: stream and full open differ', path);
  names = {t.diagnostics.name};
  check(numel(s.diagnostics) == sum(~strcmp(names, 'DATA_VALUE')), '%s: stream diagnostics', path);
  check_info(path, t);
  check_points(path, t);
  check_analog(path, t);
  check_events(path, t);
  check_forces(path, t);
  check_roundtrip(path, t);
  check_cut(path, t);
  check_layout_edit(path, t);
end

% ---- main ----------------------------------------------------------------
global failures tool work
failures = {};
mexdir = getenv('C3D_MEX_DIR');
tool = getenv('C3DTOOL');
work = getenv('C3D_TEST_WORK');
if isempty(mexdir) || isempty(tool)
  fprintf(2, 'run_tests.m: set C3D_MEX_DIR and C3DTOOL (ctest does)\n');
  exit(2);
end
if isempty(work), work = tempname(); end
if ~exist(work, 'dir'), mkdir(work); end
addpath(mexdir);
% c3dtool writes CSV with '\n' and a C locale
setenv('LC_ALL', 'C');

check_help();

% A synthetic trial first: it needs no sample file.
synth = fullfile(work, 'synth.c3d');
run_tool('synth', synth, '--frames', '300', '--points', '12', '--analog', '8', '--storage', 'integer');
check_file(synth);
check_errors(synth);
t = c3dread(synth);
check(strcmp(c3dread(synth, 'time', 'trial').time.base, 'trial'), 'time base option');
% a file made from a struct alone (no base file): same values
t.file = '';
made = fullfile(work, 'from_struct.c3d');
c3dwrite(t, made);
u = c3dread(made);
check(isequaln(single(u.points), single(t.points)), 'struct-only write: points');
% integer storage: new channels get a SCALE of max|value| / 32000
check(max(abs(u.analog(:) - t.analog(:))) <= max(abs(t.analog(:))) / 32000, 'struct-only write: analog');
check(isequal(u.point_labels, t.point_labels) && isequal(u.analog_labels, t.analog_labels), ...
      'struct-only write: labels');
check(numel(u.events) == numel(t.events) && isequal(u.parameters.ANALOG.GEN_SCALE, t.parameters.ANALOG.GEN_SCALE), ...
      'struct-only write: events and parameters');

samples = getenv('C3D_SAMPLES');
if isempty(samples), samples = getenv('C3D_SAMPLES_DEFAULT'); end
files = {'sample_10/TYPE-2.C3D', 'sample_01/Eb015pi.c3d', 'sample_02/sgi_real.c3d', ...
         'sample_03/gait-pig.c3d', 'sample_04/sub_labels.c3d', 'sample_15/FP1.C3D', ...
         'sample_28/type1.C3D', 'sample_07/16bitanalog.c3d', 'sample_30/marche281.c3d', ...
         'sample_06/newwalk.c3d'};
have_samples = ~isempty(samples) && exist(fullfile(samples, files{1}), 'file');
if have_samples
  for k = 1:numel(files)
    path = fullfile(samples, files{k});
    if ~exist(path, 'file')
      check(false, 'sample file %s missing', path);
      continue;
    end
    n = numel(failures);
    check_file(path);
    printf('%-40s %s\n', files{k}, ifelse_text(numel(failures) == n));
  end
  % a sample written from its struct alone (integer storage, GEN_SCALE
  % not 1): its forces within the new quantisation
  t = c3dread(fullfile(samples, 'sample_01/Eb015pi.c3d'));
  t.file = '';
  c3dwrite(t, made);
  f = c3dforces(made); g = c3dforces(fullfile(samples, 'sample_01/Eb015pi.c3d'));
  check(max(abs(f(1).force(:) - g(1).force(:))) < 0.1, 'Eb015pi from its struct alone: forces');
  t = c3dread(fullfile(samples, files{1}));
  check(t.info.diagnostics > 0, 'TYPE-2.C3D has a repair');
  check_error('libc3d:strict', @c3dread, fullfile(samples, files{1}), 'strict', true);
end

if ~isempty(failures)
  fprintf(2, '%d failures\n', numel(failures));
  exit(1);
end
if ~have_samples
  printf('SKIP: sample files not found in "%s" (set C3D_SAMPLES); the synthetic file passed\n', samples);
  exit(77);
end
printf('all passed\n');
exit(0);
