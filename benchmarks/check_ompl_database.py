#!/usr/bin/env python3
"""Loads vam-bench's OMPL logs with ompl_benchmark_statistics and checks the database:
one experiment per log, every planner's runs present, and the lattice optimum beside them.

    check_ompl_database.py /usr/bin/ompl_benchmark_statistics LOG_DIR OUT.db
"""
import glob
import os
import sqlite3
import subprocess
import sys


def main(tool, log_dir, db):
    logs = sorted(glob.glob(os.path.join(log_dir, "*.log")))
    if not logs:
        sys.exit(f"no logs in {log_dir}")
    if os.path.exists(db):
        os.remove(db)
    subprocess.run([sys.executable, tool, *logs, "-d", db], check=True, stdout=subprocess.DEVNULL)
    con = sqlite3.connect(db)
    experiments = con.execute("SELECT COUNT(*) FROM experiments").fetchone()[0]
    if experiments != len(logs):
        sys.exit(f"{experiments} experiments in the database for {len(logs)} logs")
    for name, runs, solved in con.execute(
            "SELECT p.name, COUNT(r.id), SUM(r.solved) FROM plannerConfigs p JOIN runs r ON r.plannerid = p.id "
            "GROUP BY p.name ORDER BY p.name"):
        print(f"{name}: {runs} runs, {solved} solved")
    names = {row[0] for row in con.execute("SELECT name FROM plannerConfigs")}
    for required in ("vamrm", "lattice optimum"):
        if required not in names:
            sys.exit(f"planner {required!r} missing from the database")
    columns = {row[1] for row in con.execute("PRAGMA table_info(runs)")}
    for column in ("time", "first_solution_time", "best_cost", "switches", "correct_solution", "memory"):
        if column not in columns:
            sys.exit(f"column {column!r} missing from runs")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
