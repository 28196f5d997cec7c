#!/bin/sh
# make bench: the bench/ programs and `c3dtool bench` on files made by
# `c3dtool synth`: one small file, one of at least 1 GB (made here and
# deleted after), files of each encoding, and a corpus of small files for
# --jobs.  Prints `key value` blocks; bench/RESULTS.md records a run.
#
#   sh bench/run.sh BUILD_DIR [WORK_DIR]
#   BIG_FRAMES (default 170000: 200 points, 200 channels x 4 samples, float:
#   6400 bytes a frame, 1.09 GB), MID_FRAMES (20000), CORPUS (1000 files),
#   REPEAT (5) in the environment change the sizes.
set -eu
build=${1:-build}
work=${2:-$build/bench-work}
big_frames=${BIG_FRAMES:-170000}
mid_frames=${MID_FRAMES:-20000}
corpus=${CORPUS:-1000}
repeat=${REPEAT:-5}
tool=$build/c3dtool
b=$build/bench
for p in "$tool" "$b/bench_decode" "$b/bench_params" "$b/bench_stream" "$b/bench_subset" "$b/bench_write" "$b/bench_floor"; do
  [ -x "$p" ] || { echo "bench: $p not built" >&2; exit 1; }
done
mkdir -p "$work"
big=$work/big.c3d
trap 'rm -f "$big" "$big.bench-save"' EXIT INT TERM

section() { printf '\n== %s\n' "$*"; }
shape="--points 200 --analog 200 --samples 4"

section machine
printf 'cpu %s\n' "$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)"
printf 'cores %s\n' "$(nproc 2>/dev/null || echo ?)"
printf 'compiler %s\n' "$(${CC:-cc} --version 2>/dev/null | head -1)"
printf 'kernel %s\n' "$(uname -r)"
printf 'thp %s\n' "$(cat /sys/kernel/mm/transparent_hugepage/enabled 2>/dev/null || echo ?)"
printf 'load %s\n' "$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo ?)"

section "making the files"
t0=$(date +%s)
"$tool" synth "$work/small.c3d"
"$tool" synth "$work/small-1mb.c3d" $shape --frames 160
for enc in intel-float intel-int dec-float dec-int mips-float mips-int; do
  "$tool" synth "$work/mid-$enc.c3d" $shape --frames "$mid_frames" \
    --processor "${enc%-*}" --storage "${enc#*-}"
done
"$tool" synth "$big" $shape --frames "$big_frames"
i=0
mkdir -p "$work/corpus"
while [ $i -lt "$corpus" ]; do
  [ -f "$work/corpus/c$i.c3d" ] || "$tool" synth "$work/corpus/c$i.c3d" --points 30 \
    --frames 300 --analog 8 --samples 5 --seed $i
  i=$((i + 1))
done
ls -l "$work/small.c3d" "$work/small-1mb.c3d" "$big" | awk '{print "size", $NF, $5}'
echo "made_in_s $(( $(date +%s) - t0 ))"
# the files just written go to disk now, not while the figures are taken
# (write-back of a gigabyte competes for memory bandwidth and the CPUs)
sync

section "full decode, each encoding ($mid_frames frames, 200 points, 200 x 4 analog)"
for enc in intel-float intel-int dec-float dec-int mips-float mips-int; do
  "$b/bench_decode" "$work/mid-$enc.c3d" "$repeat" 1
done

section "each encoding, ratio to memcpy: fresh arrays (and ratios to their floor and store floor) / arrays from a c3d_pool (memory door) / stream frame by frame"
# one line per encoding; the same files, c3dtool bench (median of REPEAT);
# full = open + points + physical analog
ratio() { "$tool" bench "$@" --repeat "$repeat" | awk '$1 == "ratio_to_memcpy" { print $2 }'; }
floor() { "$tool" bench "$@" --repeat "$repeat" |
  awk '$1 == "ratio_to_memcpy" { m = $2 } $1 == "ratio_to_floor" { f = $2 }
       $1 == "ratio_to_store_floor" { print m " floor " f " store_floor " $2 }'; }
for enc in intel-float intel-int dec-float dec-int mips-float mips-int; do
  f="$work/mid-$enc.c3d"
  echo "$enc fresh $(floor "$f") pool $(ratio "$f" --reuse --from memory) stream $(ratio "$f" --stream)"
done

section "the floor under a full open of the large file: pread, fresh memory"
"$b/bench_floor" "$big" "$repeat"

section "full decode of the large file: 1 and 2 threads, path and memory"
"$b/bench_decode" "$big" "$repeat" 1
"$b/bench_decode" "$big" "$repeat" 2
"$b/bench_decode" "$big" "$repeat" 1 memory
"$b/bench_decode" "$big" "$repeat" 2 memory

section "parameters only: 1 MB and large, the same parameters"
"$b/bench_params" "$work/small-1mb.c3d"
"$b/bench_params" "$big"

section "c3dtool info: 1 MB and large (best of 3: wall seconds, peak RSS KiB)"
info_time() {
  best=
  for k in 1 2 3; do
    r=$( { /usr/bin/time -f '%e %M' "$tool" info "$1" > /dev/null; } 2>&1 | tail -1)
    { [ -z "$best" ] || [ "${r%% *}" \< "${best%% *}" ]; } && best=$r
  done
  echo "info_s_rss_KiB $1 $best"
}
if [ -x /usr/bin/time ]; then
  info_time "$work/small-1mb.c3d"
  info_time "$big"
else
  echo "info_skipped no_/usr/bin/time"
fi

section "streaming frame by frame: small, large, large not in the page cache"
"$b/bench_stream" "$work/small.c3d"
"$b/bench_stream" "$big"
# drop this one file from the page cache (nothing else): read from disk
dd if="$big" iflag=nocache count=0 status=none 2>/dev/null || true
"$b/bench_stream" "$big"

section "one point / one channel of 200 over all frames"
"$b/bench_subset" "$big" point 100 "$repeat"
"$b/bench_subset" "$big" channel 100 "$repeat"
"$b/bench_subset" "$big" point 100 "$repeat" memory
"$b/bench_subset" "$big" channel 100 "$repeat" memory

section "saving"
"$b/bench_write" "$big" intel-float "$repeat"
for enc in intel-int dec-float dec-int mips-float mips-int; do
  "$b/bench_write" "$work/mid-intel-float.c3d" "$enc" "$repeat"
done
sync # the saves to a path above

section "c3dtool bench on the large file (the same cases through the CLI)"
"$tool" bench "$big" --repeat "$repeat"
"$tool" bench "$big" --repeat "$repeat" --threads 2
"$tool" bench "$big" --repeat "$repeat" --reuse
"$tool" bench "$big" --repeat "$repeat" --reuse --threads 2
"$tool" bench "$big" --repeat "$repeat" --reuse --from memory
"$tool" bench "$big" --repeat "$repeat" --params-only
"$tool" bench "$big" --repeat 1 --stream
"$tool" bench "$big" --repeat "$repeat" --points 100
"$tool" bench "$big" --repeat "$repeat" --write intel-float

section "corpus of $corpus small files: the many-file commands with --jobs 1 and 2"
# best of 5, the two job counts taken in turn (the VM's speed drifts)
for cmd in info audit params events; do
  best1= best2=
  for k in 1 2 3 4 5; do
    for jobs in 1 2; do
      t0=$(date +%s%N)
      "$tool" $cmd --jobs $jobs "$work"/corpus/*.c3d > /dev/null
      t=$(( ($(date +%s%N) - t0) / 1000000 ))
      if [ $jobs = 1 ]; then
        { [ -z "$best1" ] || [ "$t" -lt "$best1" ]; } && best1=$t
      else
        { [ -z "$best2" ] || [ "$t" -lt "$best2" ]; } && best2=$t
      fi
    done
  done
  echo "${cmd}_jobs_1_ms $best1"
  echo "${cmd}_jobs_2_ms $best2"
done
for jobs in 1 2; do
  t0=$(date +%s%N)
  "$tool" bench --jobs $jobs --repeat 3 "$work"/corpus/*.c3d > /dev/null
  echo "bench_jobs_${jobs}_ms $(( ($(date +%s%N) - t0) / 1000000 ))"
done

section "catalogue: c3dtool index of the corpus (new catalogue, then unchanged)"
if "$tool" index --help 2>/dev/null | grep -q 'Not available'; then
  echo "index_skipped built_without_sqlite"
else
  for jobs in 1 2; do
    rm -f "$work/cat.sqlite" "$work/cat.sqlite-wal" "$work/cat.sqlite-shm"
    t0=$(date +%s%N)
    "$tool" index "$work/corpus" -o "$work/cat.sqlite" --jobs $jobs > /dev/null
    t=$(( ($(date +%s%N) - t0) / 1000000 ))
    echo "index_new_jobs_${jobs}_ms $t"
    echo "index_new_jobs_${jobs}_trials_per_s $(( corpus * 1000 / (t > 0 ? t : 1) ))"
  done
  t0=$(date +%s%N)
  "$tool" index "$work/corpus" -o "$work/cat.sqlite" > /dev/null
  echo "index_unchanged_ms $(( ($(date +%s%N) - t0) / 1000000 ))"
  rm -f "$work/cat.sqlite" "$work/cat.sqlite-wal" "$work/cat.sqlite-shm"
fi

section done
printf 'load %s\n' "$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo ?)"
