#!/usr/bin/env bash
# Build OMPL's benchmark database from the logs of srm_ompl_benchmark:
#
#   bash scripts/ompl_benchmark_db.sh DIR OUT.db [--no-plots]
#
# Runs Debian's ompl_benchmark_statistics (package ompl-demos, a Python 3 script) on DIR/*.log into a temporary
# database next to OUT.db, checks with Python's sqlite3 that it holds experiments, planners and runs, and only then
# moves it to OUT.db (an existing OUT.db is replaced). When matplotlib and numpy are installed for /usr/bin/python3,
# it also writes OUT.pdf (ompl_benchmark_statistics -p, box plots of every run property). Then it prints the summary
# (scripts/ompl_benchmark_summary.py). Set OMPL_BENCHMARK_STATISTICS to use another ompl_benchmark_statistics.
set -euo pipefail

usage() {
    echo "usage: $0 DIR OUT.db [--no-plots]" >&2
    exit 2
}

[[ $# -ge 2 && $# -le 3 ]] || usage
dir=$1
out=$2
plots=1
if [[ $# -eq 3 ]]; then
    [[ $3 == --no-plots ]] || usage
    plots=0
fi
[[ $out == *.db ]] || { echo "$0: the database name must end in .db: $out" >&2; exit 2; }
[[ -d $dir ]] || { echo "$0: no such folder: $dir" >&2; exit 1; }

stats=${OMPL_BENCHMARK_STATISTICS:-/usr/bin/ompl_benchmark_statistics}
python=/usr/bin/python3
[[ -x $stats ]] || { echo "$0: $stats not found (install ompl-demos: scripts/install-deps.sh)" >&2; exit 1; }
[[ -x $python ]] || { echo "$0: $python not found" >&2; exit 1; }
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

shopt -s nullglob
logs=("$dir"/*.log)
shopt -u nullglob
[[ ${#logs[@]} -gt 0 ]] || { echo "$0: no .log files in $dir" >&2; exit 1; }

outdir=$(dirname "$out")
mkdir -p "$outdir"
tmp="${out%.db}.tmp$$.db"
trap 'rm -f "$tmp"' EXIT

echo "ompl_benchmark_statistics: ${#logs[@]} log(s) from $dir"
# Without -a the script would delete an existing database: the temporary name never exists.
"$python" "$stats" "${logs[@]}" -d "$tmp" > "$tmp.out" 2>&1 || {
    cat "$tmp.out" >&2
    rm -f "$tmp.out"
    echo "$0: ompl_benchmark_statistics failed" >&2
    exit 1
}
rm -f "$tmp.out"

# The database must open and hold what the logs hold.
"$python" - "$tmp" "${#logs[@]}" <<'EOF'
import sqlite3, sys
db, nlogs = sys.argv[1], int(sys.argv[2])
con = sqlite3.connect(db)
exps = con.execute("SELECT count(*) FROM experiments").fetchone()[0]
planners = [r[0] for r in con.execute("SELECT DISTINCT name FROM plannerConfigs ORDER BY name")]
runs = con.execute("SELECT count(*) FROM runs").fetchone()[0]
version = con.execute("SELECT DISTINCT version FROM experiments").fetchall()
con.close()
if exps != nlogs or not planners or runs == 0:
    sys.exit("database check failed: %d experiments (expected %d), %d planners, %d runs" % (exps, nlogs, len(planners), runs))
print("database: %d experiments, %d runs, versions %s" % (exps, runs, ", ".join(v[0] for v in version)))
print("planners: " + ", ".join(p.replace("geometric_", "") for p in planners))
EOF

mv -f "$tmp" "$out"
trap - EXIT
echo "wrote $out"

if [[ $plots -eq 1 ]]; then
    if "$python" -c 'import matplotlib, numpy' 2>/dev/null; then
        # With a database and no logs, the script only plots (into OUT.pdf, next to the database).
        if "$python" "$stats" -d "$out" -p > /dev/null 2>&1; then
            echo "wrote ${out%.db}.pdf"
        else
            echo "$0: warning: plotting failed (the database is fine)" >&2
        fi
    else
        echo "matplotlib/numpy not installed for $python: no plots"
    fi
fi

echo
"$python" "$here/ompl_benchmark_summary.py" "$out"
