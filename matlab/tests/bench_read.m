% c3dread's time and peak memory on one file (numbers for bench/RESULTS.md,
% not a test):
%   octave-cli matlab/tests/bench_read.m FILE [THREADS [stream]]
% with build/matlab on the path (C3D_MEX_DIR, default build/matlab).
args = argv();
if isempty(args)
  fprintf(2, 'usage: octave-cli matlab/tests/bench_read.m FILE [THREADS [stream]]\n');
  exit(2);
end
mexdir = getenv('C3D_MEX_DIR');
if isempty(mexdir), mexdir = fullfile(pwd, 'build', 'matlab'); end
addpath(mexdir);
path = args{1};
threads = 0;
if numel(args) > 1, threads = str2double(args{2}); end
stream = numel(args) > 2 && strcmp(args{3}, 'stream');
opts = {'threads', threads, 'stream', stream};
t = c3dread(path, opts{:});  % the page cache and the allocator warmed
bytes = 0;
for name = {'points', 'residuals', 'cameras', 'analog', 'analog_raw'}
  x = t.(name{1});
  w = whos('x');
  bytes = bytes + w.bytes;
end
clear t x;
n = 5; ms = zeros(1, n);
for k = 1:n
  tic; t = c3dread(path, opts{:}); ms(k) = toc * 1000; clear t;
end
status = fileread('/proc/self/status');
printf('file %s\nthreads %d\nstream %d\nc3dread_ms %.0f (median of %d: %s)\narrays_MB %.1f\n', path, ...
       threads, stream, median(ms), n, mat2str(round(ms)), bytes / 1e6);
printf('peak_rss_MB %.1f\n', str2double(regexp(status, 'VmHWM:\s*(\d+)', 'tokens', 'once'){1}) / 1024);
exit(0);
