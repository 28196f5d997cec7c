function build_mex(outdir)
%BUILD_MEX  Build c3dread, c3dforces and c3dwrite with MATLAB's mex.
%   BUILD_MEX compiles the library (src/*.c) and the binding (matlab/*.c)
%   into build/matlab under the repository; BUILD_MEX(OUTDIR) puts the MEX
%   files and their help files in OUTDIR.  Then addpath(OUTDIR).
%
%   It needs a C11 compiler that mex knows (mex -setup C) on Linux or
%   macOS (the library uses POSIX calls).  In GNU Octave the same script
%   runs Octave's mex (mkoctfile --mex); `make octave` does that with the
%   project's CMake build instead.
  here = fileparts(mfilename('fullpath'));
  root = fileparts(here);
  if nargin < 1
    outdir = fullfile(root, 'build', 'matlab');
  end
  objdir = fullfile(outdir, 'obj');
  if ~exist(objdir, 'dir')
    mkdir(objdir);
  end
  is_octave = exist('OCTAVE_VERSION', 'builtin') ~= 0;
  cflags = '-std=c11 -O2 -D_POSIX_C_SOURCE=200809L';
  if is_octave
    % large outputs are made by Octave itself (no copy on return)
    cflags = [cflags ' -DC3DMEX_OCTAVE'];
    setenv('CFLAGS', cflags);
    flags = {};
  else
    flags = {'-R2018a', ['CFLAGS=$CFLAGS ' cflags]};
  end
  includes = {['-I' fullfile(root, 'include')], ['-I' fullfile(root, 'src')]};

  lib = dir(fullfile(root, 'src', '*.c'));
  common = {'c3dmex', 'c3dmex_read', 'c3dmex_build'};
  sources = [fullfile(root, 'src', {lib.name}), fullfile(here, strcat(common, '.c'))];
  objects = cell(1, numel(sources));
  for k = 1:numel(sources)
    [~, name] = fileparts(sources{k});
    objects{k} = fullfile(objdir, [name object_extension()]);
    if is_octave
      mex(flags{:}, includes{:}, '-c', sources{k}, '-o', objects{k});
    else
      mex(flags{:}, includes{:}, '-c', sources{k}, '-outdir', objdir);
    end
  end
  for fn = {'c3dread', 'c3dforces', 'c3dwrite'}
    src = fullfile(here, [fn{1} '.c']);
    if is_octave
      mex(flags{:}, includes{:}, src, objects{:}, '-lpthread', '-lm', '-o', ...
          fullfile(outdir, [fn{1} '.mex']));
    else
      mex(flags{:}, includes{:}, src, objects{:}, '-lpthread', '-outdir', outdir);
    end
    copyfile(fullfile(here, [fn{1} '.m']), fullfile(outdir, [fn{1} '.m']));
  end
  fprintf('built in %s: addpath(''%s'')\n', outdir, outdir);
end

function ext = object_extension()
  if ispc()
    ext = '.obj';
  else
    ext = '.o';
  end
end
