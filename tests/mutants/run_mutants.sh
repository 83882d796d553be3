#!/usr/bin/env bash
# `make mutants`: applies each unsafe mutant of mutants.txt to a scratch copy of the tree, rebuilds
# what it touches, and runs the safety tests until one fails (the mutant is killed). Prints a
# table of mutant, killing test and time; exits 1 if any mutant survives, 2 on a broken setup
# (the unmutated copy must build and pass, every mutant's text must be found exactly once). The
# working tree is only read: the copy and its build live in $MUTANTS_DIR.
set -uo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
dir=${MUTANTS_DIR:-build-mutants}
src="$dir/src"
build="$dir/build"
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
list=tests/mutants/mutants.txt

# The safety tests, fastest first so that most mutants die early.
tests=(automaton_simulator_test reach_avoid_set_test reach_guarded_set_test safety_controller_test
       safety_maneuver_prediction_test safety_track_test live_daa_test
       safety_maneuvering_test reach_maneuvering_set_test wcert_search_test
       wcert_end_to_end_test wcert_table_test sim_closed_loop_test sim_hybrid_test sim_runner_test
       sim_user_mode_test sim_scenario_file_test sim_wire_loop_test reach_ipopt_validation_test
       campaign_runner_test)

die() { echo "make mutants: $*" >&2; exit 2; }

# The scratch copy: the tracked files as they are in the working tree (committed or not). A
# file is copied only when it differs, so that an earlier run's build stays up to date.
mkdir -p "$src" || die "cannot create $src"
git ls-files -z | while IFS= read -r -d '' f; do
  [ -f "$f" ] || continue
  if ! cmp -s "$f" "$src/$f"; then mkdir -p "$src/$(dirname "$f")" && cp "$f" "$src/$f"; fi
done || die "cannot copy the tree to $src"

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DHELIGUARD_BUILD_EXAMPLES=OFF \
    -DHELIGUARD_BUILD_BENCHMARKS=OFF > "$dir/configure.log" 2>&1 || die "configure failed (see $dir/configure.log)"
else
  # Configured before: again, so that tests added since then are targets.
  cmake "$build" > "$dir/configure.log" 2>&1 || die "configure failed (see $dir/configure.log)"
fi

build_tests() { cmake --build "$build" -j "$jobs" --target "$@" > "$dir/build.log" 2>&1; }

# Builds and runs the tests in order, each built just before it runs (a mutant most tests kill
# early then links one or two binaries, not all); prints the first failing test (binary:
# Suite.Name) and returns 1, prints that the mutant does not compile and returns 2, or returns 0
# when all pass.
run_tests() {
  for t in "${tests[@]}"; do
    if ! build_tests "$t"; then
      echo "(does not compile: not a mutant; fix the list)"
      return 2
    fi
    if ! "$build/tests/$t" --gtest_brief=1 > "$dir/test.log" 2>&1; then
      local failed
      failed=$(grep -m1 -o '^\[  FAILED  \] [A-Za-z0-9_/.]*' "$dir/test.log" | sed 's/^\[  FAILED  \] //')
      echo "$t: ${failed:-crashed (exit without a gtest failure line)}"
      return 1
    fi
  done
  return 0
}

echo "== make mutants: the unmutated copy"
start=$SECONDS
build_tests "${tests[@]}" || die "the unmutated copy does not build (see $dir/build.log)"
if failed=$(run_tests); then :; else die "the unmutated copy fails $failed: fix that first"; fi
echo "   builds and passes the safety tests ($((SECONDS - start)) s)"

# Every mutant's text must be there, once, before any is applied.
while IFS=$'\t' read -r name file from to; do
  case "$name" in '#'* | '') continue ;; esac
  [ -n "$file" ] && [ -n "$from" ] && [ -n "$to" ] || die "mutant '$name': needs four tab-separated fields"
  count=$(grep -cF -- "$from" "$src/$file" 2>/dev/null) || count=0
  [ "$count" = 1 ] || die "mutant '$name': its text occurs $count times in $file (must be once)"
done < "$list"

printf '\n%-32s %-100s %6s\n' mutant "killed by" "time"
survivors=0
total_start=$SECONDS
while IFS=$'\t' read -r name file from to; do
  case "$name" in '#'* | '') continue ;; esac
  start=$SECONDS
  cp "$src/$file" "$dir/original"
  FROM="$from" TO="$to" perl -0pi -e '$n = s/\Q$ENV{FROM}\E/$ENV{TO}/g; END { exit($n == 1 ? 0 : 3) }' \
    "$src/$file" || die "mutant '$name': could not be applied to $file"
  failed=$(run_tests)
  case $? in
    0) result="SURVIVED"; survivors=$((survivors + 1)) ;;
    2) result=$failed; survivors=$((survivors + 1)) ;;  # does not compile
    *) result=$failed ;;
  esac
  cp "$dir/original" "$src/$file"  # a new mtime: the next build recompiles it unmutated
  printf '%-32s %-100s %5ss\n' "$name" "$result" "$((SECONDS - start))"
done < "$list"
printf '%-32s %-100s %5ss\n' "(all)" "" "$((SECONDS - total_start))"

if [ "$survivors" -gt 0 ]; then
  echo "make mutants: $survivors mutant(s) survived or did not compile" >&2
  exit 1
fi
echo "make mutants: every mutant was killed"
