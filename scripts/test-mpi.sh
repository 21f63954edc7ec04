#!/usr/bin/env bash
# The MPI build on one machine (loopback): `mpirun -n R sph run` must give the serial run's
# particles.csv and energy.csv byte for byte (the iron Taylor bar and the normal impact at twice
# the paper's spacing, both cut short), a run interrupted on 2 ranks must resume on 3 with the
# serial bits, a bad scenario must fail on every rank with one message and
# exit code 2, and a rank that fails (a panic, or a crash without MPI_Finalize) must stop the run
# with a non-zero exit instead of a hang. Every mpirun is bounded by `timeout`.
# Usage: scripts/test-mpi.sh [SERIAL_SPH]   (SERIAL_SPH: a default-build `sph` to compare with;
# without it the MPI build run as one process, without mpirun, is the serial reference).
# Needs MPICH (or Open MPI) and libclang, which scripts/setup.sh installs.
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-$PWD/target}"
echo "== MPI build: cargo build --release -p sph-cli --features mpi"
cargo build --release -p sph-cli --features mpi
mkdir -p "$target/mpi"
cp "$target/release/sph" "$target/mpi/sph"
SPH="$target/mpi/sph"
SERIAL="${1:-$SPH}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
limit=600   # seconds per mpirun: a hang fails the test instead of stalling CI
ranks_list="${SPH_MPI_RANKS:-1 2 3}"

sed -e 's/end_time = .*/end_time = 6.0e-6/' -e 's/^\[output\]/[output]\nevery = 2.0e-6/' \
    scenarios/taylor/case07_iron.toml > "$work/taylor.toml"
sed -e 's/spacing = 0.65e-3/spacing = 1.3e-3/' -e 's/spacing = 0.625e-3/spacing = 1.25e-3/' \
    -e 's/center = \[0.0, 0.0, 5.0e-3\]/center = [0.0, 0.0, 5.6e-3]/' \
    -e 's/end_time = .*/end_time = 2.0e-6/' scenarios/impact/normal.toml > "$work/normal.toml"
# A velocity probe in each (probes.csv, compared too): the bar's foot, the plate's rear face
# below the impact.
foot='
[[probe]]
name = "foot"
body = "bar"
region = { type = "box", min = [-2e-3, -2e-3, 0.0], max = [2e-3, 2e-3, 2e-3] }'
echo "$foot" >> "$work/taylor.toml"
# The paper's case 2 bar: summation density and Monaghan-Lattanzio h, whose number density and
# density each rank sums for its own rows and sends to the ranks holding them in their halos.
sed -e 's/end_time = .*/end_time = 6.0e-6/' scenarios/taylor/case02_iron.toml > "$work/summation.toml"
echo "$foot" >> "$work/summation.toml"
# Grady-Kipp spall (flaws read by global id, a probe at the rear face), to 2 us.
sed -e 's/^end_time = .*/end_time = 2.0e-6/' scenarios/verification/spall_grady_kipp_coarse.toml > "$work/spall.toml"
cat >> "$work/normal.toml" <<'TOML'

[[probe]]
name = "rear"
body = "plate"
region = { type = "box", min = [-5e-3, -5e-3, -4e-3], max = [5e-3, 5e-3, -3e-3] }
TOML

fail() { echo "test-mpi: FAIL: $*" >&2; exit 1; }

# A run on R ranks writes every snapshot as R pieces (snap_NNNNN_rRRRR.h5), no whole file, and
# the pieces read back as the serial snapshots: every snapshot drawn by `sph render` (which reads
# a snapshot's pieces whole) coloured by two fields gives the serial run's pictures byte for byte.
snapshot_pieces() {
    local serial="$1" ranked="$2" r="$3" n k field
    n=$(ls "$serial" | grep -c '^snap_[0-9]*\.h5$')
    [ "$n" -ge 3 ] || fail "the serial run wrote $n snapshots, the check needs several"
    [ -z "$(ls "$ranked" | grep '^snap_[0-9]*\.h5$')" ] || fail "$r ranks: a whole snapshot file beside the pieces"
    for k in $(seq 0 $((n - 1))); do
        for p in $(seq 0 $((r - 1))); do
            [ -s "$ranked/$(printf 'snap_%05d_r%04d.h5' "$k" "$p")" ] || fail "$r ranks: no piece $p of snapshot $k"
        done
    done
    for field in speed von_mises_stress; do
        for d in "$serial" "$ranked"; do
            "$SPH" render "$d" --all --field "$field" --view side --size 240x180 --no-energy --out "$d/pictures-$field" > /dev/null
        done
        for png in "$serial/pictures-$field"/*.png; do
            cmp "$png" "$ranked/pictures-$field/$(basename "$png")" || fail "$r ranks: $(basename "$png") ($field) differs"
        done
    done
    grep -q 'CollectionType="Spatial"' "$ranked/snapshots.xdmf" || fail "$r ranks: the XDMF does not join the pieces"
    echo "taylor on $r ranks: $n snapshots in $r pieces each, read back as the serial snapshots"
}

for sc in taylor normal spall summation; do
    "$SERIAL" run "$work/$sc.toml" --out "$work/$sc-serial" --quiet --threads 1
    for r in $ranks_list; do
        # The spall's 1,500 steps on 3 ranks of this 2-core machine take two minutes (each
        # collective waits for a rank the scheduler has set aside); the thread-rank test covers 3.
        [ "$sc" != spall ] || [ "$r" -le 2 ] || continue
        t0=$(date +%s.%N)
        timeout "$limit" mpirun -n "$r" "$SPH" run "$work/$sc.toml" --out "$work/$sc-$r" --quiet --threads 1 \
            || fail "$sc on $r ranks: exit code $?"
        t1=$(date +%s.%N)
        if [ "$r" -gt 1 ]; then
            grep -q "\"ranks\": $r" "$work/$sc-$r/summary.json" \
                || fail "$sc on $r ranks: summary.json does not report $r ranks (is $SPH the MPI build?)"
            # The default on several ranks: each rank held its own rows and their halo, whose
            # size under the last cut is reported (docs/parallel.md, "Halo fraction"), and the
            # ranks' Verlet check rebuilt the lists as often as one process.
            python3 -c 'import json, sys
s, serial = json.load(open(sys.argv[1])), json.load(open(sys.argv[3]))
m = s["mpi"]
rows, halo = m["rows_per_rank"], m["halo_rows_per_rank"]
assert m["halo_decomposition"] is True, m
assert len(rows) == len(halo) == int(sys.argv[2]) and min(rows) > 0 and min(halo) > 0, m
assert s["neighbour_rebuilds"] == serial["neighbour_rebuilds"], (s["neighbour_rebuilds"], serial["neighbour_rebuilds"])
laid = m["rows_laid_out_per_rank"]
assert len(laid) == len(rows) and sum(laid) == s["particles"] and max(laid) < s["particles"], laid
# The figures read from the particles, which rank 0 takes from the measured columns alone.
for key in ("energy", "momentum_final", "measures", "damage", "particles"):
    assert s.get(key) == serial.get(key), (key, s.get(key), serial.get(key))' \
                "$work/$sc-$r/summary.json" "$r" "$work/$sc-serial/summary.json" \
                || fail "$sc on $r ranks: summary.json does not report the halo decomposition and its halos, the rows each rank laid out, the serial rebuild count or the serial figures"
        fi
        for f in particles.csv energy.csv probes.csv; do
            cmp "$work/$sc-serial/$f" "$work/$sc-$r/$f" || fail "$sc on $r ranks: $f differs from the serial run"
        done
        printf '%s on %s ranks: particles.csv, energy.csv and probes.csv identical to serial (%.1f s)\n' "$sc" "$r" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')"
        if [ "$sc" = taylor ] && [ "$r" -gt 1 ]; then
            snapshot_pieces "$work/taylor-serial" "$work/taylor-$r" "$r"
        fi
    done
done

echo "== the replicated state (--replicated): every rank holds every particle, same bits"
for sc in taylor normal spall summation; do
    for r in $ranks_list; do
        [ "$r" -gt 1 ] || continue
        [ "$sc" != spall ] || [ "$r" -le 2 ] || continue
        timeout "$limit" mpirun -n "$r" "$SPH" run "$work/$sc.toml" --out "$work/$sc-repl-$r" --quiet --threads 1 --replicated \
            || fail "$sc on $r ranks with --replicated: exit code $?"
        # Every rank's rows and halo under the last cut (docs/parallel.md, "Halo fraction"): the
        # default mode's, both modes rebuilding at one process's steps.
        python3 -c 'import json, sys
m = json.load(open(sys.argv[1]))["mpi"]
h = json.load(open(sys.argv[3]))["mpi"]
rows, halo = m["rows_per_rank"], m["halo_rows_per_rank"]
assert m["halo_decomposition"] is False, m
assert len(rows) == len(halo) == int(sys.argv[2]) and min(rows) > 0 and min(halo) > 0, m
assert rows == h["rows_per_rank"] and halo == h["halo_rows_per_rank"], (m, h)' \
            "$work/$sc-repl-$r/summary.json" "$r" "$work/$sc-$r/summary.json" \
            || fail "$sc on $r ranks with --replicated: summary.json lacks the ranks' rows and halos, reports halos held, or its cut or halos are not those of the default mode"
        for f in particles.csv energy.csv probes.csv; do
            cmp "$work/$sc-serial/$f" "$work/$sc-repl-$r/$f" || fail "$sc on $r ranks with --replicated: $f differs from the serial run"
        done
        echo "$sc on $r ranks with --replicated: particles.csv, energy.csv and probes.csv identical to serial"
        if [ "$sc" = taylor ]; then
            snapshot_pieces "$work/taylor-serial" "$work/taylor-repl-$r" "$r"
        fi
    done
done

echo "== a run interrupted on 2 ranks resumes on 3 with the serial bits"
sed -e 's/end_time = .*/end_time = 20.0e-6/' scenarios/taylor/case07_iron.toml > "$work/resume.toml"
echo "$foot" >> "$work/resume.toml"
"$SERIAL" run "$work/resume.toml" --out "$work/resume-serial" --quiet --threads 1
# mpirun in the background without timeout (which would pass a Ctrl-C on to its whole process
# group as well, and a second Ctrl-C makes mpirun abort the ranks); a watchdog bounds it instead.
# The interrupted run holds halos (the default), the resumed one every row (--replicated).
mpirun -n 2 "$SPH" run "$work/resume.toml" --out "$work/resume" --quiet --threads 1 \
    --checkpoint-every 1e-6 > /dev/null 2> "$work/resume.err" &
pid=$!
( trap 'kill "$nap"; exit' TERM; sleep "$limit" & nap=$!; wait "$nap"; kill -TERM "$pid" ) > /dev/null 2>&1 &
watchdog=$!
for _ in $(seq 1 "$((limit * 10))"); do
    [ -e "$work/resume/checkpoint_r0001.bin" ] || ! kill -0 "$pid" 2> /dev/null && break
    sleep 0.1
done
kill -INT "$pid" 2> /dev/null || true   # Ctrl-C: mpirun passes it on to the ranks
set +e
wait "$pid"
code=$?
kill "$watchdog" 2> /dev/null
set -e
# The ranks exit with 130; what mpirun (MPICH's hydra) returns after a Ctrl-C varies (0 or 130),
# so the summary says whether the run stopped early.
case "$code" in 0 | 130) ;; *) cat "$work/resume.err"; fail "interrupted run on 2 ranks: exit code $code" ;; esac
grep -q '"status": "interrupted"' "$work/resume/summary.json" \
    || fail "interrupted run on 2 ranks: the summary does not say interrupted (make the run longer if it ended first)"
stopped=$(grep -o '"end_time": [^,]*' "$work/resume/summary.json" | head -1)
timeout "$limit" mpirun -n 3 "$SPH" run --resume "$work/resume" --quiet --threads 1 --replicated \
    || fail "resume on 3 ranks: exit code $?"
for f in particles.csv energy.csv probes.csv; do
    cmp "$work/resume-serial/$f" "$work/resume/$f" || fail "resumed on 3 ranks: $f differs from the serial run"
done
[ ! -e "$work/resume/checkpoint.bin" ] && [ -e "$work/resume/checkpoint_r0000.bin" ] \
    || fail "the run on 2 ranks did not write its checkpoint in parts"
echo "interrupted on 2 ranks with halos ($stopped s, checkpoint in parts), resumed on 3 with --replicated: particles.csv, energy.csv and probes.csv identical to serial"

echo "== checkpoint parts written by ranks holding halos (their own rows only) resume with the serial bits"
# Every 5 us of the 20 us bar: the newest parts of the completed run are those of 15 us, each
# written from its rank's own rows; the serial binary resumes from them (ghost rows selected again).
timeout "$limit" mpirun -n 2 "$SPH" run "$work/resume.toml" --out "$work/halo-ck" --quiet --threads 1 \
    --checkpoint-every 5e-6 || fail "run on 2 ranks with halos and checkpoints: exit code $?"
[ -e "$work/halo-ck/checkpoint_r0000.bin" ] && [ -e "$work/halo-ck/checkpoint_r0001.bin" ] \
    || fail "the run on 2 ranks with halos wrote no checkpoint parts"
rm "$work/halo-ck/particles.csv" "$work/halo-ck/energy.csv" "$work/halo-ck/probes.csv"
cp -r "$work/halo-ck" "$work/halo-ck3"
timeout "$limit" "$SERIAL" run --resume "$work/halo-ck" --quiet --threads 1 || fail "serial resume from halo parts: exit code $?"
for f in particles.csv energy.csv probes.csv; do
    cmp "$work/resume-serial/$f" "$work/halo-ck/$f" || fail "resumed from halo parts: $f differs from the serial run"
done
echo "checkpoint parts of 2 ranks with halos, resumed in one process: particles.csv, energy.csv and probes.csv identical to serial"
# The same parts resumed on 3 ranks holding halos (the default): each rank reads only the parts
# holding its share of the rows (rank 0 the first, rank 1 both, rank 2 the second).
timeout "$limit" mpirun -n 3 "$SPH" run --resume "$work/halo-ck3" --quiet --threads 1 \
    || fail "resume from halo parts on 3 ranks with halos: exit code $?"
for f in particles.csv energy.csv probes.csv; do
    cmp "$work/resume-serial/$f" "$work/halo-ck3/$f" || fail "resumed from halo parts on 3 ranks: $f differs from the serial run"
done
echo "the same parts resumed on 3 ranks holding halos, each reading its share of the rows: particles.csv, energy.csv and probes.csv identical to serial"

echo "== an unstable run stops on every rank at the serial step, naming the same particle (global id)"
cat > "$work/unstable.toml" <<'TOML'
name = "unstable"
end_time = 1e-5
[sph]
time_step = { scheme = "constant", dt = 2e-7 }
smoothing = { scheme = "benz", factor = 1.5 }
[[material]]
name = "iron"
eos = { type = "mie_gruneisen", rho0 = 7890.0, c0 = 3630.0, s = 1.8, gamma0 = 1.81 }
strength = { type = "elastic_perfectly_plastic", shear_modulus = 80e9, yield_stress = 500e6 }
[[body]]
name = "block"
material = "iron"
shape = { type = "box", min = [-1.5e-3, -1.5e-3, -1.5e-3], max = [1.5e-3, 1.5e-3, 0.0] }
spacing = 0.5e-3
[[body]]
name = "striker"
material = "iron"
shape = { type = "box", min = [-1e-3, -1e-3, 0.5e-3], max = [1e-3, 1e-3, 1.5e-3] }
spacing = 0.5e-3
velocity = [0.0, 0.0, -500.0]
TOML
set +e
"$SERIAL" run "$work/unstable.toml" --out "$work/unstable-serial" --quiet --threads 1 2> "$work/unstable-serial.err"
code_serial=$?
timeout "$limit" mpirun -n 3 "$SPH" run "$work/unstable.toml" --out "$work/unstable-3" --quiet --threads 1 2> "$work/unstable-3.err"
code=$?
set -e
[ "$code_serial" -eq 1 ] && [ "$code" -eq 1 ] || fail "unstable run: exit codes $code_serial (serial), $code (3 ranks)"
grep 'unstable at step' "$work/unstable-serial.err" > "$work/unstable-serial.msg" || fail "unstable run: no serial report"
grep 'unstable at step' "$work/unstable-3.err" > "$work/unstable-3.msg" || fail "unstable run: no report on 3 ranks"
cmp "$work/unstable-serial.msg" "$work/unstable-3.msg" || fail "unstable run: the reports differ"
for f in particles.csv particles_failed.csv energy.csv; do
    cmp "$work/unstable-serial/$f" "$work/unstable-3/$f" || fail "unstable run: $f differs from the serial run"
done
# With halos (the 3 ranks above) the failed state and the last good one are gathered from the
# ranks' rows; replicated, every rank holds them.
set +e
timeout "$limit" mpirun -n 2 "$SPH" run "$work/unstable.toml" --out "$work/unstable-repl" --quiet --threads 1 --replicated \
    2> "$work/unstable-repl.err"
code=$?
set -e
[ "$code" -eq 1 ] || fail "unstable run with --replicated: exit code $code"
grep 'unstable at step' "$work/unstable-repl.err" > "$work/unstable-repl.msg" || fail "unstable run with --replicated: no report"
cmp "$work/unstable-serial.msg" "$work/unstable-repl.msg" || fail "unstable run with --replicated: the reports differ"
for f in particles.csv particles_failed.csv energy.csv; do
    cmp "$work/unstable-serial/$f" "$work/unstable-repl/$f" || fail "unstable run with --replicated: $f differs from the serial run"
done
echo "unstable run on 3 ranks: exit code 1, $(cat "$work/unstable-3.msg")"

echo "== a bad scenario fails on every rank with one message"
sed -e 's/^end_time = .*/end_tme = 1e-6/' "$work/taylor.toml" > "$work/bad.toml"
set +e
timeout "$limit" mpirun -n 3 "$SPH" run "$work/bad.toml" --out "$work/bad" --quiet > "$work/bad.out" 2> "$work/bad.err"
code=$?
set -e
[ "$code" -ne 0 ] && [ "$code" -ne 124 ] || fail "bad scenario: exit code $code"
[ "$(grep -c '^error:' "$work/bad.err")" -eq 1 ] || { cat "$work/bad.err"; fail "bad scenario: not exactly one error message"; }
grep -q 'end_tme' "$work/bad.err" || { cat "$work/bad.err"; fail "bad scenario: the message does not name the bad key"; }
[ ! -e "$work/bad/summary.json" ] || fail "bad scenario: wrote results"
echo "bad scenario: exit code $code, one message: $(grep '^error:' "$work/bad.err")"

echo "== a failing rank stops the run (no hang)"
for mode in panic exit; do
    set +e
    SPH_MPI_FAIL_RANK=1 SPH_MPI_FAIL_STEP=5 SPH_MPI_FAIL_MODE=$mode \
        timeout "$limit" mpirun -n 2 "$SPH" run "$work/taylor.toml" --out "$work/fail-$mode" --quiet --threads 1 \
        > "$work/fail.out" 2> "$work/fail.err"
    code=$?
    set -e
    [ "$code" -ne 0 ] && [ "$code" -ne 124 ] || { cat "$work/fail.err"; fail "failing rank ($mode): exit code $code"; }
    grep -q 'rank 1' "$work/fail.err" || { cat "$work/fail.err"; fail "failing rank ($mode): the rank is not named"; }
    echo "failing rank ($mode): exit code $code; $(grep -m1 'rank 1' "$work/fail.err")"
done
echo "test-mpi: ok"
