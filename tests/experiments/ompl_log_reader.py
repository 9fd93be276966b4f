#!/usr/bin/env python3
"""Reads an OMPL benchmark log the way OMPL's ompl_benchmark_statistics.py does, into an
in-memory SQLite database with its tables (experiments, plannerConfigs, enums, runs), and prints
what it read as JSON. test_sweep.cpp runs it on the results.ompl.log that `softpath sweep`
writes: a log this reader takes line by line with the same checks is one that OMPL's script and
Planner Arena take too.

Usage: ompl_log_reader.py LOG
"""
import json
import sqlite3
import sys


class LogError(Exception):
    pass


class Reader:
    """Line reader with one step of look-back, as the OMPL script's seek/tell use."""

    def __init__(self, text):
        self.lines = text.splitlines(keepends=True)
        self.pos = 0

    def readline(self):
        if self.pos >= len(self.lines):
            return ""
        line = self.lines[self.pos]
        self.pos += 1
        return line

    def value(self, index, expected, required, what):
        """Token `index` of the next line if the tokens at the keys of `expected` match; else the
        line is left unread (optional) or an error raised (required)."""
        start = self.pos
        tokens = self.readline().split()
        for i, word in (expected or {}).items():
            if not tokens or len(tokens) < (i + 1 if i >= 0 else -i) or tokens[i] != word:
                self.pos = start
                if required:
                    raise LogError("cannot read the %s (line %d)" % (what, start + 1))
                return None
        if not tokens:
            raise LogError("empty line where the %s belongs (line %d)" % (what, start + 1))
        return tokens[index]

    def multiline(self, required, what):
        start = self.pos
        if not self.readline().startswith("<<<|"):
            self.pos = start
            if required:
                raise LogError("expected <<<| opening the %s (line %d)" % (what, start + 1))
            return None
        text = ""
        while True:
            line = self.readline()
            if line == "":
                raise LogError("the %s opened at line %d has no closing |>>>" % (what, start + 1))
            if line.startswith("|>>>"):
                return text
            text += line


def read_log(text, db):
    c = db.cursor()
    c.executescript("""
        CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512),
            totaltime REAL, timelimit REAL, memorylimit REAL, runcount INTEGER, version VARCHAR(128),
            hostname VARCHAR(1024), cpuinfo TEXT, date DATETIME, seed VARCHAR(24), setup TEXT);
        CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT,
            name VARCHAR(512) NOT NULL, settings TEXT);
        CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));
        CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER);
    """)
    log = Reader(text)
    start = log.pos
    library = log.value(0, {1: "version"}, False, "version") or "OMPL"
    log.pos = start
    version = " ".join([library, log.value(-1, {1: "version"}, False, "version") or "0.0.0"])
    name = log.value(-1, {0: "Experiment"}, True, "experiment name")
    nprops = int(log.value(0, {-2: "experiment", -1: "properties"}, False, "experiment properties") or 0)
    for _ in range(nprops):
        log.readline()
    host = log.value(-1, {0: "Running"}, True, "host name")
    date_line = log.readline()
    if not date_line.startswith("Starting"):
        raise LogError("expected 'Starting at <date>'")
    date = " ".join(date_line.split()[2:])
    setup = log.multiline(True, "setup")
    cpuinfo = log.multiline(False, "cpu info")
    seed = log.value(0, {-2: "random", -1: "seed"}, True, "random seed")
    timelimit = float(log.value(0, {-3: "seconds", -2: "per", -1: "run"}, True, "time limit"))
    memlimit = float(log.value(0, {-3: "MB", -2: "per", -1: "run"}, True, "memory limit"))
    runcount = log.value(0, {-3: "runs", -2: "per", -1: "planner"}, False, "runs per planner")
    runcount = int(runcount) if runcount is not None else -1
    totaltime = float(log.value(0, {-3: "collect", -2: "the", -1: "data"}, True, "total time"))
    nenums = int(log.value(0, {-2: "enum"}, False, "enum count") or 0)
    enums = {}
    for _ in range(nenums):
        fields = log.readline().rstrip("\n").split("|")
        enums[fields[0]] = fields[1:]
        for value, description in enumerate(fields[1:]):
            c.execute("INSERT INTO enums VALUES (?,?,?)", (fields[0], value, description))
    c.execute("INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version, hostname,"
              " cpuinfo, date, seed, setup) VALUES (?,?,?,?,?,?,?,?,?,?,?)",
              (name, totaltime, timelimit, memlimit, runcount, version, host, cpuinfo, date, seed, setup))
    experiment = c.lastrowid

    planners = []
    nplanners = int(log.value(0, {-1: "planners"}, True, "planner count"))
    for _ in range(nplanners):
        pname = log.readline().rstrip("\n")
        ncommon = int(log.readline().split()[0])
        settings = "".join(log.readline() + ";" for _ in range(ncommon))
        c.execute("INSERT INTO plannerConfigs VALUES (?,?,?)", (None, pname, settings))
        planner = c.lastrowid
        c.execute("PRAGMA table_info(runs)")
        columns = [col[1] for col in c.fetchall()]
        nproperties = int(log.readline().split()[0])
        names, types = [], []
        for _ in range(nproperties):
            field = log.readline().split()
            pn, pt = "_".join(field[:-1]), field[-1]
            if pn not in columns:
                c.execute("ALTER TABLE runs ADD %s %s" % (pn, pt))
                columns.append(pn)
            names.append(pn)
            types.append(pt)
        nruns = int(log.readline().split()[0])
        insert = "INSERT INTO runs (experimentid, plannerid, %s) VALUES (%s)" % (
            ",".join(names), ",".join("?" * (len(names) + 2)))
        for _ in range(nruns):
            values = [None if not x or x in ("nan", "inf") else x for x in log.readline().split("; ")[:-1]]
            if len(values) != len(names):
                raise LogError("planner %s: a run has %d values for %d properties" % (pname, len(values), len(names)))
            c.execute(insert, [experiment, planner] + values)
        closing = log.readline().strip()
        if closing != ".":
            raise LogError("planner %s: expected '.' after its runs, found %r" % (pname, closing))
        planners.append({"name": pname, "settings": settings, "properties": dict(zip(names, types)), "runs": nruns})
    if log.readline() != "":
        raise LogError("text after the last planner")
    db.commit()

    runs = []
    c.execute("SELECT * FROM runs")
    cols = [d[0] for d in c.description]
    for row in c.fetchall():
        runs.append(dict(zip(cols, row)))
    return {"experiment": name, "version": version, "host": host, "date": date, "runcount": runcount,
            "totaltime": totaltime, "timelimit": timelimit, "enums": enums, "planners": planners, "runs": runs}


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        text = f.read()
    try:
        summary = read_log(text, sqlite3.connect(":memory:"))
    except (LogError, ValueError, IndexError, sqlite3.Error) as e:
        print("ompl_log_reader: %s: %s" % (sys.argv[1], e), file=sys.stderr)
        sys.exit(1)
    json.dump(summary, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
