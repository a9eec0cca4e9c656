"""Self instructions per call of each function, per shared object (BENCHMARKS.md, "Profiles").

usage: valgrind --tool=callgrind --callgrind-out-file=cg.out \
           --toggle-collect='cosim::run::System::run' \
           target/release/benchmarks --probe cosim 20000
       python3 benchmarks/callgrind_per_call.py cg.out [SUBSTRING ...]

callgrind_annotate merges functions of the same name across objects (each FMU library has
its own `fmi2SetReal`); this reads the raw file instead and keeps (object, function)
apart. The calls come from callgrind's own call counts. Only functions whose name contains
one of the SUBSTRINGs are listed (default: the fmi2 functions and the export layer).
"""

import re
import sys
from collections import Counter

NAME = re.compile(r"\((\d+)\)(?: (.*))?")


def main(path, wanted):
    names = {"ob": {}, "fn": {}}
    self_cost = Counter()
    calls = Counter()
    ob = fn = callee_ob = callee_fn = None
    after_calls = False

    def resolve(kind, text):
        m = NAME.match(text)
        if not m:
            return text
        if m.group(2):
            names[kind][m.group(1)] = m.group(2)
        return names[kind].get(m.group(1))

    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            key, _, value = line.partition("=")
            if key == "ob":
                ob = resolve("ob", value)
            elif key == "fn":
                fn = resolve("fn", value)
                callee_ob = None
            elif key == "cob":
                callee_ob = resolve("ob", value)
            elif key == "cfn":
                callee_fn = resolve("fn", value)
            elif key in ("fl", "fi", "fe", "cfi", "cfl"):
                continue
            elif key == "calls":
                calls[(callee_ob or ob, callee_fn)] += int(value.split()[0])
                after_calls = True
            elif line[:1] in "0123456789+-*" and line:
                parts = line.split()
                if after_calls:
                    # The cost line after calls= is the callee's inclusive cost, not self.
                    after_calls = False
                elif len(parts) >= 2:
                    self_cost[(ob, fn)] += int(parts[-1])
    rows = [
        (o, f, cost, calls.get((o, f), 0))
        for (o, f), cost in self_cost.items()
        if f and any(w in f for w in wanted)
    ]
    rows.sort(key=lambda r: -r[2])
    print(f"{'self instr':>12} {'calls':>9} {'per call':>9}  function  [object]")
    for o, f, cost, n in rows:
        per = f"{cost / n:9.1f}" if n else f"{'-':>9}"
        print(f"{cost:12d} {n:9d} {per}  {f}  [{o.rsplit('/', 1)[-1] if o else '?'}]")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:] or ["fmi2", "fmi_export::", "update_outputs", "do_step"])
