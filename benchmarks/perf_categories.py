"""Groups a flat perf profile by layer, in ns per step (BENCHMARKS.md, "Profiles").

usage: perf report -i perf.data --no-children --sort dso,symbol --stdio \
           | python3 benchmarks/perf_categories.py NS_PER_STEP

NS_PER_STEP is the probe's own figure (`benchmarks --probe ...` prints it); each layer's
share of the samples is converted to ns per step with it.
"""

import re
import sys
from collections import defaultdict

LINE = re.compile(r"^\s*([0-9.]+)%\s+(\S+)\s+\[[.k]\]\s+(.*?)\s*(?:-\s+-\s*)?$")


def layer(dso, symbol):
    if symbol.startswith("contact_physics::") or dso.startswith("libm") or symbol in ("ceil", "floor"):
        return "physics (contact_physics, libm)"
    if " as fmi_export::Model>::" in symbol or re.match(r"^(robot|controller|environment)::", symbol):
        return "FMU model glue (Model::update_outputs/do_step, state_of, inputs_of)"
    if symbol.startswith("fmi2") or symbol.startswith("fmi_export::"):
        return "export layer (fmi2* bodies, Instance checks, refresh_outputs)"
    if "memmove" in symbol or "memcpy" in symbol:
        return "libc memcpy/memmove (value copies)"
    if symbol.startswith("fmi_rs::"):
        return "importer (fmi-rs wrappers)"
    if symbol.startswith("cosim::"):
        return "master (cosim settle, call, run loop)"
    if symbol.startswith("benchmarks::"):
        return "bench loop"
    return "other (kernel, loader, load/unzip)"


def main(argv):
    ns_per_step = float(argv[1]) if len(argv) > 1 else None
    totals = defaultdict(float)
    top = defaultdict(list)
    for line in sys.stdin:
        m = LINE.match(line)
        if not m:
            continue
        pct, dso, symbol = float(m.group(1)), m.group(2), m.group(3)
        name = layer(dso, symbol)
        totals[name] += pct
        top[name].append((pct, f"{dso}: {symbol}"))
    print("| layer | share | ns/step | top symbols |")
    print("|---|---:|---:|---|")
    for name, pct in sorted(totals.items(), key=lambda kv: -kv[1]):
        ns = f"{pct / 100 * ns_per_step:.0f}" if ns_per_step else ""
        heads = ", ".join(f"{s} {p:.1f}%" for p, s in sorted(top[name], reverse=True)[:3])
        print(f"| {name} | {pct:.1f}% | {ns} | {heads} |")


if __name__ == "__main__":
    main(sys.argv)
