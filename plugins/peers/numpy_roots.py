#!/usr/bin/env python3
"""numpy.roots as a surfbench batch peer (plugin:numpy-roots): one polynomial per line on
stdin (coefficients, highest power first), one `re,im` line per root on stdout and a blank
line after each polynomial (the protocol of cases/README.md, `[[plugin]] command`)."""
import sys
import numpy as np

out = []
for line in sys.stdin:
    c = [float(x) for x in line.split()]
    try:
        for z in np.roots(c):
            out.append(f"{float(z.real)!r},{float(z.imag)!r}")
    except Exception:
        out.append("error")
    out.append("")
sys.stdout.write("\n".join(out) + ("\n" if out else ""))
